#!/usr/bin/env bash
# Installs the Debian 12 packages bubbles builds and tests with (see docs/dependencies.md), and
# brings the security-updated libraries its clients read files with (libexpat1) to Debian's
# current version, so that tests see what an up-to-date user sees.
# BUBBLES_PARAVIEW=OFF skips ParaView's packages (the plugin is then not built).
set -euo pipefail
# The core library, CLI and viewer.
core=(build-essential cmake libopenmesh-dev libcgal-dev libosd-dev libeigen3-dev
      libgtest-dev libbenchmark-dev libgmp-dev libmpfr-dev zlib1g-dev
      libtbb-dev nlohmann-json3-dev
      libglfw3-dev libimgui-dev libstb-dev libepoxy-dev libegl-dev libegl-mesa0
      libgl1-mesa-dri libpng-dev xvfb xauth pkg-config libexpat1-dev liblz4-dev)
# The clients that tests and scripts check files with, the benchmarks' baselines, the gallery
# script's plots (matplotlib), the fuzzers' compiler and runtime (clang, libFuzzer) and ffmpeg
# for `render --video`.
clients=(meshlab python3-numpy python3-matplotlib clang libclang-rt-14-dev ffmpeg)
# The Python module and its tests and worked example.
python=(pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-meshio)
# ParaView (the plugin; python3-paraview replaces python3-vtk9 and provides `import vtk`), the
# two -dev packages its CMake config needs for the plugin's components (MPI headers,
# double-conversion) and mpirun for the parallel tests.
paraview=(paraview paraview-dev python3-paraview libopenmpi-dev libdouble-conversion-dev openmpi-bin)
# Security-updated libraries that must be at Debian's current version (installed or not).
current=(libexpat1)

packages=("${core[@]}" "${clients[@]}" "${python[@]}")
if [ "${BUBBLES_PARAVIEW:-AUTO}" != "OFF" ]; then
  packages+=("${paraview[@]}")
else
  packages+=(python3-vtk9)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
updated=0
if [ ${#missing[@]} -ne 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $sudo apt-get update
  updated=1
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
stale=()
for p in "${current[@]}"; do
  [ $updated -eq 1 ] || { $sudo apt-get update >/dev/null; updated=1; }
  installed=$(dpkg-query -W -f='${Version}' "$p" 2>/dev/null || true)
  candidate=$(apt-cache policy "$p" | awk '/Candidate:/ {print $2}')
  [ -n "$candidate" ] && [ "$installed" != "$candidate" ] && stale+=("$p")
done
if [ ${#stale[@]} -ne 0 ]; then
  echo "install-deps: upgrading ${stale[*]} to Debian's current version"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${stale[@]}"
fi
echo "install-deps: all packages present ($(dpkg-query -W -f='${Package} ${Version}' libexpat1))"
