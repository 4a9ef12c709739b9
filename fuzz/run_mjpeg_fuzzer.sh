#!/usr/bin/env bash
# The long fuzz run of the MJPEG parser with libFuzzer (clang + libclang-rt-14-dev):
#   fuzz/run_mjpeg_fuzzer.sh [SECONDS=600]
# Builds fuzz/mjpeg_parser_fuzzer.cc with the parser sources, ASan and UBSan into
# build/fuzz/, and runs it on a corpus seeded with well-formed streams.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/build/fuzz"
seconds="${1:-600}"
mkdir -p "$out/corpus"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -I"$root/src" \
  "$root/fuzz/mjpeg_parser_fuzzer.cc" "$root/src/plantshadow/camera/vapix/mjpeg_parser.cc" \
  "$root/src/plantshadow/core/error.cc" -o "$out/mjpeg_parser_fuzzer"
# Seeds: boundary length byte, boundary, a stream with and without Content-Length.
printf '\x02bb--bb\r\nContent-Type: image/jpeg\r\nContent-Length: 4\r\n\r\nabcd\r\n--bb\r\n\r\nxyz\r\n--bb--\r\n' \
  > "$out/corpus/seed1"
printf '\x05frame--frame\nContent-Length: 2\n\nzz\n--frame\n' > "$out/corpus/seed2"
"$out/mjpeg_parser_fuzzer" -max_total_time="$seconds" -max_len=20000 "$out/corpus"
