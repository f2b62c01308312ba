#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build in Release, and run
# the main job on its built-in default (no data files needed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/configure.sh build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DWAVANIM_PYTHON=ON
cmake --build build/release -j"$(nproc)"
# The browser viewer's page (`wavanim view`, docs/viewer.md): about two minutes.
bash scripts/build_web.sh build/release
# The default pose prior from ../shared/data when it is there (about a minute;
# without the data `wavanim pose` needs --prior): docs/poser.md#default-prior.
bash scripts/train_default_prior.sh
build/release/bake/wavanim demo --output-dir build/demo
