#!/usr/bin/env bash
# One command for the whole test suite on a fresh Debian 12 machine: installs the packages,
# builds (Release, -j2) and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build/release -j2 --output-on-failure --timeout 600
