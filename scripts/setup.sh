#!/usr/bin/env bash
# Installs the Debian packages coralsph needs (only when one is missing) and
# builds it into build/ (Release). Safe to run again: quick when all is there.
#   scripts/setup.sh            build with the test suite
#   BUILD_DIR=... scripts/setup.sh
#   CORALSPH_PARAVIEW=1 scripts/setup.sh  with ParaView's pvpython (its test)
#   CORALSPH_SLURM=1 scripts/setup.sh     with SLURM and munge (the test of the cluster recipes)
#   PYTHON=... scripts/setup.sh  the Python of the script tests (default: python3
#                                on PATH if it has numpy, h5py, matplotlib, scipy
#                                and yaml, else /usr/bin/python3)
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake libeigen3-dev libhdf5-dev libyaml-cpp-dev catch2
          libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
          python3-numpy python3-h5py python3-matplotlib python3-scipy python3-yaml)
# CORALSPH_PARAVIEW=1: ParaView's pvpython too (about 600 MB), for the test
# that opens a 3D run's XDMF in it (tests/test_paraview_xdmf.py).
if [ "${CORALSPH_PARAVIEW:-0}" = 1 ]; then packages+=(python3-paraview); fi
# CORALSPH_SLURM=1: SLURM's daemons and munge, for the test that starts a
# one-node SLURM and runs the cluster recipes on it (tests/integration/slurm_local.sh).
if [ "${CORALSPH_SLURM:-0}" = 1 ]; then packages+=(slurm-wlm munge); fi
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
# The Python of the scripts and their tests, found, not assumed: $PYTHON if set;
# else python3 on PATH if it imports the packages; else Debian's, which the
# packages above are for.
modules="numpy, h5py, matplotlib, scipy, yaml"
imports_all() { "$1" -c "import $modules" >/dev/null 2>&1; }
if [ -n "${PYTHON:-}" ]; then
  python="$PYTHON"
elif command -v python3 >/dev/null 2>&1 && imports_all python3; then
  python="$(command -v python3)"
else
  python=/usr/bin/python3
fi
if ! imports_all "$python"; then
  echo "setup: $python cannot import $modules; set PYTHON to a Python that can (Debian's: PYTHON=/usr/bin/python3)" >&2
  exit 1
fi
echo "setup: the scripts' tests run with $python"
build="${BUILD_DIR:-build}"
# Tests on even where an earlier configure of this build directory turned them off.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCORALSPH_TESTS=ON -DCORALSPH_PYTHON:STRING="$python" ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
echo "setup: built $build/coralsph"
