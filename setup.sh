#!/usr/bin/env bash
# Installs the Debian packages icetraj needs, then configures and builds a Release tree in build/.
# Usage: ./setup.sh [extra cmake args...]      (as root, or with sudo available)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake g++ make pkg-config
  gfortran                     # the C API's Fortran module and example (api/fortran, examples/fortran)
  libeigen3-dev libembree-dev libsuitesparse-dev libyaml-cpp-dev
  libgtest-dev libbenchmark-dev librandom123-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  liblz4-dev liblzma-dev       # LZ4- and LZMA-compressed .vtu files (ParaView offers both)
  python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pybind11 python3-pytest   # the Python module (python/) and its tests
  libopenmpi-dev openmpi-bin   # optional MPI build: cmake -DICETRAJ_ENABLE_MPI=ON (cmake/mpi.cmake)
  libgmsh-dev                  # flowgen: gmsh meshes and the potential-flow solver (cases/airfoil_*, wing_*)
  libcgns-dev                  # CGNS mesh reader (io/readers/optional_libraries.cmake); without it .cgns files are refused
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# MPI on: icetraj-batch runs under mpirun (and as one process without it); tests/mpi.cmake then
# runs the 1-vs-2-rank comparisons.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DICETRAJ_ENABLE_MPI=ON "$@"
cmake --build build -j "$(nproc)"
echo "setup.sh: built. Try: build/tools/icetraj-batch cases/uniform_2d_square.yaml"
