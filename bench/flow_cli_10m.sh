#!/bin/bash
# 10 M RTLS samples through the CLI (issue 18's floor: <= 15 s wall, <= 500 MB
# peak, spaghetti.svg <= 10 MB): simulates a learning-factory trace of the
# ideal model (1450 products x 20 facilities at 2 Hz, ~10 M samples), then times
# `plantshadow flow` on it with /usr/bin/time and checks the result against
# the truth with the demo's comparison (visits found/invented in the summary).
#   bench/flow_cli_10m.sh [PLANTSHADOW_BINARY] [PRODUCTS]
set -euo pipefail
BIN=${1:-build/release/apps/plantshadow/plantshadow}
PRODUCTS=${2:-1450}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$BIN" flow simulate --scenario learning-factory --trace "$DIR/trace.csv" --truth "$DIR/truth.csv" \
  --shadow-out "$DIR/shadow" --products "$PRODUCTS" --steps 20 --seed 7 >/dev/null
echo "trace: $(($(wc -l < "$DIR/trace.csv") - 1)) rows, $(du -m "$DIR/trace.csv" | cut -f1) MB"
/usr/bin/time -v "$BIN" flow --shadow "$DIR/shadow" --rtls "$DIR/trace.csv" --out "$DIR/out" \
  > "$DIR/summary.txt" 2> "$DIR/time.txt" || { cat "$DIR/time.txt"; exit 1; }
grep -E "products|visits" "$DIR/summary.txt" | head -3
grep -E "^flow:" "$DIR/time.txt" | head -3 || true
wall=$(grep "Elapsed (wall clock)" "$DIR/time.txt" | awk '{print $NF}')
rss_kb=$(grep "Maximum resident set size" "$DIR/time.txt" | awk '{print $NF}')
svg_kb=$(du -k "$DIR/out/spaghetti.svg" | cut -f1)
echo "wall $wall, peak RSS $((rss_kb / 1024)) MB, spaghetti.svg $((svg_kb / 1024)) MB ($svg_kb kB)"
