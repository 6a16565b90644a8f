#!/usr/bin/env bash
# The main job end to end on a bundled map: install packages, build, validate the Eurobot table and
# precompute its artefact bundle. (Grows with the toolchain: drive the simulated robot, render.)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)"

map=${1:-maps/eurobot.yaml}
bundle=build/bundles/$(basename "$map" .yaml)
nav_map=./build/release/apps/nav-map/nav-map
$nav_map check "$map"
$nav_map build "$map" -o "$bundle"
