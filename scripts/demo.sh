#!/usr/bin/env bash
# The main job end to end on a bundled map: install packages, build, then validate the Eurobot
# table. (Grows with the toolchain: build the bundle, drive the simulated robot, render a PNG.)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)"

map=${1:-maps/eurobot.yaml}
./build/release/apps/nav-map/nav-map check "$map"
