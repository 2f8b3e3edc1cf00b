#!/usr/bin/env bash
# tools/fuzz.sh -- build the libFuzzer harnesses of tests/fuzz/ with clang (ASan + UBSan)
# and run each for SECONDS (default 60) on its seed corpus (tests/fuzz/corpus/<name>/).
# Crashes are written to build-fuzz/crash-* with the input that caused them.
#   bash tools/fuzz.sh [SECONDS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secs="${1:-60}"
b="$here/build-fuzz"
command -v clang > /dev/null || { echo "fuzz.sh: clang is needed (apt-get install clang)" >&2; exit 2; }
CC=clang cmake -S "$here" -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer" > "$b.cmake.log" 2>&1
cmake --build "$b" -j"$(nproc)" --target blcontact blmodal blio blfe blbase > "$b.build.log" 2>&1
inc="-I$here/core -I$here/core/fe -I$here/core/io -I$here/core/modal -I$here/core/contact -I$here/tests/fuzz"
libs="$b/core/libblcontact.a $b/core/libblmodal.a $b/core/libblio.a $b/core/libblfe.a $b/core/libblbase.a -ldmumps_seq -lcholmod -llapacke -lopenblas -lm"
status=0
for src in "$here"/tests/fuzz/fuzz_*.c; do
  name="$(basename "$src" .c)"
  corpus="$here/tests/fuzz/corpus/${name#fuzz_}"
  clang -g -fsanitize=address,undefined,fuzzer -fno-sanitize-recover=all $inc "$src" $libs -o "$b/$name"
  work="$b/corpus-${name#fuzz_}"
  extra=""
  [ "$name" = fuzz_profile ] && extra="$here/data/profiles"   # the shipped profiles as seeds
  mkdir -p "$work"
  echo "fuzz.sh: $name for $secs s"
  (cd "$b" && "./$name" -seed=1 -max_total_time="$secs" -rss_limit_mb=4096 -max_len=65536 "$work" "$corpus" $extra) \
    > "$b/$name.log" 2>&1 || { status=1; grep -aE "ERROR|SUMMARY" "$b/$name.log" | head -5 >&2; }
  grep -aE "^Done" "$b/$name.log" || true   # -a: a log may quote binary input bytes
done
exit $status
