#!/usr/bin/env bash
# Growth of the cost per vertex-substep with the cloth's size (issue 6: at
# 512² within 1.5× of 64²), for scene 1 and for scene 2 with back-up marbles
# (parameters of ../shared/peers/common.py). Each size runs ROUNDS times,
# interleaved, and the median is taken, so the sizes see the same machine.
#
#   bash bench/growth.sh                      # N = 64 128 256 512, 2 threads
#   SIZES="64 512" ROUNDS=5 bash bench/growth.sh
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
SIZES=${SIZES:-"64 128 256 512"}
THREADS=${THREADS:-2}
ROUNDS=${ROUNDS:-3}
WORK=${WORK:-4e8} # vertex-substeps timed per run (at least 200 substeps)
(cd "$root" && cargo build --release -q -p drape --example peer_scene) || { echo "drape did not build" >&2; exit 1; }
drape=$root/target/release/examples/peer_scene
out=$root/target/growth
mkdir -p "$out"
: >"$out/results.txt"
for r in $(seq "$ROUNDS"); do
  for scene in 1 2; do
    for n in $SIZES; do
      steps=$(awk -v w="$WORK" -v n="$n" 'BEGIN { s = int(w / (n * n)); if (s < 200) s = 200; print s }')
      line=$("$drape" --scene "$scene" --n "$n" --threads "$THREADS" --substeps "$steps" --marbles back-up)
      rate=$(echo "$line" | grep -o '"vertex_substeps_per_s": [0-9.e+]*' | cut -d' ' -f2)
      echo "$scene $n $rate" >>"$out/results.txt"
    done
  done
done
echo "cost per vertex-substep, median of $ROUNDS interleaved runs, $THREADS threads ($(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
echo "| scene | N | vertex-substeps/s | ns per vertex-substep | ÷ 64² |"
echo "|---|---|---|---|---|"
for scene in 1 2; do
  base=""
  for n in $SIZES; do
    med=$(awk -v s="$scene" -v n="$n" '$1 == s && $2 == n { print $3 }' "$out/results.txt" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
    ns=$(awk -v r="$med" 'BEGIN { printf "%.2f", 1e9 / r }')
    [ -z "$base" ] && base=$ns
    label=$([ "$scene" = 1 ] && echo "1" || echo "2, back-up marbles")
    echo "| $label | $n | $med | $ns | $(awk -v a="$ns" -v b="$base" 'BEGIN { printf "%.2f", a / b }') |"
  done
done
