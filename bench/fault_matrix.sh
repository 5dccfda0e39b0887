#!/usr/bin/env bash
# The fault matrix (issue 23): every bundled real drive and the two independent heading drives,
# clean and under each fault of `navigator perturb`, replayed and scored (scripts/fault_matrix.py
# prints the table the README shows; tests/apps/fault_matrix_test.cpp asserts its bars).
# Usage: bench/fault_matrix.sh [BUILD_DIR] [--json OUT.json]      (Release build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
shift || true
echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo);" \
  "navigator $("$build/apps/navigator" --version | cut -d' ' -f2) ($build)"
start=$(date +%s.%N)
python3 "$root/scripts/fault_matrix.py" --navigator "$build/apps/navigator" "$@"
echo "39 cells in $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s"
