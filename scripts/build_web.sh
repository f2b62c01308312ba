#!/usr/bin/env bash
# Builds the browser viewer (docs/viewer.md) into BUILD/share/wavanim/web,
# where `wavanim view` of that build finds it:
#   1. the WebAssembly module: the runtime, readers, codec and poser with
#      Debian's emscripten (build/wasm, emcmake),
#   2. the page: web/'s npm packages from the lockfile (npm ci) and its
#      bundle (esbuild).
#   bash scripts/build_web.sh [BUILD (default build/release)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
# Debian's emscripten finds its acorn (node-acorn) there when the node on PATH is not Debian's.
export NODE_PATH=${NODE_PATH:-/usr/share/nodejs}
emcmake bash scripts/configure.sh build/wasm -DCMAKE_BUILD_TYPE=Release -DWAVANIM_WERROR=ON >/dev/null
cmake --build build/wasm -j"$(nproc)" --target wavanim_viewer
(cd web && npm ci --no-audit --no-fund --loglevel=error)
out=$build/share/wavanim/web
rm -rf "$out.partial"
mkdir -p "$out.partial"
node web/build.mjs "$out.partial"
cp build/wasm/web/wasm/wavanim_viewer.js build/wasm/web/wasm/wavanim_viewer.wasm "$out.partial/"
# Replaced whole: a server of this build never sees half a page.
rm -rf "$out"
mv "$out.partial" "$out"
echo "build_web.sh: the viewer page is in $out"
