#!/usr/bin/env bash
# The whole test suite, as CI runs it: install packages, then build and test twice — Release
# (g++), and ASan+UBSan (clang-14) — with every warning an error, the arm64 cross build of the
# runtime with its tests under QEMU (scripts/cross.sh), then a short fuzz smoke of every input
# parser (scripts/fuzz.sh: the libFuzzer harnesses of the sanitizer tree, 10 s each). Prints the
# time of each phase. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

mkdir -p build
start=$(date +%s)
last=$start
phase() {  # where the time went, for CI's budget
  local now; now=$(date +%s)
  echo "== $1: $(( now - last )) s (total $(( now - start )) s)"
  last=$now
}

bash scripts/setup.sh
phase "packages"

run_suite() {  # NAME, then CMake arguments
  local name=$1; shift
  echo "== $name: configure and build"
  cmake -S . -B "build/$name" -G Ninja "$@" >"build/$name.configure.log" 2>&1 ||
    { cat "build/$name.configure.log"; exit 1; }
  cmake --build "build/$name" -j "$jobs"
  echo "== $name: test"
  ctest --test-dir "build/$name" -j "$jobs" --output-on-failure --timeout 600
}

run_suite release -DCMAKE_BUILD_TYPE=Release
phase "release"
# The robot's build (docs/deployment.md): the runtime cross-compiled for arm64 and its tests
# under qemu-aarch64, the bundles and the native side of the comparison from build/release.
# armhf costs as much again and runs apart: bash scripts/cross.sh armhf.
NAV_HOST_BUILD_DIR=build/release bash scripts/cross.sh arm64
phase "cross arm64"
# Sanitizers on an optimised build with line tables (-g1): fast enough, reports have line
# numbers, and it compiles a quarter faster than full debug info (-g). clang-14 builds it, with
# libFuzzer's coverage instrumentation (NAV_FUZZ): the one tree runs the tests under ASan+UBSan
# and then the fuzz smoke, and clang's sanitizer build compiles about three times faster than
# g++'s (g++ 12 stays the compiler of the release and cross builds).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  run_suite asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++-14 -DNAV_FUZZ=ON
phase "sanitizers"
# Every parser fuzzed briefly (the harnesses of build/asan), the committed reproducers of past
# crashes replayed first.
FUZZ_BUILD_DIR=build/asan FUZZ_NO_BUILD=1 bash scripts/fuzz.sh smoke 10
phase "fuzz smoke"
echo "== all suites passed in $(( $(date +%s) - start )) s"
