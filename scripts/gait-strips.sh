#!/usr/bin/env bash
# Film strips of evolved gaits for docs/gaits/: for each articulated species,
# evolve with the default weights (population 100, 30 generations, seed 1),
# keep the best individual, open it alone in the real window under Xvfb and
# take screenshots a few frames apart, then put them side by side.
# Needs a release build, Xvfb (scripts/install-gui-deps.sh) and ImageMagick
# (apt-get install imagemagick).
set -euo pipefail
cd "$(dirname "$0")/.."
cet=target/release/cet
out=docs/gaits
mkdir -p "$out"
tmp=$(mktemp -d)
im=$(command -v magick || echo /usr/bin/convert)
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$tmp}"
chmod 700 "$XDG_RUNTIME_DIR"
seed=${SEED:-1}
for species in figure2d figure2d-morph figure3d-morph vertebrates; do
  "$cet" evolve --species "$species" --population 100 --generations 30 --seed "$seed" \
    --out "$tmp/$species.toml" 2>/dev/null
  # The best individual alone, so that it fills the grid.
  python3 - "$tmp/$species.toml" "$tmp/$species-best.toml" <<'PY'
import sys, tomllib
src, dst = sys.argv[1], sys.argv[2]
with open(src, "rb") as f:
    pop = tomllib.load(f)
best = max(pop["individual"], key=lambda i: i.get("fitness", float("-inf")))
lines = [l for l in open(src).read().split("[[individual]]")[0].splitlines() if l.strip()]
with open(dst, "w") as f:
    f.write("\n".join(lines) + "\n\n[[individual]]\n")
    f.write(f"id = {best['id']}\ngeneration = {best['generation']}\n")
    if "fitness" in best:
        f.write(f"fitness = {best['fitness']}\n")
    f.write("genes = [" + ", ".join(repr(g) for g in best["genes"]) + "]\n")
print(f"{pop['species']}: best fitness {best.get('fitness')}", file=sys.stderr)
PY
  frames=()
  for n in 90 96 102 108 114 120; do
    xvfb-run -a -s "-screen 0 1400x900x24" "$cet" gui --species "$species" \
      --init "$tmp/$species-best.toml" --frames "$n" --screenshot "$tmp/$species-$n.png" 2>/dev/null
    frames+=("$tmp/$species-$n.png")
  done
  # The grid's one window sits right of the species list: crop to where the
  # figure is (the ground band in 2D, the middle of the camera's view in 3D).
  case "$species" in
    figure2d*) crop=738x500+240+290 ;;
    *) crop=738x420+240+160 ;;
  esac
  "$im" "${frames[@]}" -crop "$crop" +repage -resize 40% +append "$out/$species.png"
  echo "$out/$species.png"
done
rm -rf "$tmp"
