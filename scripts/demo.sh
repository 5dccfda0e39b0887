#!/usr/bin/env bash
# One command for the main job on data bundled in the repo: installs the packages, builds, and
# replays the real RAV4 drive (tests/data/rav4_i280.csv) through the engine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
nav=build/release/apps/navigator
"$nav" inspect tests/data/rav4_i280.csv
