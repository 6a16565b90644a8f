#!/bin/sh
# udp_loop.sh EMULATOR NAV_RUN NAV_SIM BUNDLE OUT_DIR
# nav-sim (the simulated ODrive axes and robot) and nav-run as two processes talking
# cannelloni over UDP on 127.0.0.1, both under EMULATOR (qemu-user; "" natively), in real time:
# nav-run must reach the map's goal "target" from "start" and nav-sim stop cleanly on SIGTERM.
# Under an emulator both use drives-emulated.yaml (wider real-time margins: it says why).
set -eu
emu=$1 run=$2 sim=$3 bundle=$4 out=$5
margins=
[ -z "$emu" ] || margins="--drives $(dirname "$0")/drives-emulated.yaml"
sim_margins=
[ -z "$emu" ] || sim_margins="$margins --watchdog-s 0.5"
rm -rf "$out"
mkdir -p "$out"
# Two free UDP ports from the kernel.
ports=$(python3 -c 'import socket
s=[socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(2)]
[x.bind(("127.0.0.1", 0)) for x in s]
print(" ".join(str(x.getsockname()[1]) for x in s))')
run_port=${ports% *} sim_port=${ports#* }
# shellcheck disable=SC2086
$emu "$sim" "$bundle" --bus "udp:127.0.0.1:$run_port:$sim_port" --start start \
  --log "$out/true.csv" --duration-s 60 $sim_margins >"$out/sim.out" 2>&1 &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null || true' EXIT
i=0
until grep -q "nav-sim: ready" "$out/sim.out"; do
  i=$((i + 1))
  if [ "$i" -gt 300 ] || ! kill -0 "$sim_pid" 2>/dev/null; then
    echo "FAIL: nav-sim did not get ready"; cat "$out/sim.out"; exit 1
  fi
  sleep 0.1
done
rc=0
# shellcheck disable=SC2086
$emu "$run" "$bundle" --bus "udp:127.0.0.1:$sim_port:$run_port" --start 400,500,0 --goal target \
  --log "$out/run.csv" $margins >"$out/run.out" 2>&1 || rc=$?
cat "$out/run.out"
kill -TERM "$sim_pid"
sim_rc=0
wait "$sim_pid" || sim_rc=$?
trap - EXIT
[ "$rc" -eq 0 ] || { echo "FAIL: nav-run exit $rc"; cat "$out/sim.out"; exit 1; }
[ "$sim_rc" -eq 0 ] || { echo "FAIL: nav-sim exit $sim_rc"; cat "$out/sim.out"; exit 1; }
# nav-sim's own (true) trajectory ends at the goal (2600, 500) within 100 mm (as tests/unit/test_can_e2e.cpp).
tail -n 1 "$out/true.csv" | awk -F, '{ dx = $2 - 2600; dy = $3 - 500
  if (dx * dx + dy * dy > 10000) { print "FAIL: nav-sim ends at " $2 ", " $3; exit 1 } }'
echo "ok: reached over UDP; nav-sim logged $(($(wc -l <"$out/true.csv") - 1)) rows"
