#!/usr/bin/env bash
# Side-by-side benchmark: drape against the peer simulators of ../shared/peers
# (Taichi, NVIDIA Newton; Warp's old warp.sim optional), on the two scenes of
# ../shared/peers/common.py with exactly their parameters, in one run on one
# machine. Prints one table (vertex-substeps per second, drape's ratio to each
# peer) and the correctness checks of the final meshes.
#
#   bash bench/peers.sh                  # N = 64 128 256, scene 1; scene 2 at 64 and 128
#   SIZES="128" SUBSTEPS=3000 bash bench/peers.sh
#   NO_PEERS=1 bash bench/peers.sh       # drape only
#   REPEAT=5 bash bench/peers.sh         # runs of each simulator per row (default 3)
#
# Each row is the run with the median rate of REPEAT runs (this host's slow
# spells move a single run by ±30 %), for drape and for the peers alike.
#
# The peers are installed into a virtual environment the first time
# (shared/peers/setup.sh, ~1 GB from PyPI); a peer that cannot be installed or
# run is reported, not fatal. Results go to target/peers/results.jsonl.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
peers=${PEERS_DIR:-$root/../shared/peers}
out=$root/target/peers
mkdir -p "$out"
json=$out/results.jsonl
: >"$json"
: >"$out/checks.jsonl"
SIZES=${SIZES:-"64 128 256"}
SIZES2=${SIZES2:-"64 128"}
SUBSTEPS=${SUBSTEPS:-2000}
THREADS=${THREADS:-2}
REPEAT=${REPEAT:-3}

(cd "$root" && cargo build --release -q -p drape --example peer_scene) || { echo "drape did not build" >&2; exit 1; }
drape=$root/target/release/examples/peer_scene

PY=""
if [ -z "${NO_PEERS:-}" ]; then
  if [ -f "$peers/setup.sh" ]; then
    PY=$(bash "$peers/setup.sh" 2>"$out/setup.log") || { echo "peers: install failed (see $out/setup.log); drape only" >&2; PY=""; }
  else
    echo "peers: $peers/setup.sh not found; drape only" >&2
  fi
fi

run_peer() { # name, then the command; appends its JSON line or reports the failure
  local name=$1; shift
  if ! "$@" --json "$json" >"$out/last.log" 2>&1; then
    echo "peer $name failed: $(tail -n 1 "$out/last.log")" >&2
  fi
}

for n in $SIZES; do
  for _ in $(seq "$REPEAT"); do
    "$drape" --scene 1 --n "$n" --threads "$THREADS" --substeps "$SUBSTEPS" --json "$json" --obj "$out/drape_s1_$n.obj" >/dev/null
    if [ -n "$PY" ]; then
      run_peer taichi "$PY" "$peers/taichi_cloth.py" --scene 1 --n "$n" --threads "$THREADS" --substeps "$SUBSTEPS"
      run_peer newton "$PY" "$peers/newton_cloth.py" --solver semi_implicit --scene 1 --n "$n" --substeps "$((SUBSTEPS / 2))"
    fi
  done
done
for n in $SIZES2; do
  # Throughput with marbles (back-up, then separate), and a full 1.5 s run for the self-intersection check.
  for _ in $(seq "$REPEAT"); do
    "$drape" --scene 2 --n "$n" --threads "$THREADS" --substeps "$((SUBSTEPS / 2))" --marbles back-up --json "$json" >/dev/null
    "$drape" --scene 2 --n "$n" --threads "$THREADS" --substeps "$((SUBSTEPS / 2))" --marbles separate --json "$json" >/dev/null
    if [ -n "$PY" ]; then
      run_peer taichi "$PY" "$peers/taichi_cloth.py" --scene 2 --n "$n" --threads "$THREADS" --substeps "$((SUBSTEPS / 2))"
      run_peer newton "$PY" "$peers/newton_cloth.py" --solver semi_implicit --scene 2 --n "$n" --substeps "$((SUBSTEPS / 4))"
    fi
  done
done
"$drape" --scene 2 --n 64 --threads "$THREADS" --sim-time 1.5 --marbles back-up --json "$out/checks.jsonl" --obj "$out/drape_s2_64.obj" >/dev/null
"$drape" --scene 2 --n 64 --threads "$THREADS" --sim-time 1.5 --marbles off --json "$out/checks.jsonl" --obj "$out/drape_s2_64_noself.obj" >/dev/null

python3 - "$json" "$out/checks.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
def key(r):
    sc = r.get("self_collision")
    mode = "" if r["scene"] == 1 else (sc if isinstance(sc, str) else ("on" if sc else "off"))
    return (r["scene"], r["n"])
runs = {}
for r in rows:
    name = r["peer"] if r["peer"] != "drape" or r["scene"] == 1 else f"drape ({r['self_collision']})"
    runs.setdefault(key(r), {}).setdefault(name, []).append(r)
# Each simulator's row: its run with the median rate.
table = {k: {name: sorted(rs, key=lambda r: r["vertex_substeps_per_s"])[(len(rs) - 1) // 2] for name, rs in sims.items()} for k, sims in runs.items()}
counts = {k: {name: len(rs) for name, rs in sims.items()} for k, sims in runs.items()}
peers = ["taichi", "newton"]
print(f"{'scene':>5} {'N':>5} {'simulator':<22} {'runs':>4} {'vertex-substeps/s':>18} {'x taichi':>9} {'x newton':>9} {'best 100':>10}  check")
for (scene, n), sims in sorted(table.items()):
    for name, r in sims.items():
        if name in peers:
            continue
        ratio = lambda p: f"{r['vertex_substeps_per_s'] / sims[p]['vertex_substeps_per_s']:.1f}" if p in sims else "-"
        chk = f"min d-R {r['min_dist_minus_radius']:.2e}, inside {r['n_inside']}" if scene == 1 else f"overlaps left {r.get('overlapping_marble_pairs_max', '-')}"
        best = f"{r['batch_rate_fastest']:.3e}" if "batch_rate_fastest" in r else "-"
        print(f"{scene:>5} {n:>5} {name:<22} {counts[(scene, n)][name]:>4} {r['vertex_substeps_per_s']:>18.3e} {ratio('taichi'):>9} {ratio('newton'):>9} {best:>10}  {chk}")
    for p in peers:
        if p in sims:
            r = sims[p]
            chk = f"min d-R {r['min_dist_minus_radius']:.2e}, inside {r['n_inside']}" if scene == 1 else ""
            print(f"{scene:>5} {n:>5} {p:<22} {counts[(scene, n)][p]:>4} {r['vertex_substeps_per_s']:>18.3e} {'':>9} {'':>9} {'':>10}  {chk}")
print("rates: each simulator's median run of those listed; ratios compare the medians")
print("best 100: in drape's median run, its fastest batch of 100 steps (the host's noise barely touches it)")
for l in open(sys.argv[2]):
    r = json.loads(l)
    print(f"scene 2, N = {r['n']}, 1.5 s, marbles {r['self_collision']}: {r['self_intersections']} crossing triangle pairs in the final mesh")
PY
