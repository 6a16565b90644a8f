#!/usr/bin/env bash
# The docking soak (docs/docking.md, docs/testing.md): 400 seeded runs to goal poses 5-80 mm from
# the nearest obstacle on the bundled maps and random tables, five ways: the ideal robot (98 %
# within 5 mm and 1°), noisy.yaml with dead reckoning, noisy with localisation (95 % each), and
# the ideal and the localised robot with an opponent that gives way on every other run.
# Builds nav-dock-soak (Release) if needed and runs it at low priority; extra arguments go to
# every run (e.g. --seed 7, --runs 100, --only 17 --log-dir /tmp/dock to replay one run).
#   bash scripts/dock-soak.sh [--seed S] [--runs N] ...
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SOAK_BUILD_DIR:-build/rel}
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2 --target nav-dock-soak
rc=0
for mode in "" --noisy --sensing --opponents "--sensing --opponents"; do
  # shellcheck disable=SC2086 # a mode is one or two words
  nice -n 10 "$build/tests/nav-dock-soak" --runs 400 --seed 1 $mode "$@" || rc=1
done
exit $rc
