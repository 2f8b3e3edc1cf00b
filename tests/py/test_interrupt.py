#!/usr/bin/env python3
"""test_interrupt.py -- Ctrl-C (SIGINT) and SIGTERM during a long computation of a `ballast`
script leave the process clean with the partial results kept (issue 18; lua/main.c):

1. SIGINT during sim:run: the run stops, sim:run returns the history so far
   (h.interrupted = true), the script goes on and writes it; exit status 0; the CSV has one
   row per sample up to the stop (its last time is the stop time), no temporary file left;
2. SIGTERM during the first of two runs: the first keeps its history (written), the second
   stops at once (SIGTERM is sticky), the process exits with 143 and says "terminated";
3. SIGINT during a long modal solve: "interrupted by user" in Model:modal, status 130,
   no modes file and no temporary file;
4. SIGTERM while a script writes the same CSV file again and again: no temporary file is
   left and the file is complete (every row has every column) -- a kill in the middle of a
   write would leave a .tmp or a cut file without the handler.
"""
import csv
import glob
import os
import signal
import subprocess
import sys
import tempfile
import time

from bl_check import check, finish_checks

BIN = os.environ["BALLAST_BIN"]


MODEL = """
local ballast = require "ballast"
local m = ballast.model()
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:section{ name = "sq", rectangle = { 0.2, 0.2 } }
m:beam{ from = {0, 0, 0}, to = {10, 0, 0}, n = 20, section = "sq", material = "steel" }
m:fix{ nodes = m:select{ near = {0, 0, 0} }, dof = "ux,uy,uz,rx" }
m:fix{ nodes = m:select{ near = {10, 0, 0} }, dof = "uy,uz,rx" }
local modes = m:modal{ count = 16, check = false }
local path = {}
for i = 0, 20 do path[#path + 1] = m:select{ near = { 10 * i / 20, 0, 0 } }[1] end
-- a load creeping at 1 mm/s over 10 m: 10^4 s of simulated time, hours of computing
local function run()
  return ballast.simulation{ model = m, modes = modes, progress = false,
    loads = { { path = path, force = {0, 0, -1e4}, speed = 0.001 } },
    probes = { mid = { node = path[11] } }, distance = 10, dt = 1e-5, every = 1e-3 }
end
"""

RUNS = MODEL + """
for k = 1, tonumber(arg[1]) do
  local sim = run()
  print("RUNNING " .. k); io.stdout:flush()
  local h = sim:run()
  print(("RETURNED %d interrupted=%s rows=%d t=%.9g"):format(k, tostring(h.interrupted), #h.t,
        h.t[#h.t]))
  h:write_csv("run" .. k .. ".csv")
  print("WRITTEN " .. k); io.stdout:flush()
end
print("END")
"""

MODAL = """
local ballast = require "ballast"
local m = ballast.model()
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:section{ name = "sq", rectangle = { 0.2, 0.2 } }
m:beam{ from = {0, 0, 0}, to = {100, 0, 0}, n = 4000, section = "sq", material = "steel" }
m:fix{ nodes = m:select{ near = {0, 0, 0} }, dof = "ux,uy,uz,rx" }
m:fix{ nodes = m:select{ near = {100, 0, 0} }, dof = "uy,uz,rx" }
print("SOLVING"); io.stdout:flush()
local modes = m:modal{ count = 300 }   -- ~8 s under ASan: the signal at 2 s lands inside it
                                        -- (count = 100 took < 2 s there: the test flaked)
modes:save("basis.modes")
print("SAVED")
"""

WRITES = MODEL + """
local sim = run()
sim:step(20000)
local h = sim:run(0.2)
print("WRITING " .. #h.t); io.stdout:flush()
for i = 1, 1e9 do h:write_csv("hist.csv") end
"""


def start(d, name, text, *args):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    env = dict(os.environ, BALLAST_QUIET="1")
    return subprocess.Popen([BIN, path, *args], cwd=d, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def wait_for(p, word, timeout=60):
    """Read stdout lines until one starts with word; returns the lines read."""
    lines, t0 = [], time.time()
    while time.time() - t0 < timeout:
        line = p.stdout.readline()
        if not line:
            break
        lines.append(line.strip())
        if line.startswith(word):
            return lines
    return lines


def finish(p, timeout=60):
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        check(False, "process did not end after the signal")
    return out, err


def csv_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def no_temporaries(d, what):
    left = [f for f in os.listdir(d) if ".tmp" in f]
    check(not left, f"{what}: no temporary file left ({left})")


with tempfile.TemporaryDirectory() as d:
    # 1. SIGINT during sim:run
    p = start(d, "one.lua", RUNS, "1")
    wait_for(p, "RUNNING")
    time.sleep(1.5)
    p.send_signal(signal.SIGINT)
    out, err = finish(p)
    lines = out.splitlines()
    check(p.returncode == 0, f"SIGINT in a run: the script goes on and ends with 0 "
          f"(got {p.returncode}; {err[-300:]!r})")
    ret = [l for l in lines if l.startswith("RETURNED 1")]
    check(ret and "interrupted=true" in ret[0], f"sim:run returned its history marked "
          f"interrupted ({lines})")
    check("END" in lines, "the script ran to its end")
    check("history kept" in err, "the interruption is reported on stderr")
    if ret and os.path.exists(os.path.join(d, "run1.csv")):
        nrows = int(ret[0].split("rows=")[1].split()[0])
        tstop = float(ret[0].split("t=")[1])
        head, rows = csv_rows(os.path.join(d, "run1.csv"))
        check(len(rows) == nrows and nrows > 10, f"the CSV has the {nrows} rows of the history "
              f"({len(rows)})")
        check(all(len(r) == len(head) for r in rows), "every CSV row complete")
        t = [float(r[0]) for r in rows]
        check(abs(t[-1] - tstop) < 1e-9 and t[0] == 0.0, f"CSV from t = 0 to the stop "
              f"{tstop} s ({t[0]} .. {t[-1]})")
        print(f"SIGINT: the run stopped at t = {tstop:.4g} s, {nrows} rows kept and written")
    else:
        check(False, "run1.csv written")
    no_temporaries(d, "SIGINT in a run")

with tempfile.TemporaryDirectory() as d:
    # 2. SIGTERM during the first of two runs
    p = start(d, "two.lua", RUNS, "2")
    wait_for(p, "RUNNING")
    time.sleep(1.5)
    p.send_signal(signal.SIGTERM)
    out, err = finish(p)
    lines = out.splitlines()
    check(p.returncode == 143, f"SIGTERM: exit status 143 (got {p.returncode}; {err[-300:]!r})")
    check("terminated (SIGTERM)" in err, "SIGTERM: says terminated")
    r1 = [l for l in lines if l.startswith("RETURNED 1")]
    r2 = [l for l in lines if l.startswith("RETURNED 2")]
    check(r1 and "interrupted=true" in r1[0] and "WRITTEN 1" in lines,
          f"SIGTERM: the first run's history kept and written ({lines})")
    check(r2 and int(r2[0].split("rows=")[1].split()[0]) <= 3,
          f"SIGTERM is sticky: the second run stops at once ({r2})")
    for k in (1, 2):
        f = os.path.join(d, f"run{k}.csv")
        if os.path.exists(f):
            head, rows = csv_rows(f)
            check(all(len(r) == len(head) for r in rows), f"run{k}.csv complete")
    no_temporaries(d, "SIGTERM in a run")
    print(f"SIGTERM: {r1[0] if r1 else '?'}; second run: {r2[0] if r2 else '?'}")

with tempfile.TemporaryDirectory() as d:
    # 3. SIGINT during a long modal solve
    p = start(d, "modal.lua", MODAL)
    wait_for(p, "SOLVING")
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    out, err = finish(p)
    check(p.returncode == 130, f"SIGINT in the modal solve: status 130 (got {p.returncode})")
    # "during modal: ..." when the solver's poll saw it first; the runner's own message when
    # the signal came between two core calls inside Model:modal (a loaded machine)
    check("interrupted by user" in err and "modal" in err, f"the interruption names the solve "
          f"({err[-300:]!r})")
    check("SAVED" not in out and not os.path.exists(os.path.join(d, "basis.modes")),
          "no modes file from an interrupted solve")
    no_temporaries(d, "SIGINT in a modal solve")
    print("modal:", [l for l in err.splitlines() if "interrupted" in l][:1])

with tempfile.TemporaryDirectory() as d:
    # 4. SIGTERM while writing a CSV over and over (atomic writes: temp + rename)
    p = start(d, "writes.lua", WRITES)
    lines = wait_for(p, "WRITING")
    nrow = int(lines[-1].split()[1]) if lines and lines[-1].startswith("WRITING") else -1
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    out, err = finish(p)
    check(p.returncode == 143, f"SIGTERM in a write loop: status 143 (got {p.returncode}; "
          f"{err[-300:]!r})")
    no_temporaries(d, "SIGTERM in a write loop")
    f = os.path.join(d, "hist.csv")
    if os.path.exists(f):
        head, rows = csv_rows(f)
        check(len(rows) == nrow and all(len(r) == len(head) for r in rows),
              f"the CSV is complete after the kill ({len(rows)} of {nrow} rows)")
    else:
        check(False, "hist.csv exists")

finish_checks()
