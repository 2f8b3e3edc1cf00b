#!/usr/bin/env python3
"""test_fault_inject_lua.py -- failure injection through the Lua bindings (issue 18): a
`ballast` script (a beam model, an .inp import, the modal solve, a moving-load simulation, a
CSV, a .vtu and a .modes file) is run with BALLAST_FAIL_ALLOC=N (core/ctx.h: the N-th counted
allocation of the process fails) for N spread over all the script's allocation points.  Each
run must either end normally (the fault fell after the script's last allocation, or CHOLMOD
recovered) or stop with the script error naming the failure ("... out of memory ..."), exit
status 1, and no temporary file; never a crash, a hang or (in the ASan build) a sanitizer
report -- LeakSanitizer then checks that the bindings free their temporaries on the error
path.  The C-level loop over every allocation point of each core operation is
tests/c/test_fault_inject.c; this one checks the binding layer on top, sampled.
"""
import os
import subprocess
import sys
import tempfile

from bl_check import check, finish_checks

BIN = os.environ["BALLAST_BIN"]
SRC = os.environ["BALLAST_SOURCE"]


SCRIPT = """
local ballast = require "ballast"
local m = ballast.model()
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:section{ name = "sq", rectangle = { 0.2, 0.2 } }
m:beam{ from = {0, 0, 0}, to = {10, 0, 0}, n = 20, section = "sq", material = "steel" }
m:fix{ nodes = m:select{ near = {0, 0, 0} }, dof = "ux,uy,uz,rx" }
m:fix{ nodes = m:select{ near = {10, 0, 0} }, dof = "uy,uz,rx" }
local modes = m:modal{ count = 8 }
modes:save("basis.modes")
local back = ballast.load_modes("basis.modes")
assert(#back.frequencies == #modes.frequencies)
local path = {}
for i = 0, 20 do path[#path + 1] = m:select{ near = { 10 * i / 20, 0, 0 } }[1] end
local sim = ballast.simulation{ model = m, modes = modes, progress = false,
  loads = { { path = path, force = {0, 0, -1e4}, speed = 20 } },
  probes = { mid = { node = path[11] } }, distance = 2, dt = 1e-4, every = 1e-3 }
local h = sim:run()
h:write_csv("run.csv")
local imp = ballast.import(arg[1])
ballast.write_vtu(m, "model.vtu")
print("END " .. ballast.memory().count .. " " .. #h.t .. " " .. imp.nnodes)
"""


def run(d, n):
    # one thread: the countdown is not atomic (ctx.h), so the N-th allocation is the same one
    # in every run
    env = dict(os.environ, BALLAST_QUIET="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    if n:
        env["BALLAST_FAIL_ALLOC"] = str(n)
    try:
        p = subprocess.run([BIN, "script.lua", os.path.join(SRC, "tests/data/mixed.inp")],
                           cwd=d, env=env, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "", "timeout"
    return p.returncode, p.stdout, p.stderr


with tempfile.TemporaryDirectory() as d:
    with open(os.path.join(d, "script.lua"), "w") as f:
        f.write(SCRIPT)
    rc, out, err = run(d, 0)
    check(rc == 0 and "END " in out, f"the script without a fault (rc {rc}: {err[-400:]!r})")
    total = int(out.split("END ")[1].split()[0]) if "END " in out else 0
    # the first 10 points, then about 36 more spread evenly beyond them (CHOLMOD's own
    # allocations are counted by the hook too, hence the margin past `total`)
    ns = list(range(1, 11)) + list(range(11, int(1.3 * total) + 2, max(1, total // 28)))
    if os.environ.get("FI_ALL"):   # the long run: every point (docs/robustness.md)
        ns = list(range(1, int(1.3 * total) + 2))
    stopped = ended = bad = 0
    for n in ns:
        for f in os.listdir(d):
            if f != "script.lua":
                os.remove(os.path.join(d, f))
        rc, out, err = run(d, n)
        left = [f for f in os.listdir(d) if ".tmp" in f]
        if rc == 0 and "END " in out:
            ended += 1
        elif rc == 1 and ("out of memory" in err or "status -2" in err):
            stopped += 1
        else:
            bad += 1
            check(False, f"BALLAST_FAIL_ALLOC={n}: exit status {rc}, stderr {err[-600:]!r}")
        if left:
            bad += 1
            check(False, f"BALLAST_FAIL_ALLOC={n}: temporary files left: {left}")
    check(stopped > 0.5 * len(ns), f"most runs stop with the failure ({stopped} of {len(ns)})")
    if not bad:
        check(True, "every run clean")
    print(f"{len(ns)} runs over about {total} allocation points: {stopped} stopped with "
          f"'out of memory', {ended} ran through, {bad} bad")

finish_checks()
