#!/usr/bin/env bash
# Idempotent set-up: installs the Debian packages cleave needs, only those missing.
# Usage: tools/setup.sh [--with-python]   (the python set is needed by plots, tools tests and compare)
set -euo pipefail
pkgs=(cmake make g++ pkg-config libeigen3-dev libfmt-dev libspdlog-dev libyaml-cpp-dev libhdf5-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      clang libclang-rt-14-dev                                   # libFuzzer (make fuzz, CI's short run)
      python3 python3-numpy python3-matplotlib python3-yaml python3-h5py
      python3-ase python3-mdanalysis python3-vtk9 python3-lammps lammps)  # readers of tests/decks/test_formats.py
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
