#!/bin/sh
# nav_bench_scaling.sh NAV_BENCH WORKDIR
# nav-bench scaling --quick: every CSV has its header and as many fields per row as the header
# names, every plot is a PNG, and no temporary file is left behind.
set -eu
bench=$1 dir=$2
rm -rf "$dir"
"$bench" scaling maps/eurobot.yaml --quick --quiet -o "$dir" >/dev/null
check() {  # STEM FIRST_HEADER_FIELD
  csv="$dir/$1.csv"
  head -n 1 "$csv" | grep -q "^$2," || { echo "$csv: header does not start with $2"; exit 1; }
  awk -F, 'NR == 1 { n = NF } NF != n { print FILENAME ": line " NR " has " NF " fields, header " n; bad = 1 }
           END { if (NR < 3) { print FILENAME ": fewer than two rows"; bad = 1 }; exit bad }' "$csv"
  # PNG signature: \211PNG
  [ "$(head -c 4 "$dir/$1.png" | od -An -c | tr -d ' ')" = "211PNG" ] ||
    { echo "$dir/$1.png is not a PNG"; exit 1; }
}
check scaling-obstacles obstacles
check scaling-robot-vertices robot_vertices
check scaling-samples sampler
check scaling-nf-resolution resolution_mm
if ls "$dir" | grep -q tmp; then echo "temporary files left in $dir"; exit 1; fi
echo "scaling outputs ok"
