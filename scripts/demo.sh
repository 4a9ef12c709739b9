#!/usr/bin/env bash
# `make demo`: the main job on the built-in default.
set -euo pipefail
build=${1:-build/release}
exec "$build/apps/plantshadow/plantshadow" demo
