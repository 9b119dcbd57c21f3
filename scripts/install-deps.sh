#!/usr/bin/env bash
# Installs the Debian bookworm packages the project builds with, only those missing.
# Idempotent: a second run installs nothing. Needs root (or sudo) when something is missing.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libompl-dev libboost-dev libboost-program-options-dev
  # OMPL's CMake config links these three by absolute path (.ci/run checks that they exist).
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libfcl-dev libeigen3-dev libfftw3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libpng-dev libcli11-dev nlohmann-json3-dev libassimp-dev
  libpolyclipping-dev libpugixml-dev
  # The Python module (python/) and its tests; without them CMake skips the module, saying why.
  pybind11-dev python3-dev python3-numpy python3-pytest
  python3-matplotlib  # the tests run python/examples/density_plot.py (about 44 MB, 195 MB installed)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# What the found CMake configs link by absolute path must exist before anything is built.
bash "$(dirname "$0")/check-found-configs.sh"
