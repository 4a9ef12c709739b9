// libFuzzer target for the MJPEG multipart parser (camera/vapix/mjpeg_parser.h).
// The input is split at its first byte into a boundary length and chunks, so the
// fuzzer also explores how the stream is cut into Feed() calls. Invariants
// checked: no crash, bounded buffering, parts never larger than the limit.
// Build and run: fuzz/run_mjpeg_fuzzer.sh [SECONDS] (clang with libFuzzer).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "plantshadow/camera/vapix/mjpeg_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using plantshadow::MjpegParser;
  using plantshadow::MjpegParserOptions;
  if (size < 2) return 0;
  const std::size_t boundary_len = 1 + data[0] % 16;
  if (size < 1 + boundary_len) return 0;
  const std::string boundary(reinterpret_cast<const char*>(data + 1), boundary_len);
  MjpegParserOptions options;
  options.max_part_bytes = 4096;
  options.max_header_bytes = 256;
  MjpegParser parser(boundary, options);
  std::size_t pos = 1 + boundary_len;
  std::size_t chunk = 1;
  while (pos < size) {
    const std::size_t n = std::min(chunk, size - pos);
    for (const auto& part : parser.Feed(std::string_view(reinterpret_cast<const char*>(data + pos), n))) {
      if (part.data.size() > options.max_part_bytes) std::abort();
    }
    if (parser.buffered_bytes() > options.max_part_bytes + options.max_header_bytes + 2 * boundary_len + 64 + n) {
      std::abort();
    }
    pos += n;
    chunk = chunk * 3 % 257 + 1;
  }
  return 0;
}
