#!/usr/bin/env bash
# Installs what the window and the tests need on a Debian machine with no GPU:
# Xvfb and Mesa's software OpenGL (llvmpipe), PostgreSQL's server binaries
# (the team library's tests start a server of their own in a temporary
# folder; nothing is set up system-wide), and Node.js with the Khronos glTF
# validator for the export tests. Does nothing when they are already there.
set -euo pipefail
packages=(xvfb xauth libgl1 libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0
  libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon0 libxkbcommon-x11-0
  libfontconfig1 postgresql)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The Khronos glTF validator, for the export tests (tests/tests/export.rs):
# Node.js from the distribution, the validator from npm into target/tools.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
tools="$(cd "$(dirname "$0")/.." && pwd)/target/tools"
if [ ! -f "$tools/node_modules/gltf-validator/package.json" ]; then
  mkdir -p "$tools"
  npm install --silent --no-audit --no-fund --prefix "$tools" gltf-validator@2.0.0-dev.3.10 >/dev/null
fi
