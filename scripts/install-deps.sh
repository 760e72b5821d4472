#!/usr/bin/env bash
# install-deps.sh: install the Debian 12 packages hapto builds and tests with.
# idempotent and fast when everything is present: it asks dpkg first and only
# runs apt-get for what is missing.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # libraries
  libeigen3-dev libyaml-cpp-dev libpng-dev
  # reports: plots (cairo: PNG, SVG, PDF), JSON, command-line flags
  libcairo2-dev nlohmann-json3-dev libcli11-dev
  # haptic core and meshes (engine/)
  libembree-dev libassimp-dev libfcl-dev libccd-dev libbullet-dev libmeshoptimizer-dev
  # rendering (render/)
  libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri
  # the live view (view/, hapto view): GLFW; its tests in a real window: Xvfb and xdotool
  libglfw3-dev xvfb xdotool
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # assimp's own test models: the mesh-import robustness test loads every one
  assimp-testmodels
  # volume meshes made by other tools for the volume-mesh readers' tests (engine/soft):
  # TetGen itself, and meshio writing gmsh, VTK legacy and TetGen files
  tetgen python3-meshio
  # the Python bindings (python/): pybind11 and numpy; pytest runs tests/python/, matplotlib
  # draws the examples' plots
  python3-pybind11 python3-numpy python3-pytest python3-matplotlib
  # formatting (used by the format check)
  clang-format
  # the fuzz targets (scripts/fuzz.sh): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" != 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
# refresh the package lists only when they are missing or older than a day
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -n 1)" ]; then
  "${sudo_cmd[@]}" apt-get update -qq
fi
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
