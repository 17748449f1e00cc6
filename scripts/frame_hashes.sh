#!/usr/bin/env bash
# Prints one SHA-256 per built-in scene (and per integrator on a few of
# them) over all the OBJ frames a `drape` binary writes: run it with two
# builds and diff the outputs to show a change kept every bit.
#   scripts/frame_hashes.sh [DRAPE_BINARY] [FRAMES]   (default: target/release/drape, 30)
set -euo pipefail
bin=${1:-target/release/drape}
frames=${2:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
hash_run() { # name scene-file; a run the guard stops is hashed by its message
  if "$bin" run "$2" --frames "$frames" --out "$work/out-$1" -q --force 2> "$work/err"; then
    printf '%-36s %s\n' "$1" "$(cat "$work/out-$1"/frame_*.obj | sha256sum | cut -c1-16)"
  else
    printf '%-36s %s (%s)\n' "$1" "$(sha256sum < "$work/err" | cut -c1-16)" "$(cut -c1-60 "$work/err")"
  fi
}
for scene in $("$bin" scenes | awk '{print $1}'); do
  "$bin" init "$scene" "$work/$scene.toml" >/dev/null
  hash_run "$scene" "$work/$scene.toml"
done
for scene in hanging table pinned-middle; do
  for integrator in explicit-euler verlet rk4; do
    f="$work/$scene-$integrator.toml"
    # The integrator goes into the scene's [simulation] section (added if missing).
    if grep -q '^\[simulation\]' "$work/$scene.toml"; then
      sed "/^integrator *=/d; s/^\[simulation\]$/[simulation]\nintegrator = \"$integrator\"/" "$work/$scene.toml" > "$f"
    else
      { cat "$work/$scene.toml"; printf '\n[simulation]\nintegrator = "%s"\n' "$integrator"; } > "$f"
    fi
    hash_run "$scene-$integrator" "$f"
  done
done
