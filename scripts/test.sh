#!/usr/bin/env bash
# The whole test suite, as CI runs it: install packages, then build and test twice — Release, and
# ASan+UBSan — with every warning an error, the arm64 cross build of the runtime with its tests
# under QEMU (scripts/cross.sh), then a short fuzz smoke of every input parser (scripts/fuzz.sh:
# clang-14 libFuzzer harnesses, 10 s each). Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

bash scripts/setup.sh

run_suite() {  # NAME, then CMake arguments
  local name=$1; shift
  echo "== $name: configure and build"
  cmake -S . -B "build/$name" -G Ninja "$@" >"build/$name.configure.log" 2>&1 ||
    { cat "build/$name.configure.log"; exit 1; }
  cmake --build "build/$name" -j "$jobs"
  echo "== $name: test"
  ctest --test-dir "build/$name" -j "$jobs" --output-on-failure --timeout 600
}

mkdir -p build
start=$(date +%s)
run_suite release -DCMAKE_BUILD_TYPE=Release
# The robot's build (docs/deployment.md): the runtime cross-compiled for arm64 and its tests
# under qemu-aarch64, the bundles and the native side of the comparison from build/release.
# armhf costs as much again and runs apart: bash scripts/cross.sh armhf.
NAV_HOST_BUILD_DIR=build/release bash scripts/cross.sh arm64
# Sanitizers on an optimised build with line tables (-g1): fast enough, reports have line
# numbers, and it compiles a quarter faster than full debug info (-g).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  run_suite asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DNAV_SANITIZE=ON
# Every parser fuzzed briefly, the committed reproducers of past crashes replayed first.
bash scripts/fuzz.sh smoke 10
echo "== all suites passed in $(( $(date +%s) - start )) s"
