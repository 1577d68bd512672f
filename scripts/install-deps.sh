#!/usr/bin/env bash
# Installs the Debian 12 packages bubbles builds with (see docs/dependencies.md).
set -euo pipefail
packages=(build-essential cmake libopenmesh-dev libcgal-dev libosd-dev libeigen3-dev
          libgtest-dev libbenchmark-dev libgmp-dev libmpfr-dev zlib1g-dev
          libtbb-dev nlohmann-json3-dev python3-vtk9
          libglfw3-dev libimgui-dev libstb-dev libepoxy-dev libegl-dev libegl-mesa0
          libgl1-mesa-dri libpng-dev xvfb xauth pkg-config)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
