#!/bin/sh
# Installs the semex build tree BUILD into a fresh prefix, then configures, builds and runs
# tests/install/consumer against it with find_package(semex), as a user's project would.
# Usage: install_test.sh BUILD SOURCE_DIR WORK_DIR
set -eu
build=$1 src=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
test -x "$work/prefix/bin/semex"
test ! -e "$work/prefix/include/semex/explore/internal"
test -e "$work/prefix/include/semex/grid/occupancy_grid.hpp"
launcher=""
command -v ccache > /dev/null && launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
cmake -S "$src/tests/install/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" $launcher
cmake --build "$work/build"
"$work/build/consumer"
"$work/prefix/bin/semex" world list
