#!/usr/bin/env python3
"""test_repl.py -- the ballast REPL driven through a pseudo-terminal (pexpect).

Checks: banner and prompt, expressions print their values (tables readably), statements
don't print, multi-line continuation, tab completion of globals and of ballast fields,
Ctrl-C at the prompt discards the line, Ctrl-C during a long computation returns to the
prompt with the session (and its globals) intact, errors are reported and the session
continues, the history file is written, Ctrl-D exits with status 0.
Issue 13: help(x) prints the API reference section of a function, a method name, an
object's class and a library module; functions print their ballast name; ballast.track
works without require (and completes); a Modes object prints its frequencies with 5
significant digits; Ctrl-C stops a plot that takes minutes (the renderer polls the
interrupt flag) and the session goes on.
"""
import re
import os
import sys
import tempfile

import pexpect

from bl_check import check, finish_checks

BIN = os.environ["BALLAST_BIN"]


def expect(child, pattern, what, timeout=10):
    try:
        child.expect(pattern, timeout=timeout)
        check(True, what)
        return True
    except (pexpect.TIMEOUT, pexpect.EOF):
        check(False, f"{what}: expected {pattern!r}, screen so far: {child.before!r}")
        return False


tmp = tempfile.mkdtemp()
hist = os.path.join(tmp, "history")
inputrc = os.path.join(tmp, "inputrc")
with open(inputrc, "w") as f:
    f.write("set enable-bracketed-paste off\n")
env = dict(os.environ, BALLAST_HISTORY=hist, TERM="dumb", INPUTRC=inputrc)
child = pexpect.spawn(BIN, [], env=env, encoding="utf-8", dimensions=(40, 200), timeout=10)

expect(child, r"ballast \d+\.\d+\.\d+ -- type Lua", "banner")
expect(child, r"ballast> ", "prompt")

# expression value
child.sendline("1 + 41")
expect(child, r"\r?\n\r?42\r\n", "expression prints its value")
expect(child, r"ballast> ", "prompt after expression")

# a table prints readably
child.sendline("{b = 2, a = {1, 2}}")
expect(child, r"\{ a = \{ 1, 2 \}, b = 2 \}", "table printed readably")

# statements don't print; globals persist
child.sendline("x = 20")
expect(child, r"ballast> ", "statement")
child.sendline("x * 2")
expect(child, r"\r?\n\r?40\r\n", "global persists")

# multi-line continuation
child.sendline("function f(a)")
expect(child, r">> ", "continuation prompt")
child.sendline("  return a * 3")
expect(child, r">> ", "continuation prompt 2")
child.sendline("end")
expect(child, r"ballast> ", "chunk complete")
child.sendline("f(5)")
expect(child, r"\r?\n\r?15\r\n", "multi-line function works")

# tab completion of a global and of ballast fields
child.send("balla\t")
expect(child, r"ballast", "global completion")
child.send(".vers\t")
expect(child, r"ballast\.version", "field completion")
child.sendline("")
expect(child, r'"\d+\.\d+\.\d+"', "completed expression evaluates")

# methods through a metatable's __index (a ballast object)
child.sendline('pp = ballast.progress{label = "x", total = 1}')
expect(child, r"ballast> ", "object created")
child.send("pp:upd\t")
expect(child, r"pp:update", "method completion through __index")
child.sendline("(1)")
expect(child, r"ballast> ", "method call")

# methods of a class whose __index is a function (mt.__methods), and sub-table fields
child.sendline("mdl = ballast.model()")
expect(child, r"ballast> ", "model created")
child.send("mdl:blo\t")
expect(child, r"mdl:block", "Model method completion through mt.__methods")
child.send("\x15")  # readline: kill the line
child.sendline("")
expect(child, r"ballast> ", "line cleared")
# ballast.Rail is registered through bl_lua_newclass too: its methods complete
child.sendline("rl = ballast.contact.rail{profile = ballast.contact.rail_profile{}, x = {0, 1}}")
expect(child, r"ballast> ", "rail created")
child.send("rl:set_\t")
expect(child, r"rl:set_state", "Rail method completion through mt.__methods")
child.send("\x15")
child.sendline("")
expect(child, r"ballast> ", "line cleared after the rail")
child.send("ballast.contact.hert\t")
expect(child, r"ballast\.contact\.hertz", "completion in a sub-table")
child.send("\x15")
child.sendline("")
expect(child, r"ballast> ", "line cleared again")
child.sendline("mdl")
expect(child, r"Model: 0 nodes", "objects print through __tostring")

# errors are reported, session continues
child.sendline("error('oops')")
expect(child, r"stdin:1: oops", "error reported")
child.sendline("x")
expect(child, r"\r?\n\r?20\r\n", "session continues after error")

# Ctrl-C at the prompt discards the partial line
child.send("this is not lua")
child.sendintr()
expect(child, r"\^C", "Ctrl-C echo at prompt")
expect(child, r"ballast> ", "new prompt after Ctrl-C")
child.sendline("x + 1")
expect(child, r"\r?\n\r?21\r\n", "partial line discarded")

# Ctrl-C during a long computation returns to the prompt
child.sendline("while true do end")
import time
time.sleep(0.5)
child.sendintr()
expect(child, r"interrupted", "long computation interrupted")
expect(child, r"ballast> ", "prompt after interrupting computation")
child.sendline("x + 2")
expect(child, r"\r?\n\r?22\r\n", "session intact after interrupt")

# Ctrl-C during a progress loop (core interrupt flag path)
child.sendline('pq = ballast.progress{label="spin", total=1e12}; for i = 1, 1e12 do pq:update(i) end')
time.sleep(0.5)
child.sendintr()
expect(child, r"interrupted by user", "progress loop interrupted")
expect(child, r"ballast> ", "prompt after progress interrupt")

# help(x): the API reference from docs/api
child.sendline("help(ballast.import)")
expect(child, r"### ballast\.import", "help of a function: its section heading")
expect(child, r"Reads a mesh into a new `ballast\.Model`", "help of a function: its text")
expect(child, r"ballast> ", "prompt after help")
child.sendline('help "Model:block"')
expect(child, r"### Model:block", "help of a method by name")
expect(child, r"ballast> ", "prompt after method help")
child.sendline("help(mdl)")
expect(child, r"The FE model .*Documented: .*Model:block", "help of an object: its class page")
expect(child, r"ballast> ", "prompt after object help")
child.sendline("help(ballast.track)")
expect(child, r"Track and bridge builders.*track\.ballasted", "help of a library module")
expect(child, r"ballast> ", "prompt after module help")
child.sendline('help "no_such_thing"')
expect(child, r"no API documentation for 'no_such_thing'", "help of an unknown name")
expect(child, r"ballast> ", "prompt after unknown help")

# functions print their ballast name; library modules without require
child.sendline("ballast.import")
expect(child, r"function: ballast\.import\r\n", "a function prints its ballast name")
child.sendline("mdl.block")
expect(child, r"function: Model:block\r\n", "a method prints Class:method")
child.sendline("ballast.track.ballasted")
expect(child, r"function: track\.ballasted\r\n", "ballast.track without require")
child.sendline("ballast.bridge.approach")
expect(child, r"function: bridge\.approach\r\n", "ballast.bridge without require")
child.send("ballast.tra\t")
expect(child, r"ballast\.track", "completion of a library module")
child.send("\x15")
child.sendline("")
expect(child, r"ballast> ", "line cleared after module completion")

# Modes print their frequencies with 5 significant digits (not Lua's 14)
child.sendline("md = ballast.track.ballasted{ resolution = 0.3 }:modal{ count = 2, check = false }")
expect(child, r"ballast> ", "small modal solve", timeout=60)
child.sendline("md")
if expect(child, r"Modes: 2 modes \(([0-9.e+-]+) - ([0-9.e+-]+) Hz\)", "Modes printed"):
    digits = [len(re.sub(r"e.*$", "", g).replace(".", "").lstrip("0")) for g in child.match.groups()]
    check(all(d <= 5 for d in digits), f"frequencies with <= 5 significant digits: {child.match.groups()}")
expect(child, r"ballast> ", "prompt after Modes")

# Ctrl-C during a plot that would take minutes (400 000 wide dashed segments across the
# whole image): the renderer polls the interrupt flag
child.sendline("px, py = {}, {}; for i = 1, 400000 do px[i] = i; py[i] = i % 2 end")
expect(child, r"ballast> ", "plot data")
child.sendline('ballast.plot{ size = {2000, 1400}, out = "' + os.path.join(tmp, "heavy.png") + '", '
               'series = { { x = px, y = py, dashed = true, markers = true, width = 30 } } }')
time.sleep(1.0)
t0 = time.time()
child.sendintr()
expect(child, r"interrupted by user during plot", "plot interrupted")
check(time.time() - t0 < 5, f"plot stopped {time.time() - t0:.1f} s after Ctrl-C")
expect(child, r"ballast> ", "prompt after interrupting the plot")
child.sendline("x + 3")
expect(child, r"\r?\n\r?23\r\n", "session intact after the plot interrupt")
check("^C" not in child.before, f"one Ctrl-C, one prompt (no second '^C' prompt): {child.before!r}")

# Ctrl-C during a frame sequence (300 frames, tens of seconds): stops between frames
child.sendline("bm = ballast.model(); bm:material{ name = 's', E = 1e9, nu = 0.3, rho = 1000 }; "
               "bm:block{ box = {{0, 0, 0}, {4, 1, 1}}, n = {16, 4, 4} }")
expect(child, r"ballast> ", "small block model")
child.sendline('ballast.render_sequence{ model = bm, count = 300, size = {640, 360}, ffmpeg = false, '
               'out = "' + os.path.join(tmp, "seq.png") + '", '
               'frames = function(i) return { field = "x", time = i } end }')
time.sleep(1.5)
t0 = time.time()
child.sendintr()
expect(child, r"interrupted by user", "frame sequence interrupted")
check(time.time() - t0 < 5, f"sequence stopped {time.time() - t0:.1f} s after Ctrl-C")
expect(child, r"ballast> ", "prompt after interrupting the sequence")
check(not os.path.exists(os.path.join(tmp, "heavy.png")), "no PNG from the interrupted plot")
child.sendline("x + 4")
expect(child, r"\r?\n\r?24\r\n", "session intact after the sequence interrupt")

# Ctrl-D exits cleanly and writes history
child.sendeof()
child.expect(pexpect.EOF, timeout=10)
child.close()
check(child.exitstatus == 0, f"exit status {child.exitstatus}")
try:
    with open(hist) as f:
        h = f.read()
    check("x * 2" in h and "function f(a)" in h, "history file has the session's lines")
except OSError as e:
    check(False, f"history file not written: {e}")

# Keys typed during a computation (type-ahead), ending in Ctrl-D: between two prompts the
# terminal is in canonical mode, where the tty driver turns Ctrl-D into an end-of-file marker
# (a NUL byte once readline takes the terminal). The line typed ahead runs, then the session
# ends with status 0 -- it used to wait for input forever (lua/repl.c pending_tty_eof).
child = pexpect.spawn(BIN, [], env=env, encoding="utf-8", dimensions=(40, 200), timeout=10)
expect(child, r"ballast> ", "second session: prompt")
child.sendline("y = 7; local t = os.clock() while os.clock() - t < 1.5 do end")
time.sleep(0.5)
child.sendline("y * 3")
child.sendeof()
expect(child, r"\r?\n\r?21\r\n", "line typed ahead during a computation runs")
try:
    child.expect(pexpect.EOF, timeout=10)
    check(True, "Ctrl-D typed ahead during a computation ends the session")
except pexpect.TIMEOUT:
    check(False, f"Ctrl-D typed ahead ignored, screen: {child.before!r}")
child.close()
check(child.exitstatus == 0, f"exit status after type-ahead Ctrl-D {child.exitstatus}")

finish_checks()
