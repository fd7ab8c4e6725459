#!/usr/bin/env bash
# Installs, on Debian 12, every package mjls needs to build, test and plot.
# A no-op (no apt-get call) when all of them are already installed.
# --peers: also Octave, the optional second peer of benchmarks/peers (CI does not need it).
# NumPy and PyYAML are always installed: the test published_gains_numpy_peer runs the NumPy peer.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libceres-dev libnlopt-dev libnlopt-cxx-dev coinor-libipopt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libmatio-dev zlib1g-dev  # MATLAB .mat logs and --mat outputs (v7.3 through HDF5); zlib checks compressed variables
  gnuplot-nox
  clang libclang-rt-14-dev  # libFuzzer and the sanitizer runtimes (clang only recommends them)
  openmpi-bin libopenmpi-dev
  python3-numpy python3-yaml python3-scipy  # the Python tests; SciPy is the peer of mjls.dlqr / mjls.dare
  pybind11-dev python3-dev  # the Python module (python/, MJLS_PYTHON)
)
peer_packages=(octave)

case "${1:-}" in
  "") ;;
  --peers) packages+=("${peer_packages[@]}") ;;
  *) echo "setup: unknown option $1 (usage: setup.sh [--peers])" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
