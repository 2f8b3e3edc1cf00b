#!/usr/bin/env bash
# tools/test.sh -- set everything up, build with -Werror, run the test suite, then build
# once more with AddressSanitizer + UndefinedBehaviorSanitizer and run the suite again
# (serial configuration), then the MPI tests in a sanitizer build with MPI.
#
#   tools/test.sh [--no-sanitize] [ctest args...]     (default: all tests but label `slow`)
# Exit status is non-zero if any build or test fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=1
if [ "${1:-}" = "--no-sanitize" ]; then sanitize=0; shift; fi
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(-LE slow)
jobs="$(nproc)"

BL_WERROR=ON "$here/tools/setup.sh" --build-dir "$here/build"
echo "== test suite (build/) =="
ctest --test-dir "$here/build" --output-on-failure -j"$jobs" "${args[@]}"

if [ "$sanitize" = 1 ]; then
  # The sanitizer build of the whole suite is the serial configuration (--no-mpi: sequential
  # MUMPS, no MPI in the process).  Open MPI leaks at MPI_Init/MPI_Finalize by design, in
  # frames that LeakSanitizer's fast unwinder cannot name ("unknown module"), so they cannot
  # be suppressed by library without the slow full unwinder, which every test would pay.
  "$here/tools/setup.sh" --build-dir "$here/build-asan" --sanitize --no-mpi
  echo "== test suite under ASan+UBSan (build-asan/) =="
  # OpenBLAS threads and CHOLMOD are fine under ASan; leaks in system libraries (readline,
  # OSMesa's llvmpipe, Open MPI) are suppressed in tools/lsan.supp, ballast's own are not.
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=0" \
  LSAN_OPTIONS="suppressions=$here/tools/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  OPENBLAS_NUM_THREADS=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j"$jobs" "${args[@]}"

  # The MPI code (core/par, the SLEPc backend, ballast.mpi, sweeps over ranks) under
  # ASan+UBSan: a sanitizer build with MPI, only what the `mpi` tests run, with the full
  # unwinder so that Open MPI's own leaks carry their library's name (tools/lsan.supp).
  if [ -n "$(pkg-config --modversion slepc 2>/dev/null)" ]; then
    echo "== MPI tests under ASan+UBSan (build-asan-mpi/) =="
    cmake -S "$here" -B "$here/build-asan-mpi" -DBL_WERROR=ON -DBL_SANITIZE=ON -DBL_MPI=ON \
          -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$here/build-asan-mpi.cmake.log" 2>&1 \
      || { cat "$here/build-asan-mpi.cmake.log" >&2; exit 1; }
    cmake --build "$here/build-asan-mpi" -j"$jobs" --target ballast test_modal_slepc \
          > "$here/build-asan-mpi.build.log" 2>&1 \
      || { grep -E "error|warning" -A3 "$here/build-asan-mpi.build.log" | head -60 >&2; exit 1; }
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:fast_unwind_on_malloc=0" \
    LSAN_OPTIONS="suppressions=$here/tools/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    OPENBLAS_NUM_THREADS=1 \
      ctest --test-dir "$here/build-asan-mpi" --output-on-failure -j"$jobs" -L mpi
  fi
fi
