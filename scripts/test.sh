#!/usr/bin/env bash
# One command for the whole test suite on a fresh Debian 12 machine: installs the packages,
# builds (Release, -j2), builds the fuzzers (clang) and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
# The fuzzers (clang, address + undefined sanitizers) and their seeds; ctest runs each 5 s.
bash scripts/fuzz.sh build
bash scripts/fuzz.sh seeds
cmake -S . -B build/release -DNAV_FUZZ_TESTS=ON >/dev/null
ctest --test-dir build/release -j2 --output-on-failure --timeout 600
