#!/usr/bin/env bash
# tools/setup.sh -- install what ballast needs on Debian 12 (when missing) and build it.
#
#   tools/setup.sh [--build-dir DIR] [--sanitize] [--no-build] [--no-mpi]
#
# --no-mpi builds without the PETSc/SLEPc backend (sequential MUMPS, no MPI in the process).
#
# Packages come from Debian only (see README "Dependencies").  Installing needs root (or
# sudo); when every package is present nothing is installed and no root is needed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
sanitize=OFF
do_build=1
mpi=ON
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --no-build) do_build=0; shift ;;
    --no-mpi) mpi=OFF; shift ;;
    *) echo "setup.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

# Build tools, the linked libraries, and the test peers (CalculiX, python3 for the pty
# REPL tests and the SciPy benchmark peer); clang + its libFuzzer runtime for the readers'
# fuzzing (tools/fuzz.sh, run by CI); PETSc + SLEPc (with Open MPI and MUMPS) for the
# distributed modal backend and the sweeps over mpirun ranks (docs/mpi.md).
PACKAGES=(
  build-essential cmake pkg-config
  lua5.4 liblua5.4-dev
  libsuitesparse-dev liblapacke-dev libopenblas-dev libmumps-seq-dev libfftw3-dev
  libosmesa6-dev libpng-dev libreadline-dev
  calculix-ccx
  python3 python3-pexpect python3-numpy python3-scipy python3-meshio
  clang libclang-rt-14-dev
  petsc-dev slepc-dev openmpi-bin
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$do_build" = 1 ]; then
  werror=OFF
  if [ "${CI:-}" = "true" ] || [ "$sanitize" = ON ]; then werror=ON; fi
  cmake -S "$here" -B "$build" -DBL_WERROR="${BL_WERROR:-$werror}" -DBL_SANITIZE="$sanitize" -DBL_MPI="$mpi" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.cmake.log" 2>&1 \
    || { cat "$build.cmake.log" >&2; exit 1; }
  if ! cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1; then
    grep -E "error|warning" -A3 "$build.build.log" | head -60 >&2
    echo "setup: build failed (full log: $build.build.log)" >&2
    exit 1
  fi
  echo "setup: built $build/ballast"
fi
