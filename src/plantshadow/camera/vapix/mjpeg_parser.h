// MjpegParser: splits a multipart/x-mixed-replace byte stream (an MJPEG camera
// stream, RFC 2046 section 5.1 multipart syntax) into its parts, incrementally.
//
// Contract:
//   stream  = *garbage ( delimiter headers CRLF CRLF body )*
//   delimiter = "--" BOUNDARY (or BOUNDARY itself when the header's boundary
//               already starts with "--", as some cameras send it)
//   headers = lines "Name: value"; Content-Type and Content-Length are read
//             (names case-insensitive; "\n" alone accepted as a line end).
// - With a valid Content-Length the body is exactly that many bytes; without
//   one, the body runs to the next "\r\n" delimiter.
// - Garbage before a delimiter is skipped and counted; a part whose headers are
//   longer than `max_header_bytes`, whose Content-Length is not a decimal number
//   or is above `max_part_bytes`, is dropped and counted as malformed, and the
//   parser searches for the next delimiter. Memory stays bounded by
//   max_part_bytes + max_header_bytes + the boundary length, whatever is fed.
// - Feed() never throws, never aborts on input: any byte sequence is valid input.
// BoundaryFromContentType() reads the boundary parameter (quoted or not) of a
// "multipart/x-mixed-replace; boundary=..." header (RFC 2046 section 5.1.1).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "plantshadow/core/error.h"

namespace plantshadow {

struct MjpegPart {
  std::string content_type;  // as sent, may be empty
  std::string data;          // the body bytes
};

Result<std::string> BoundaryFromContentType(std::string_view content_type);

struct MjpegParserOptions {
  std::size_t max_part_bytes = 32u << 20;   // 32 MiB
  std::size_t max_header_bytes = 16u << 10;  // 16 KiB
  Status Check() const;
};

class MjpegParser {
 public:
  // Precondition: boundary not empty, options.Check() ok.
  explicit MjpegParser(std::string boundary, MjpegParserOptions options = {});

  // Appends bytes and returns every part completed by them, in stream order.
  std::vector<MjpegPart> Feed(std::string_view bytes);

  std::size_t skipped_bytes() const { return skipped_bytes_; }
  std::size_t malformed_parts() const { return malformed_parts_; }
  std::size_t buffered_bytes() const { return buffer_.size(); }

 private:
  enum class State { kSeekDelimiter, kHeaders, kBodyWithLength, kBodyToDelimiter };
  // Each returns false when it needs more bytes.
  bool StepSeek();
  bool StepHeaders();
  bool StepBodyWithLength(std::vector<MjpegPart>& out);
  bool StepBodyToDelimiter(std::vector<MjpegPart>& out);
  void Consume(std::size_t n);

  std::string delimiter_;
  MjpegParserOptions options_;
  State state_ = State::kSeekDelimiter;
  std::string buffer_;
  std::size_t start_ = 0;  // parsed prefix of buffer_ not yet erased
  std::string part_type_;
  std::size_t part_length_ = 0;
  std::size_t skipped_bytes_ = 0;
  std::size_t malformed_parts_ = 0;
};

}  // namespace plantshadow
