#!/usr/bin/env bash
# The soak (docs/testing.md): 1,000 seeded closed-loop runs on the bundled maps and on random
# tables, noise and latency on, the simulated localisation and detector on (--no-sensing: off),
# one or two opponents on half of them, nav-run's default parameters. Builds nav-soak (Release) if needed
# and runs it at low priority; extra arguments go to nav-soak (e.g. --seed 7, --runs 200,
# --only 417 --log-dir /tmp/soak to replay one run with its trajectory log).
#   bash scripts/soak.sh [--seed S] [--runs N] ...
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SOAK_BUILD_DIR:-build/rel}
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2 --target nav-soak
exec nice -n 10 "$build/tests/nav-soak" --runs 1000 --seed 1 "$@"
