#!/usr/bin/env bash
# `make bench`: every benchmark, figures as JSON under build/bench-results/.
set -euo pipefail
build=${1:-build/release}
out="$build/bench-results"
mkdir -p "$out"
status=0
for b in "$build"/bench/*_benchmark; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  if ! "$b" --json "$out/$name.json"; then
    echo "bench: $name FAILED" >&2
    status=1
  fi
done
exit $status
