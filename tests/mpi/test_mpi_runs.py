#!/usr/bin/env python3
"""test_mpi_runs.py -- ballast under `mpirun -n 2` (issue 19; docs/mpi.md):

1. model:modal{backend = "slepc"} from a script on 2 ranks: the frequencies equal the serial
   CHOLMOD solver's on the same model to 1e-8, the Sturm count is the mode count, the
   .modes file it saves loads back into the serial world (same format, same fingerprint),
   and a moving-load run on the SLEPc modes gives the serial modes' probe peak to 1e-6
   (everything downstream unchanged); only rank 0 prints (one copy of the output);
2. a sweep: the seed's bridge-approach study (examples/bridge_approach_study.lua, small)
   run serially and on 2 ranks gives byte-identical summary.csv (one OpenBLAS thread per
   process in both), both ranks ran cases, and the report names the 2 ranks;
   the same study as a job array: shard tasks BALLAST_STUDY_SHARD=0/2 and 1/2, then a
   merge run, gives the same summary again (docs/slurm_sweep.sh);
3. a script error on one rank only ends the whole run at once (non-zero status, the
   message on stderr) instead of leaving rank 0 waiting in a collective.
"""
import os
import subprocess
import sys
import tempfile
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "py"))
from bl_check import check, finish_checks  # noqa: E402

BIN = os.environ["BALLAST_BIN"]
SRC = os.environ["BALLAST_SOURCE"]
MPIEXEC = os.environ.get("BL_MPIEXEC", "mpiexec")


def run(args, env=None, timeout=600):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run(args, capture_output=True, text=True, env=e, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def mpirun(*args, env=None, timeout=600):
    return run([MPIEXEC, "-n", "2", "--oversubscribe", BIN] + list(args), env=env,
               timeout=timeout)


MODAL = r"""
local ballast = require "ballast"
local m = ballast.model()
m:material{ name = "c", E = 30e9, nu = 0.2, rho = 2400 }
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:section{ name = "rail", rectangle = { 0.15, 0.17 } }
m:block{ box = {{0, -1, -0.5}, {6, 1, 0}}, n = {24, 6, 3}, material = "c", part = "slab" }
m:fix{ nodes = m:select{ plane = { point = {0, 0, -0.5}, normal = {0, 0, 1} } }, dof = "all" }
local rail = m:beam{ from = {0, 0, 0.2}, to = {6, 0, 0.2}, n = 24, section = "rail", material = "steel" }
m:spring{ a = rail, ground = true, dir = "z", k = 5e7 }
m:fix{ nodes = rail, dof = "ux,uy,rx,rz" }
local ser = m:modal{ count = 40, check = false }
local par = m:modal{ count = 40, backend = "slepc" }
local d = 0
for i = 1, 40 do d = math.max(d, math.abs(par.frequencies[i] - ser.frequencies[i]) / ser.frequencies[i]) end
local dir = arg[1]
par:save(dir .. "/slepc.modes")
local back = ballast.load_modes(dir .. "/slepc.modes", m)
local path = {}
for i = 0, 24 do path[#path + 1] = m:select{ near = { 6 * i / 24, 0, 0.2 } }[1] end
local function peak(modes)
  local h = ballast.simulation{ model = m, modes = modes, progress = false,
    loads = { { path = path, force = {0, 0, -1e5}, speed = 30 } },
    probes = { mid = { node = path[13] } }, distance = 5, dt = 1e-4 }:run()
  local p = 0
  for _, v in ipairs(h.probes.mid.uz) do p = math.max(p, math.abs(v)) end
  return p
end
local ps, pp = peak(ser), peak(back)
print(string.format("RESULT ranks=%d ndof=%d dfreq=%.3e sturm=%d f1=%.9g peak_serial=%.12g peak_slepc=%.12g dpeak=%.3e",
  ballast.mpi.size(), par.ndof or 0, d, par.sturm_count, par.frequencies[1], ps, pp, math.abs(ps - pp) / ps))
"""

FAIL_ON_ONE = r"""
local ballast = require "ballast"
if ballast.mpi.rank() == 1 then error("only rank 1 fails") end
ballast.mpi.barrier()
print("NOT REACHED")
"""


def test_modal(tmp):
    path = os.path.join(tmp, "modal.lua")
    with open(path, "w") as f:
        f.write(MODAL)
    rc, out, err = mpirun(path, tmp)
    lines = [l for l in out.splitlines() if l.startswith("RESULT")]
    check(rc == 0, f"slepc script exit {rc}: {err[-2000:]}")
    check(len(lines) == 1, f"one copy of the output (rank 0 only), got {len(lines)}: {out[-500:]}")
    if not lines:
        return
    print(lines[0])
    kv = dict(t.split("=", 1) for t in lines[0].split()[1:])
    check(kv["ranks"] == "2", "2 ranks")
    check(float(kv["dfreq"]) <= 1e-8, f"frequencies slepc vs serial {kv['dfreq']} > 1e-8")
    check(kv["sturm"] == "40", f"Sturm count {kv['sturm']} != 40")
    check(float(kv["dpeak"]) <= 1e-6, f"moving-load peak on slepc modes differs {kv['dpeak']}")
    check(float(kv["peak_serial"]) > 1e-5, f"the load deflects the rail ({kv['peak_serial']} m)")


def test_study(tmp):
    script = os.path.join(SRC, "examples", "bridge_approach_study.lua")
    # the same OpenBLAS thread count in both runs (a rank has one core under mpirun): BLAS
    # reductions round differently with another count (last digit of a 10-digit field)
    env = {"BALLAST_SMALL": "1", "BALLAST_QUIET": "1", "BALLAST_JOBS": "1",
           "OPENBLAS_NUM_THREADS": "1"}
    a, b = os.path.join(tmp, "serial"), os.path.join(tmp, "ranks")
    rc, out, err = run([BIN, script, a], env=env)
    check(rc == 0, f"serial study exit {rc}: {err[-2000:]}")
    rc, out, err = mpirun(script, b, env=env)
    check(rc == 0, f"2-rank study exit {rc}: {err[-2000:]}")
    try:
        sa = open(os.path.join(a, "summary.csv")).read()
        sb = open(os.path.join(b, "summary.csv")).read()
    except OSError as e:
        check(False, f"summary missing: {e}")
        return
    nrows = len(sa.splitlines()) - 1
    print(f"study: {nrows} summary rows; identical: {sa == sb}")
    check(nrows >= 2, f"the study has rows ({nrows})")
    check(sa == sb, "2-rank summary.csv equals the serial one byte for byte")
    check("rank 0/2 case" in err and "rank 1/2 case" in err, "both ranks ran cases: " + err[-800:])
    rep = open(os.path.join(b, "report.md")).read()
    check("2 MPI ranks" in rep, "the report names the ranks")
    # a scheduler's job array: two shard tasks, then the merge run (every case kept)
    c = os.path.join(tmp, "shards")
    for k in (0, 1):
        rc, out, err = run([BIN, script, c], env=dict(env, BALLAST_STUDY_SHARD=f"{k}/2"))
        check(rc == 0, f"shard {k}/2 exit {rc}: {err[-1500:]}")
    ncase = len([f for f in os.listdir(os.path.join(c, "cases")) if f.endswith(".lua")])
    check(not os.path.exists(os.path.join(c, "summary.csv")), "a shard task writes no summary")
    rc, out, err = run([BIN, script, c], env=env)
    check(rc == 0, f"merge run exit {rc}: {err[-1500:]}")
    sc = open(os.path.join(c, "summary.csv")).read() if rc == 0 else ""
    print(f"job array: {ncase} cases from 2 shard tasks; merged summary identical: {sc == sa}")
    check(sc == sa, "job-array summary equals the serial one byte for byte")


def test_fail_on_one(tmp):
    path = os.path.join(tmp, "fail.lua")
    with open(path, "w") as f:
        f.write(FAIL_ON_ONE)
    try:
        rc, out, err = mpirun(path, timeout=60)
    except subprocess.TimeoutExpired:
        check(False, "an error on one rank left the run hanging")
        return
    check(rc != 0, "non-zero status")
    check("only rank 1 fails" in err, "the message is on stderr: " + err[-500:])
    check("NOT REACHED" not in out, "rank 0 did not pass the barrier")


with tempfile.TemporaryDirectory(dir=os.environ.get("BALLAST_TEST_TMP")) as tmp:
    test_modal(tmp)
    test_fail_on_one(tmp)
    test_study(tmp)
finish_checks()
