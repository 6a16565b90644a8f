#!/usr/bin/env bash
# libFuzzer harnesses of every input parser (fuzz/, docs/testing.md), built with clang-14 under
# ASan+UBSan in build/fuzz.
#   scripts/fuzz.sh build                       configure and build the harnesses
#   scripts/fuzz.sh smoke [SECONDS]             each harness SECONDS (default 15), two at a time
#   scripts/fuzz.sh campaign [SECONDS] [NAME..] each harness until 10 million executions or
#                                               SECONDS (default 1800), niced, FUZZ_JOBS at a time
#   scripts/fuzz.sh run NAME [LIBFUZZER ARGS..] one harness on its corpus, e.g. to reproduce:
#                                               scripts/fuzz.sh run cli crash-1234
# A harness that crashes, leaks, hangs (-timeout) or runs out of memory fails the command; the
# input is left in build/fuzz/artifacts/. New inputs go to build/fuzz/corpus/NAME (the seeds in
# fuzz/corpus/NAME are read, never written).
set -euo pipefail
cd "$(dirname "$0")/.."
# FUZZ_BUILD_DIR: another NAV_FUZZ tree (scripts/test.sh uses its sanitizer build, build/asan).
build=${FUZZ_BUILD_DIR:-build/fuzz}
harnesses=(map_yaml bundle npy run_inputs drive_config drive_frames trajectory_csv candump slcan
           cannelloni cli sensors_yaml sensor_json sensor_can service_command)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The harnesses write their inputs to files for the loaders that take a path: use RAM.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi

do_build() {
  [ -z "${FUZZ_NO_BUILD:-}" ] || return 0  # harnesses already built (FUZZ_NO_BUILD=1)
  if [ ! -f "$build/build.ninja" ]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" \
      -DCMAKE_CXX_COMPILER="${FUZZ_CXX:-clang++-14}" -DNAV_FUZZ=ON -DBUILD_TESTING=OFF \
      >"$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
  fi
  cmake --build "$build" -j "$(nproc)" --target nav_fuzzers
}

# run_one NAME LOG [LIBFUZZER ARGS..]: fuzzes NAME on its corpus; returns libFuzzer's status.
run_one() {
  local name=$1 log=$2; shift 2
  mkdir -p "$build/corpus/$name" "$build/artifacts"
  local limits=(-timeout=10 -rss_limit_mb=2048)
  # nav-render may legitimately draw a 16384 x 16384 px picture (1 GB, seconds of CPU; more on
  # a busy machine): the command-line harness gets room for that.
  [ "$name" != cli ] || limits=(-timeout=300 -rss_limit_mb=4096)
  ${nice_cmd[@]+"${nice_cmd[@]}"} "$build/fuzz/fuzz_$name" -print_final_stats=1 "${limits[@]}" \
    -artifact_prefix="$build/artifacts/$name-" "$@" "$build/corpus/$name" "fuzz/corpus/$name" \
    >"$log" 2>&1
}

# Final stats of a log: executions, seconds, result.
summary() {
  local name=$1 log=$2 rc=$3 execs secs result
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  if [ -z "$secs" ]; then  # stopped early (crash, interrupt): from the average rate
    local rate
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    [ -z "$execs" ] || [ -z "$rate" ] || [ "$rate" -eq 0 ] || secs=$(( execs / rate ))
  fi
  if [ "$rc" -eq 0 ]; then result=ok; else
    result=$(grep -m1 -oE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer): [a-z-]+|runtime error' "$log" ||
             echo "failed (exit $rc)")
  fi
  printf '%-15s %12s execs %6s s  %s\n' "$name" "${execs:-?}" "${secs:-?}" "$result"
}

# run_all JOBS LOGDIR [LIBFUZZER ARGS..]: every harness in $selected, JOBS at a time.
run_all() {
  local jobs=$1 logs=$2; shift 2
  mkdir -p "$logs"
  local failed=0 pids=() names=() i
  for name in "${selected[@]}"; do
    run_one "$name" "$logs/$name.log" "$@" &
    pids+=($!); names+=("$name")
    if [ ${#pids[@]} -ge "$jobs" ]; then
      if wait "${pids[0]}"; then summary "${names[0]}" "$logs/${names[0]}.log" 0
      else rc=$?; summary "${names[0]}" "$logs/${names[0]}.log" $rc; failed=1
           tail -40 "$logs/${names[0]}.log"; fi
      pids=("${pids[@]:1}"); names=("${names[@]:1}")
    fi
  done
  for i in "${!pids[@]}"; do
    if wait "${pids[$i]}"; then summary "${names[$i]}" "$logs/${names[$i]}.log" 0
    else rc=$?; summary "${names[$i]}" "$logs/${names[$i]}.log" $rc; failed=1
         tail -40 "$logs/${names[$i]}.log"; fi
  done
  return $failed
}

nice_cmd=()
mode=${1:-smoke}
case $mode in
  build) do_build ;;
  smoke)
    seconds=${2:-15}
    start=$(date +%s)
    do_build
    selected=("${harnesses[@]}")
    echo "== fuzz smoke: ${#selected[@]} harnesses, $seconds s each, two at a time"
    run_all 2 "$build/smoke" -max_total_time="$seconds"
    echo "== fuzz smoke passed in $(( $(date +%s) - start )) s"
    ;;
  campaign)
    seconds=${2:-1800}
    shift $(( $# >= 2 ? 2 : 1 ))
    selected=("$@")
    [ ${#selected[@]} -gt 0 ] || selected=("${harnesses[@]}")
    do_build
    nice_cmd=(nice -n 10)  # the machine is shared
    echo "== fuzz campaign: ${selected[*]}: 10000000 executions or $seconds s each," \
         "${FUZZ_JOBS:-1} at a time"
    run_all "${FUZZ_JOBS:-1}" "$build/campaign" -max_total_time="$seconds" -runs=10000000 \
      ${FUZZ_ARGS:-}
    ;;
  run)
    name=${2:?harness name}; shift 2
    "$build/fuzz/fuzz_$name" "$@"
    ;;
  *) echo "usage: $0 build | smoke [SECONDS] | campaign [SECONDS] [NAME..] | run NAME [ARGS..]" >&2
     exit 2 ;;
esac
