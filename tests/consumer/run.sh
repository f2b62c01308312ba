#!/usr/bin/env bash
# run.sh install BUILD_DIR SOURCE_DIR WORK   : install BUILD_DIR, build the consumer with find_package
# run.sh poser BUILD_DIR SOURCE_DIR WORK     : the same with COMPONENTS runtime pose_prior ik (poser_main.cpp)
# run.sh subdirectory - SOURCE_DIR WORK      : build the consumer with add_subdirectory(SOURCE_DIR)
# run.sh pkgconfig BUILD_DIR SOURCE_DIR WORK : install BUILD_DIR, compile the consumer with pkg-config's flags
set -euo pipefail
mode=$1 build=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
if [ "$mode" = pkgconfig ]; then
  cmake --install "$build" --prefix "$work/prefix" >/dev/null
  pc=$(dirname "$(find "$work/prefix" -name wavanim-runtime.pc | head -1)")  # lib/ or lib/<multiarch>/
  flags=$(PKG_CONFIG_PATH="$pc:${PKG_CONFIG_PATH:-}" pkg-config --cflags --libs wavanim-runtime)
  ${CXX:-c++} "$source/tests/consumer/main.cpp" -o "$work/consumer" $flags
  "$work/consumer"
  exit 0
fi
if [ "$mode" = install ] || [ "$mode" = poser ]; then
  cmake --install "$build" --prefix "$work/prefix" >/dev/null
  if [ -n "$(find "$work/prefix" -name 'libwavanim_bake*' -o -name 'tiny_gltf.h')" ]; then
    echo "the install holds offline code (bake or tinygltf)" >&2
    exit 1
  fi
  poser=OFF
  [ "$mode" = poser ] && poser=ON
  cmake -S "$source/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    -DWAVANIM_CONSUMER_POSER=$poser >/dev/null
  cmake --build "$work/build" -j2 >/dev/null
  "$work/build/consumer"
  if [ "$poser" = ON ]; then "$work/build/poser_consumer"; fi
  exit 0
else
  cmake -S "$source/tests/consumer" -B "$work/build" -DWAVANIM_SOURCE_DIR="$source" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer"
