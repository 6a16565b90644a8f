#!/bin/sh
# docs/examples/strategy.py (the Python strategy of docs/service.md) against nav-run --serve
# --bus sim on the Eurobot bundle: every goal of its plan reached; every line the service sends
# (to the strategy's neighbour `nav-cmd watch` and to a client of its own) and the commands it
# documents validate against docs/service.schema.json; and the copy printed in docs/service.md is
# the file itself.
# Usage: strategy_example.sh NAV_MAP NAV_RUN NAV_CMD PYTHON3 SOURCE_DIR WORK_DIR
set -eu
nav_map=$1 nav_run=$2 nav_cmd=$3 python=$4 src=$5 work=$6
rm -rf "$work" && mkdir -p "$work"
"$nav_map" build "$src/maps/eurobot.yaml" -o "$work/bundle" >"$work/build.out"
"$nav_run" "$work/bundle" --start 400,500,0 --serve 127.0.0.1:0 --match-s 100 --sim-speed 5 \
  >"$work/nav-run.out" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
port=
for _ in $(seq 100); do  # nav-run prints the port it bound once its set-up is done
  port=$(sed -n 's/.*(port \([0-9]*\)).*/\1/p' "$work/nav-run.out")
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { cat "$work/nav-run.out"; echo "nav-run did not start serving"; exit 1; }
"$nav_cmd" "127.0.0.1:$port" watch >"$work/watch.out" 2>&1 &
watch=$!
trap 'kill $pid $watch 2>/dev/null || true' EXIT
timeout 120 "$python" "$src/docs/examples/strategy.py" "$port" >"$work/strategy.out"
cat "$work/strategy.out"
kill -INT $watch
wait $watch
timeout 60 "$python" "$src/tests/service/validate_schema.py" "$port" \
  "$src/docs/service.schema.json" "$work/watch.out"
kill -TERM $pid
wait $pid
trap - EXIT
reached=$(grep -c ' reached ' "$work/strategy.out" || true)
[ "$reached" -eq 4 ] || { echo "expected 4 goals reached, got $reached"; exit 1; }
# The documentation shows the example as it is.
"$python" - "$src/docs/service.md" "$src/docs/examples/strategy.py" <<'PY'
import sys
doc, example = open(sys.argv[1]).read(), open(sys.argv[2]).read()
block = doc.split("```python\n", 1)[1].split("```", 1)[0]
sys.exit(0 if block == example else "docs/service.md's example differs from docs/examples/strategy.py")
PY
echo "strategy example: 4 goals reached, docs in step"
