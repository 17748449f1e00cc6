#!/usr/bin/env bash
# Regenerates the README's pictures in docs/images/ from the built-in scenes:
#   drape-on-sphere.gif         the notes' first demonstration, 288x180, 10 fps
#   drape-on-sphere.png         its last frame, 640x400
#   pinned-middle-compare.png   pinned-middle-no-self beside pinned-middle, last frames
# Needs a Vulkan driver; without a GPU, Mesa's software one is enough
# (Debian: apt-get install mesa-vulkan-drivers). Every image must stay under
# 300 KB; the script fails otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
mkdir -p "$out"

# The drape binary: $DRAPE if set, else built here (dev profile; its
# dependencies are optimised, see Cargo.toml).
if [ -z "${DRAPE:-}" ]; then
  cargo build -q -p drape-cli
  DRAPE=target/debug/drape
fi
"$DRAPE" render drape-on-sphere --out "$out/drape-on-sphere.gif" --size 288x180 --fps 10 --quiet
"$DRAPE" render drape-on-sphere --out "$out/drape-on-sphere.png" --size 640x400 --quiet
"$DRAPE" render --compare pinned-middle-no-self pinned-middle --out "$out/pinned-middle-compare.png" --size 400x300 --quiet

status=0
for f in drape-on-sphere.gif drape-on-sphere.png pinned-middle-compare.png; do
  size=$(stat -c %s "$out/$f")
  echo "$out/$f: $size bytes"
  if [ "$size" -ge 307200 ]; then
    echo "error: $out/$f is $size bytes, over the 300 KB limit" >&2
    status=1
  fi
done
exit $status
