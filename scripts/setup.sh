#!/usr/bin/env bash
# helisim set-up: installs the Debian packages that are missing, builds in Release, then
#   scripts/setup.sh run    flies scenarios/default.yaml into out/default
#   scripts/setup.sh test   runs the whole test suite (ctest), then builds the sanitizer build
#                           (clang, ASan + UBSan, build-asan/) and runs its suite and the fuzz smoke runs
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
  clang libclang-rt-14-dev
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
    status=0
    ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600 || status=$?
    # the sanitizer build: what reads user input and the FDI core, with ASan and UBSan (any report
    # fails its test), and a smoke run of every fuzz target (README, "Reliability")
    cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DHELISIM_BUILD_FUZZ=ON -DHELISIM_BUILD_BENCHMARKS=OFF -DHELISIM_BUILD_PYTHON=OFF >/dev/null
    cmake --build build-asan -j"$jobs" --target sanitize_suite
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 || status=$?
    exit "$status"
    ;;
esac
