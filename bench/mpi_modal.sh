#!/usr/bin/env bash
# bench/mpi_modal.sh -- the distributed modal backend on one machine (issue 19): a long hex8
# block (a track-like bar, base fixed) solved by
#   1. the serial CHOLMOD block Lanczos (model:modal{}, 1 process),
#   2. the SLEPc backend on 1 rank, and
#   3. the SLEPc backend on 2 ranks (mpirun -n 2),
# each process with OPENBLAS_NUM_THREADS=T (default 1: 2 ranks x 1 thread use the 2 cores
# as the serial run with T = 2 would).  Prints wall time, factorization / iteration / Sturm
# phases, peak resident memory per rank (VmHWM) and the largest relative frequency
# difference to the serial solver.
#
#   bench/mpi_modal.sh [--nx 600 --ny 30 --nz 18] [--modes 20] [--threads T] [--build DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
nx=600 ny=30 nz=18 modes=20 threads=1 build="$here/build" skip_serial=0
while [ $# -gt 0 ]; do
  case "$1" in
    --nx) nx="$2"; shift 2 ;;
    --ny) ny="$2"; shift 2 ;;
    --nz) nz="$2"; shift 2 ;;
    --modes) modes="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --no-serial) skip_serial=1; shift ;;
    *) echo "mpi_modal.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
bin="$build/ballast"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
export OPENBLAS_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" BALLAST_QUIET=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lua="$here/bench/mpi_modal.lua"

run() {   # name, then the command
  local name="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" 2> "$out/$name.err" || { echo "$name failed:"; tail -20 "$out/$name.err"; return 1; }
  t1=$(date +%s.%N)
  echo "$(echo "$t1 - $t0" | bc)" > "$out/$name.proc"
}

[ "$skip_serial" = 1 ] || run serial "$bin" "$lua" "$nx" "$ny" "$nz" "$modes" cholmod "$out/serial.txt"
run slepc1 mpirun -n 1 --bind-to none "$bin" "$lua" "$nx" "$ny" "$nz" "$modes" slepc "$out/slepc1.txt"
run slepc2 mpirun -n 2 --bind-to core --oversubscribe "$bin" "$lua" "$nx" "$ny" "$nz" "$modes" slepc "$out/slepc2.txt"

python3 - "$out" "$skip_serial" <<'PY'
import sys, os, re
out, skip = sys.argv[1], sys.argv[2] == "1"
def load(name):
    d, f = {}, []
    for line in open(os.path.join(out, name + ".txt")):
        k, v = line.split()
        if k == "f": f.append(float(v))
        else: d[k] = float(v)
    err = open(os.path.join(out, name + ".err")).read()
    mem = [float(m) for m in re.findall(r"MEM rank \d+ VmHWM (\d+) MB", err)]
    d["mem"] = max(mem) if mem else float("nan")
    d["memsum"] = sum(mem)
    d["proc"] = float(open(os.path.join(out, name + ".proc")).read())
    return d, f
rows = []
ref = None
for name, label in (("serial", "serial CHOLMOD (1 process)"), ("slepc1", "SLEPc, 1 rank"),
                    ("slepc2", "SLEPc, 2 ranks")):
    if name == "serial" and skip: continue
    d, f = load(name)
    if ref is None and name == "serial": ref = f
    df = max(abs(a - b) / b for a, b in zip(f, ref)) if ref and name != "serial" else float("nan")
    rows.append((label, d, df))
d0 = rows[0][1]
print(f"model: {int(d0['ndof'])} DOF, {len(ref or [])} modes; OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']} per process")
print(f"{'run':28s} {'solve [s]':>10s} {'factor':>8s} {'iterate':>8s} {'Sturm':>8s} {'RHS':>6s} {'nnz(L)':>10s} {'peak/rank':>10s} {'sum':>9s} {'process':>8s} {'max df/f':>9s}")
for label, d, df in rows:
    print(f"{label:28s} {d['wall']:10.2f} {d['factor']:8.2f} {d['solve']:8.2f} {d['sturm']:8.2f} {int(d['rhs']):6d} {d['nnz_L']:10.3g} {d['mem']:8.0f} MB {d['memsum']:6.0f} MB {d['proc']:7.1f}s {df:9.2e}")
PY
