#!/bin/sh
# nav_bench_json.sh NAV_BENCH PYTHON3 BENCHMARK INPUT WORKDIR
# Runs one nav-bench benchmark with two iterations and checks that its --json document (written
# with -o) validates against docs/nav-bench.schema.json and names that benchmark.
set -eu
bench=$1 python=$2 name=$3 input=$4 dir=$5
mkdir -p "$dir"
out="$dir/$name.json"
rm -f "$out"
"$bench" "$name" "$input" --iterations 2 --warmup 1 --quiet --json -o "$out" >/dev/null
"$python" - "$out" docs/nav-bench.schema.json "$name" <<'PY'
import json, sys
try:
    import jsonschema
except ImportError:
    sys.exit("python3-jsonschema is missing: run scripts/setup.sh")
doc = json.load(open(sys.argv[1]))
schema = json.load(open(sys.argv[2]))
jsonschema.Draft7Validator.check_schema(schema)
jsonschema.validate(doc, schema, cls=jsonschema.Draft7Validator)
if doc["benchmark"] != sys.argv[3]:
    sys.exit("benchmark is %r, expected %r" % (doc["benchmark"], sys.argv[3]))
if any(r["iterations"] != 2 for r in doc["results"]):
    sys.exit("--iterations 2 not honoured: %r" % [r["iterations"] for r in doc["results"]])
print("valid:", sys.argv[1])
PY
