#!/bin/sh
# same_decisions.sh EMULATOR TARGET_NAV_RUN HOST_NAV_RUN BUNDLE OUT_DIR N NAV_RUN_ARGS...
# The target's nav-run (under EMULATOR, e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu") and the
# build machine's, on the same bundle (made on the build machine) with --bus sim and the same
# arguments and seed: their trajectory logs must agree on the first N cycles in every column but
# cycle_ms (a time measurement): the true and estimated poses, wheel speeds, the commands sent,
# status and leg. Fails on the first differing cycle, printing both rows.
set -eu
emu=$1 target=$2 host=$3 bundle=$4 out=$5 n=$6
shift 6
rm -rf "$out"
mkdir -p "$out"
rc_host=0 rc_target=0
"$host" "$bundle" --bus sim --log "$out/host.csv" "$@" >"$out/host.out" 2>&1 || rc_host=$?
# shellcheck disable=SC2086
$emu "$target" "$bundle" --bus sim --log "$out/target.csv" "$@" >"$out/target.out" 2>&1 ||
  rc_target=$?
echo "host: exit $rc_host: $(cat "$out/host.out")"
echo "target: exit $rc_target: $(cat "$out/target.out")"
[ "$rc_host" -eq "$rc_target" ] || { echo "FAIL: exit codes differ"; exit 1; }
# The log without its cycle_ms column (the CPU time differs), found by name: the trajectory
# log's columns after the first nine may grow (docs/trajectory-log.md).
without_cycle_ms() {
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "cycle_ms") c = i }
                    { if (c) $c = ""; print }' "$1"
}
without_cycle_ms "$out/host.csv" >"$out/host.same"
without_cycle_ms "$out/target.csv" >"$out/target.same"
# Header + N cycles.
head -n $((n + 1)) "$out/host.same" >"$out/host.first"
head -n $((n + 1)) "$out/target.same" >"$out/target.first"
rows=$(($(wc -l <"$out/host.first") - 1))
[ "$rows" -eq "$n" ] || { echo "FAIL: the host log has $rows cycles, fewer than $n"; exit 1; }
if ! cmp -s "$out/host.first" "$out/target.first"; then
  echo "FAIL: the first $n cycles differ; first difference (host, then target):"
  diff "$out/host.first" "$out/target.first" | head -n 6
  exit 1
fi
# For the record: how much of the whole run agrees (not a pass criterion).
total=$(($(wc -l <"$out/host.csv") - 1))
same=$(paste -d'|' "$out/host.same" "$out/target.same" |
  awk -F'|' '$1 == $2 { n++ } $1 != $2 { exit } END { print n - 1 }')
echo "ok: the first $n cycles agree ($same of $total logged cycles agree from the start)"
