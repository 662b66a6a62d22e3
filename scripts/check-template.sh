#!/usr/bin/env bash
# Generates a species from templates/species and a fitness plugin from
# templates/fitness outside the workspace with cargo-generate (installed when
# missing), builds each and runs its tests, checks it with `cet
# check-plugin`, loads it beside the shipped species and evolves with it
# headless for a few generations. Needs target/release/cet.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cet="${CET:-$root/target/release/cet}"
[ -x "$cet" ] || { echo "check-template: build cet first (cargo build --release --workspace)" >&2; exit 1; }

if ! command -v cargo-generate >/dev/null 2>&1; then
  # 0.23.7 is the newest release whose locked dependencies build on rustc 1.95.
  cargo install cargo-generate@0.23.7 --locked
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo generate --path "$root/templates/species" --name firefly-check \
  --destination "$work" --silent --vcs none \
  --define species_id=firefly-check --define species_name="Firefly check" \
  --define phenotype_api_path="$root/phenotype-api"
crate="$work/firefly-check"
# The workspace's lock: the same dependency versions, nothing new to fetch.
cp "$root/Cargo.lock" "$crate/Cargo.lock"
export CARGO_TARGET_DIR="$root/target/template"
# No debug info: the generated crate is a workspace of its own, and disk is short.
export CARGO_PROFILE_DEV_DEBUG=false
(cd "$crate" && cargo test --quiet && cargo build --release --quiet)
plugin="$CARGO_TARGET_DIR/release/libfirefly_check.so"

"$cet" check-plugin "$plugin"
species=$("$cet" --plugins "$plugin" species)
echo "$species"
for id in firefly-check tree albers; do
  grep -q "^$id " <<<"$species" || { echo "check-template: species $id not listed" >&2; exit 1; }
done
"$cet" --plugins "$plugin" evolve --species firefly-check --population 16 --generations 4 --log "$work/log.csv"
cat "$work/log.csv"

# The fitness plugin template: generated, built, tested, checked on the
# shipped species, and weighted in a run.
cargo generate --path "$root/templates/fitness" --name head-bob-check \
  --destination "$work" --silent --vcs none \
  --define plugin_id=head-bob-check --define plugin_name="Head bob check" \
  --define phenotype_api_path="$root/phenotype-api"
fcrate="$work/head-bob-check"
cp "$root/Cargo.lock" "$fcrate/Cargo.lock"
(cd "$fcrate" && cargo test --quiet && cargo build --release --quiet)
fplugin="$CARGO_TARGET_DIR/release/libhead_bob_check.so"
"$cet" check-plugin "$fplugin"
"$cet" --plugins "$fplugin" species | grep -q "^fitness plugin head-bob-check .*figure2d" \
  || { echo "check-template: the fitness plugin does not apply to figure2d" >&2; exit 1; }
"$cet" --plugins "$fplugin" evolve --species figure2d --population 8 --generations 2 \
  --weight head-bob=1 --log "$work/fitness.csv"
cat "$work/fitness.csv"
head -1 "$work/fitness.csv" | grep -q "mean_head-bob" \
  || { echo "check-template: no head-bob column in the log" >&2; exit 1; }
echo "check-template: ok"
