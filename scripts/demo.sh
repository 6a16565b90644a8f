#!/usr/bin/env bash
# The main job end to end on a bundled map: install packages, build, validate the Eurobot table,
# precompute its artefact bundle, drive the simulated robot (latency, encoder ticks and slip on)
# from the start to the target, and render the pictures.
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

# The simulated robot drives from start to target; the trajectory goes to build/run.csv.
./build/release/apps/nav-run/nav-run "$bundle" --start 400,500,0 --goal target --bus sim \
  --params tests/scenarios/params/noisy.yaml --log build/run.csv

# The README's pictures, rendered from the bundles (docs/render.md): the table with the default
# layers, and the paper's Fig. 1 obstacle zoomed in with its pieces, boxes and exact expansion.
nav_render=./build/release/apps/nav-render/nav-render
$nav_render "$bundle" -o "docs/img/$(basename "$bundle").png"
$nav_map build maps/concave-fig1.yaml -o build/bundles/concave-fig1 >/dev/null
$nav_render build/bundles/concave-fig1 -o docs/img/concave-fig1.png --view 700,350,2300,1800 \
  --layers obstacles,pieces,boxes,circumscribed,expanded,robot,goals --robot-at 1500,1530,-90 \
  --px-per-mm 0.5

# The README's computed views (docs/render.md): the tangent-graph path over the goal's NF, the
# trajectory of that run, the collision check of one arc (Fig. 1) and one cycle's samples for
# each sampler (Figs. 2-3).
$nav_render "$bundle" -o docs/img/eurobot-path-nf.png \
  --layers nf,obstacles,pieces,expanded,graph,path,goals,names --goal target \
  --from 400,500 --to target
$nav_render "$bundle" -o docs/img/eurobot-run.png --trajectory build/run.csv --every 15
$nav_render "$bundle" -o docs/img/eurobot-collision.png --view-kind collision \
  --pose 450,1775,0 --wheels 250,350 --px-per-mm 0.7
$nav_render "$bundle" -o docs/img/eurobot-samples.png --view-kind samples \
  --pose 850,1000,5 --wheels 380,380 --goal target --px-per-mm 0.22
