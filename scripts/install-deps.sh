#!/usr/bin/env bash
# Installs the Debian packages plantshadow builds, tests and benchmarks with.
# Idempotent: when every package is already there it only checks (about a second).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git time
  clang-format clang-tidy clang libclang-rt-dev
  libeigen3-dev libceres-dev libopengv-dev
  libapriltag-dev libopencv-dev
  libcurl4-openssl-dev libssl-dev libcpp-httplib-dev libpugixml-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libsqlite3-dev libassimp-dev libtinygltf-dev libcairo2-dev
  libmosquitto-dev
  mosquitto chromium
  libgtest-dev libgmock-dev libbenchmark-dev
  libxml2-utils python3 python3-collada
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
