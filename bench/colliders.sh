#!/usr/bin/env bash
# Speed of scene 1's cloth with other colliders than its lone sphere (issue
# 20's table): each variant's vertex-substeps per second and its slowdown
# against the lone sphere, medians of REPEAT rounds; variants alternate
# within a round so the host's slow spells fall on all of them alike.
# Give one peer_scene binary or two (before, after) to compare builds.
#   bash bench/colliders.sh [PEER_SCENE [PEER_SCENE_2]]
#   N=128 SUBSTEPS=4000 REPEAT=5 bash bench/colliders.sh /tmp/old target/release/examples/peer_scene
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -eq 0 ]; then
  (cd "$root" && cargo build --release -q -p drape --example peer_scene)
  set -- "$root/target/release/examples/peer_scene"
fi
N=${N:-128}; SUBSTEPS=${SUBSTEPS:-4000}; REPEAT=${REPEAT:-3}; THREADS=${THREADS:-2}
VARIANTS=${VARIANTS:-"sphere moving-sphere box mesh-sphere sphere,plane plane,sphere,box plane,sphere,box,mesh-sphere"}
out=$(mktemp)
for r in $(seq 1 "$REPEAT"); do
  for v in $VARIANTS; do
    for bin in "$@"; do
      rate=$("$bin" --scene 1 --n "$N" --threads "$THREADS" --substeps "$SUBSTEPS" --colliders "$v" | python3 -c "import json,sys; print(json.loads(sys.stdin.readline())['vertex_substeps_per_s'])")
      echo "$bin $v $rate" >> "$out"
    done
  done
done
python3 - "$out" "$@" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1])]
bins = sys.argv[2:]
variants = list(dict.fromkeys(r[1] for r in rows))
med = {(b, v): st.median(float(r[2]) for r in rows if r[0] == b and r[1] == v) for b in bins for v in variants}
print("variant".ljust(20) + "".join(f"{'build ' + str(i + 1):>26}" for i in range(len(bins))))
for v in variants:
    cells = "".join(f"{med[(b, v)]:>14.3e} {med[(b, 'sphere')] / med[(b, v)]:>5.2f}x slower" if v != "sphere" else f"{med[(b, v)]:>14.3e}            1" for b in bins)
    print(v.ljust(20) + cells)
for i, b in enumerate(bins):
    print(f"build {i + 1}: {b}")
PY
rm -f "$out"
