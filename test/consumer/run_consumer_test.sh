#!/usr/bin/env bash
# Configures, builds and runs test/consumer against the package's devel space, from scratch.
# Usage: run_consumer_test.sh DEVEL_PREFIX BUILD_DIR
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
devel=$1
build=$2
rm -rf "$build"
# ROS's CMake configs run Python helpers: point them at Debian's interpreter, which has the ROS
# modules, whatever `python3` is first on PATH.
cmake -S "$here" -B "$build" -DCMAKE_PREFIX_PATH="$devel" -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3
cmake --build "$build" -j 2
"$build/consumer_core"
"$build/consumer_sim"
