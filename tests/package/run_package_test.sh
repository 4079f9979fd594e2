#!/bin/bash
# Installs the fdi package from the build tree into a temporary prefix, builds the consumer project
# against it with find_package(helisim), and runs it. Usage: run_package_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" --component Unspecified >/dev/null
test -f "$tmp/prefix/lib/cmake/helisim/helisimConfig.cmake" || { echo "no helisimConfig.cmake installed"; exit 1; }
test -f "$tmp/prefix/include/helisim/fdi/monitor.h" || { echo "fdi headers not installed"; exit 1; }
cmake -S "$src/tests/package/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" -j2 >/dev/null
"$tmp/build/fdi_consumer"
