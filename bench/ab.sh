#!/usr/bin/env bash
# Times two builds of the peer-scene benchmark against each other on this
# host, whose slow phases come and go within seconds: their runs alternate
# (A B B A A B ...), and the ratio B/A is taken round by round, of whole
# runs and of each run's fastest 100-step batch. Prints the medians.
#   bench/ab.sh OLD_PEER_SCENE NEW_PEER_SCENE [ROUNDS] -- [peer_scene options]
#   e.g. bench/ab.sh /tmp/old/peer_scene target/release/examples/peer_scene 10 -- --scene 1 --n 128 --substeps 2000
set -euo pipefail
a=$1; b=$2; rounds=${3:-10}
shift 3 || shift $#
[ "${1:-}" = "--" ] && shift
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--scene 1 --n 128 --threads 2 --substeps 2000)
field() { python3 -c "import json,sys; print(json.loads(sys.stdin.readline())['$1'])"; }
: > /tmp/ab.$$
for r in $(seq 1 "$rounds"); do
  order=(a b); [ $((r % 2)) -eq 0 ] && order=(b a)
  declare -A whole fast
  for w in "${order[@]}"; do
    bin=$a; [ "$w" = b ] && bin=$b
    out=$("$bin" "${args[@]}")
    whole[$w]=$(field vertex_substeps_per_s <<<"$out")
    fast[$w]=$(field batch_rate_fastest <<<"$out")
  done
  echo "${whole[a]} ${whole[b]} ${fast[a]} ${fast[b]}" >> /tmp/ab.$$
done
python3 - /tmp/ab.$$ <<'PY'
import sys, statistics as st
rows=[list(map(float,l.split())) for l in open(sys.argv[1])]
med=lambda xs: st.median(xs)
print(f"{len(rows)} rounds; whole runs: A median {med([r[0] for r in rows]):.3e}, B median {med([r[1] for r in rows]):.3e} vertex-substeps/s, B/A median {med([r[1]/r[0] for r in rows]):.4f}")
q=sorted(r[3]/r[2] for r in rows)
print(f"fastest batches: A median {med([r[2] for r in rows]):.3e}, B median {med([r[3] for r in rows]):.3e}, B/A median {med(q):.4f} (range {q[0]:.4f} .. {q[-1]:.4f})")
PY
rm -f /tmp/ab.$$
