#!/usr/bin/env bash
# bench/modal.sh -- modal benchmark: ballast (bench_modal) vs SciPy eigsh (ARPACK + SuperLU
# shift-invert) on the same K, M (Matrix Market) and CalculiX ccx *FREQUENCY (ARPACK +
# SPOOLES) on the same mesh (.inp), in one run, with the same thread count for every tool
# (OMP_NUM_THREADS, OPENBLAS_NUM_THREADS, and CCX_NPROC_EQUATION_SOLVER for ccx).  Prints a
# table: wall time, CPU time, peak memory, largest relative frequency difference to ballast,
# and ballast against its floor (one factorization + 2.5 x modes block solves, measured by
# bench_modal on the same matrix: --floor).
#
#   bench/modal.sh [--build DIR] [--cells NX NY NZ] [--modes N] [--threads T] [--no-ccx]
#                  [--no-scipy] [--range FMIN FMAX [--band B]]
#   --range: every mode in [FMIN, FMAX] Hz instead of --modes (ccx: *FREQUENCY nev, FMIN, FMAX;
#   SciPy is skipped); --band -1|0|1 where ballast puts its shift (docs/api/modal.md)
#   default: 80 x 26 x 28 hex8 cells (~63 000 nodes, ~183 000 DOF), 300 modes, T = nproc
# Env: PEER_TIMEOUT (s, default 3600) bounds each peer.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"; cells=(80 26 28); modes=300; ccx=1; scipy=1; threads=$(nproc); range=(); band=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --cells) cells=("$2" "$3" "$4"); shift 4 ;;
    --modes) modes="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --no-ccx) ccx=0; shift ;;
    --no-scipy) scipy=0; shift ;;
    --range) range=(--range "$2" "$3"); scipy=0; shift 3 ;;
    --band) band=(--band "$2"); shift 2 ;;
    *) echo "modal.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
export OMP_NUM_THREADS=$threads OPENBLAS_NUM_THREADS=$threads CCX_NPROC_EQUATION_SOLVER=$threads
tmo="${PEER_TIMEOUT:-3600}"
out="$(mktemp -d /tmp/ballast-modal-bench.XXXXXX)"
peer="$here/bench/modal_peer.py"
rss() { awk '/Maximum resident set size/ {printf "%.1f", $6/1024}' "$1"; }
cpu() { awk '/User time|System time/ {s += $NF} END {printf "%.2f", s}' "$1"; }
wall() { awk '/Elapsed \(wall clock\)/ {n=split($8,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; printf "%.2f", s}' "$1"; }

echo "== ballast (${cells[*]} cells, $modes modes, $threads threads) in $out"
floor=(--floor); [ ${#range[@]} -gt 0 ] && floor=()   # the floor is defined for count solves
/usr/bin/time -v "$build/bench/bench_modal" --cells "${cells[@]}" --modes "$modes" "${floor[@]}" \
  "${range[@]}" "${band[@]}" \
  --mm "$out" --inp "$out/slab.inp" --freq "$out/ballast.freq" 2> "$out/ballast.time" \
  | tee "$out/ballast.log"
rows=("ballast (solve)|$(awk '/^BENCH ballast/ {print $3}' "$out/ballast.log")|$(awk '/^BENCH ballast/ {print $6}' "$out/ballast.log")|$(rss "$out/ballast.time")|0")

if [ "$scipy" = 1 ]; then
  echo "== scipy eigsh"
  if timeout "$tmo" /usr/bin/time -v /usr/bin/python3 "$peer" scipy "$out/K.mtx" "$out/M.mtx" \
       "$modes" "$out/scipy.freq" > "$out/scipy.log" 2> "$out/scipy.time"; then
    d=$(/usr/bin/python3 "$peer" compare "$out/ballast.freq" "$out/scipy.freq" | cut -d' ' -f1)
    rows+=("scipy eigsh (solve)|$(awk '/^BENCH scipy/ {print $3}' "$out/scipy.log")|$(awk '/^BENCH scipy/ {print $6}' "$out/scipy.log")|$(rss "$out/scipy.time")|$d")
  else rows+=("scipy eigsh|failed/timeout ${tmo}s|-|-|-"); fi
fi
if [ "$ccx" = 1 ]; then
  echo "== ccx *FREQUENCY"
  if (cd "$out" && timeout "$tmo" /usr/bin/time -v ccx -i slab > ccx.log 2> ccx.time); then
    /usr/bin/python3 "$peer" ccxdat "$out/slab.dat" 100000 "$out/ccx.freq" "${range[@]:1}"
    d=$(/usr/bin/python3 "$peer" compare "$out/ballast.freq" "$out/ccx.freq" | cut -d' ' -f1)
    rows+=("ccx 2.20 (whole run)|$(wall "$out/ccx.time")|$(cpu "$out/ccx.time")|$(rss "$out/ccx.time")|$d")
  else rows+=("ccx 2.20|failed/timeout ${tmo}s|-|-|-"); fi
fi
echo
printf "%-24s %10s %10s %14s %22s\n" "solver" "wall [s]" "CPU [s]" "peak RSS [MB]" "max |df|/f vs ballast"
for r in "${rows[@]}"; do IFS='|' read -r a b c d e <<< "$r"; printf "%-24s %10s %10s %14s %22s\n" "$a" "$b" "$c" "$d" "$e"; done
b=$(awk '/^BENCH ballast/ {print $6}' "$out/ballast.log")
for r in "${rows[@]:1}"; do IFS='|' read -r a w t c d <<< "$r"
  case "$t" in *[!0-9.]*|"") ;; *) awk -v a="$a" -v t="$t" -v b="$b" 'BEGIN {printf "CPU-time speed-up of ballast over %s: %.1fx\n", a, t/b}' ;; esac
done
b=$(awk '/^BENCH ballast/ {print $3}' "$out/ballast.log")
for r in "${rows[@]:1}"; do IFS='|' read -r a w t c d <<< "$r"
  case "$w" in *[!0-9.]*|"") ;; *) awk -v a="$a" -v w="$w" -v b="$b" 'BEGIN {printf "wall-time speed-up of ballast over %s: %.1fx\n", a, w/b}' ;; esac
done
echo "(every tool ran with $threads thread(s); CPU time is the fairer figure on a shared machine)"
awk '/factorization|block solves|orthogonalization|Rayleigh|sparse products|Sturm check|residuals \+|total|floor/' "$out/ballast.log"
