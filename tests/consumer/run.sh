#!/usr/bin/env bash
# run.sh install BUILD_DIR SOURCE_DIR WORK   : install BUILD_DIR, build the consumer with find_package
# run.sh subdirectory - SOURCE_DIR WORK      : build the consumer with add_subdirectory(SOURCE_DIR)
set -euo pipefail
mode=$1 build=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
if [ "$mode" = install ]; then
  cmake --install "$build" --prefix "$work/prefix" >/dev/null
  cmake -S "$source/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
else
  cmake -S "$source/tests/consumer" -B "$work/build" -DWAVANIM_SOURCE_DIR="$source" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer"
