#!/usr/bin/env bash
# Installs the Debian packages coralsph needs (only when one is missing) and
# builds it into build/ (Release). Safe to run again: quick when all is there.
#   scripts/setup.sh            build with the test suite
#   BUILD_DIR=... scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake libeigen3-dev libhdf5-dev libyaml-cpp-dev catch2
          python3-numpy python3-h5py python3-matplotlib python3-scipy python3-yaml)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
build="${BUILD_DIR:-build}"
# Tests on even where an earlier configure of this build directory turned them off.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCORALSPH_TESTS=ON ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
echo "setup: built $build/coralsph"
