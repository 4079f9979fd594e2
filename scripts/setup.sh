#!/usr/bin/env bash
# helisim set-up: installs the Debian packages that are missing, builds in Release, then
#   scripts/setup.sh run    flies scenarios/default.yaml into out/default
#   scripts/setup.sh test   runs the whole test suite (ctest)
#   scripts/setup.sh build  only builds
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-build}"
case "$mode" in run|test|build) ;; *) echo "usage: scripts/setup.sh run|test|build" >&2; exit 2 ;; esac

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libsundials-dev libbullet-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libyaml-cpp-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev clang-format
  libopenmpi-dev openmpi-bin libhdf5-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "helisim: installing missing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

case "$mode" in
  run)
    ./build/tools/helisim run scenarios/default.yaml --out out/default --force
    echo "helisim: the outputs are in out/default/ (log.csv, events.csv, summary.json, scenario.resolved.yaml, *.png)"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600
    ;;
esac
