#!/usr/bin/env bash
# Regenerates the learning-factory RTLS sample (trace + truth) from the scenario's
# true facility poses: 8 products, 5 facilities each, 2 Hz, sigma 7 cm, drop-outs,
# duplicates and out-of-order rows (flow/trace_sim.h). Usage: make-sample.sh PLANTSHADOW_BINARY
set -euo pipefail
bin=${1:-build/release/apps/plantshadow/plantshadow}
here=$(cd "$(dirname "$0")" && pwd)
"$bin" flow simulate --scenario learning-factory --seed 1 --products 8 --steps 5 \
  --trace "$here/learning-factory.csv" --truth "$here/learning-factory-truth.csv"
