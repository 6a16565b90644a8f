#!/usr/bin/env bash
# The whole test suite, as CI runs it: install packages, then build and test twice — Release
# (g++), and ASan+UBSan (clang-14) — with every warning an error, the arm64 cross build of the
# runtime with its tests under QEMU (scripts/cross.sh), then a short fuzz smoke of every input
# parser (scripts/fuzz.sh: the libFuzzer harnesses of the sanitizer tree, 10 s each). The cross
# build compiles beside release's tests and the sanitizer build beside the cross tests, at nice
# 19 (below). Prints the time of each phase (a phase's time includes waiting for the rest of its
# build). Exits non-zero on the first failure.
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

build_suite() {  # NAME, then CMake arguments
  local name=$1; shift
  echo "== $name: configure and build"
  cmake -S . -B "build/$name" -G Ninja "$@" >"build/$name.configure.log" 2>&1 ||
    { cat "build/$name.configure.log"; exit 1; }
  cmake --build "build/$name" -j "$jobs"
}
test_suite() {  # NAME
  echo "== $1: test"
  ctest --test-dir "build/$1" -j "$jobs" --output-on-failure --timeout 600
}
# Builds that need only what is done overlap the tests before them, at nice 19: they take the
# CPU the tests leave idle (release's tests spend two thirds of their time on the real-time
# RUN_SERIAL tests, nav-run and nav-sim mostly sleeping) and yield it back as soon as a test
# wants it, so the tests run as if alone. Then the script waits for them at its own priority
# (renice; root only, else they stay at 19). setsid: their own process group, ended with the
# script when it fails early (the trap). Each one's output is in build/NAME.build.log.
background= background_name=
trap '[ -z "$background" ] || kill -- "-$background" 2>/dev/null || true' EXIT
start_background() {  # NAME, then the command
  background_name=$1; shift
  echo "== $background_name: build in the background (build/$background_name.build.log)"
  setsid nice -n 19 "$@" >"build/$background_name.build.log" 2>&1 &
  background=$!
}
finish_background() {
  renice -n "$(nice)" -g "$background" >/dev/null 2>&1 || true
  if ! wait "$background"; then
    background=
    cat "build/$background_name.build.log"
    echo "== $background_name: build failed" >&2
    exit 1
  fi
  background=
}
export -f build_suite
export jobs

build_suite release -DCMAKE_BUILD_TYPE=Release
# The robot's build (docs/deployment.md): the runtime cross-compiled for arm64 and its tests
# under qemu-aarch64, the bundles and the native side of the comparison from build/release
# (its nav-map and nav-run, built by now). armhf costs as much again and runs apart:
# bash scripts/cross.sh armhf.
NAV_HOST_BUILD_DIR=build/release start_background cross-arm64 \
  bash scripts/cross.sh arm64 --no-test
test_suite release
phase "release"  # with the cross build beside its tests
finish_background
# Sanitizers on an optimised build with line tables (-g1): fast enough, reports have line
# numbers, and it compiles a quarter faster than full debug info (-g). clang-14 builds it, with
# libFuzzer's coverage instrumentation (NAV_FUZZ): the one tree runs the tests under ASan+UBSan
# and then the fuzz smoke, and clang's sanitizer build compiles about three times faster than
# g++'s (g++ 12 stays the compiler of the release and cross builds). It starts beside the
# cross tests.
start_background asan bash -c 'build_suite "$@"' build_suite asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++-14 -DNAV_FUZZ=ON
NAV_HOST_BUILD_DIR=build/release bash scripts/cross.sh arm64  # configured and built: its tests
phase "cross arm64"  # the rest of its build, its tests
finish_background
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  test_suite asan
phase "sanitizers"  # the rest of its build, its tests
# Every parser fuzzed briefly (the harnesses of build/asan), the committed reproducers of past
# crashes replayed first.
FUZZ_BUILD_DIR=build/asan FUZZ_NO_BUILD=1 bash scripts/fuzz.sh smoke 10
phase "fuzz smoke"
echo "== all suites passed in $(( $(date +%s) - start )) s"
