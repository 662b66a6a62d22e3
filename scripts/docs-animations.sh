#!/usr/bin/env bash
# The animations and gait strips of the README, made with `cet export` (no
# window needed): for each articulated species, evolve with the default
# weights (population 100, 30 generations, seed $SEED or 1) and take the
# best individual; for the others, an individual of the seed-1 random
# population. Writes docs/gifs/SPECIES.gif (4 s at 15 fps) and, for the
# walkers, docs/gaits/SPECIES.png (six frames 0.2 s apart, side by side).
# Needs a release build (cargo build --release --workspace) and ImageMagick.
set -euo pipefail
cd "$(dirname "$0")/.."
cet=target/release/cet
im=$(command -v magick || echo /usr/bin/convert)
seed=${SEED:-1}
tmp=$(mktemp -d)
mkdir -p docs/gifs docs/gaits
for species in figure2d figure2d-morph figure3d-morph vertebrates; do
  "$cet" evolve --species "$species" --population 100 --generations 30 --seed "$seed" \
    --out "$tmp/$species.toml" 2>/dev/null
  "$cet" export --species "$species" --init "$tmp/$species.toml" --individual best \
    --seed "$seed" --seconds 4 --fps 15 --size 320x200 --out "docs/gifs/$species.gif"
  # Stills 0.2 s apart, from 3 s on.
  frames=()
  for t in 3.0 3.2 3.4 3.6 3.8 4.0; do
    "$cet" export --species "$species" --init "$tmp/$species.toml" --individual best \
      --seed "$seed" --seconds "$t" --size 240x180 --out "$tmp/$species-$t.png" 2>/dev/null
    frames+=("$tmp/$species-$t.png")
  done
  "$im" "${frames[@]}" +append "docs/gaits/$species.png"
done
# One individual of each other species (chosen for a lively first clip).
for pick in albers:0 balls:1 blinkers:2 microworld:0 sentences:0 sine:3 swarm:0 tree:7; do
  species=${pick%%:*}
  "$cet" export --species "$species" --seed 1 --individual "${pick##*:}" --seconds 4 \
    --fps 15 --size 320x200 --out "docs/gifs/$species.gif"
done
rm -rf "$tmp"
