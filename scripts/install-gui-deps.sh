#!/usr/bin/env bash
# Installs what the window and its tests need on a Debian machine with no GPU:
# Xvfb and Mesa's software OpenGL (llvmpipe). Does nothing when they are
# already there.
set -euo pipefail
packages=(xvfb xauth libgl1 libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0
  libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon0 libxkbcommon-x11-0
  libfontconfig1)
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
