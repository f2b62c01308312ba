#!/usr/bin/env bash
# Installs the Debian packages wavanim needs, only those missing (a no-op when
# all are present). Run as root on Debian 12.
set -euo pipefail
packages=(cmake ninja-build make g++ pkg-config
          libeigen3-dev libspectra-dev libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
          libnanoflann-dev libpng-dev libjpeg-dev libdraco-dev libassimp-dev
          libcpp-httplib-dev                                      # `wavanim view`'s loopback server
          emscripten node-acorn chromium                          # the browser viewer (web/): WebAssembly build, browser tests
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module (python/)
          python3-setuptools python3-wheel python3-pip python3-venv  # pip install --no-build-isolation .
          python3-dask python3-distributed                        # examples/python/bake_library.py
          googletest libgtest-dev libbenchmark-dev
          mono-mcs mono-runtime          # the C API's C# consumer test
          clang libclang-rt-14-dev)   # clang + its runtime: the libFuzzer targets
# --bench: also what the benchmarks use beyond the tests (the poser's Ceres baseline).
if [[ "${1:-}" == "--bench" ]]; then packages+=(libceres-dev); fi
# Node.js and npm bundle the viewer's page: Debian's, unless a node with npm is already there.
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
