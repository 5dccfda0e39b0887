#!/usr/bin/env bash
# Configures and builds with 2 jobs. Without an argument: the whole Release tree in
# build/release (libraries, programs, tests, benchmarks; test.sh). With `demo`: only the
# navigator program, in build/demo, without tests or benchmarks (demo.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "demo" ]; then
  cmake -S . -B build/demo -G Ninja -DCMAKE_BUILD_TYPE=Release -DNAV_BUILD_TESTS=OFF \
    -DNAV_BUILD_BENCH=OFF >/dev/null
  cmake --build build/demo -j2 --target navigator
  exit 0
fi
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j2
