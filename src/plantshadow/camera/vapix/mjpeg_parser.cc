#include "plantshadow/camera/vapix/mjpeg_parser.h"

#include <algorithm>
#include <utility>

#include "plantshadow/core/ascii.h"

namespace plantshadow {
namespace {


}  // namespace

Result<std::string> BoundaryFromContentType(std::string_view content_type) {
  const std::string lower = AsciiLower(content_type);
  if (lower.find("multipart/") == std::string::npos) {
    return MakeError(ErrorCode::kProtocol, "MJPEG stream: Content-Type '" + std::string(content_type) +
                                               "' is not multipart/x-mixed-replace");
  }
  const std::size_t key = lower.find("boundary=");
  if (key == std::string::npos) {
    return MakeError(ErrorCode::kProtocol,
                     "MJPEG stream: Content-Type '" + std::string(content_type) + "' has no boundary parameter");
  }
  std::string_view rest = content_type.substr(key + 9);
  std::string boundary;
  if (!rest.empty() && rest.front() == '"') {
    const std::size_t close = rest.find('"', 1);
    if (close == std::string_view::npos) {
      return MakeError(ErrorCode::kProtocol, "MJPEG stream: unterminated quoted boundary in Content-Type '" +
                                                 std::string(content_type) + "'");
    }
    boundary = std::string(rest.substr(1, close - 1));
  } else {
    const std::size_t end = rest.find_first_of("; \t\r\n");
    boundary = std::string(TrimAsciiSpace(rest.substr(0, end)));
  }
  if (boundary.empty() || boundary.size() > 200) {
    return MakeError(ErrorCode::kProtocol, "MJPEG stream: boundary in Content-Type '" + std::string(content_type) +
                                               "' must have 1 to 200 characters (RFC 2046: 1 to 70)");
  }
  return boundary;
}

Status MjpegParserOptions::Check() const {
  if (max_part_bytes < 1 || max_header_bytes < 16) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "MjpegParserOptions: max_part_bytes must be >= 1 and max_header_bytes >= 16");
  }
  return Status::Ok();
}

MjpegParser::MjpegParser(std::string boundary, MjpegParserOptions options) : options_(options) {
  PS_CHECK(!boundary.empty(), "MJPEG boundary must not be empty");
  PS_CHECK(options_.Check().ok(), "invalid MjpegParserOptions");
  delimiter_ = boundary.rfind("--", 0) == 0 ? boundary : "--" + boundary;
}

void MjpegParser::Consume(std::size_t n) { start_ += n; }

std::vector<MjpegPart> MjpegParser::Feed(std::string_view bytes) {
  std::vector<MjpegPart> out;
  buffer_.append(bytes.data(), bytes.size());
  for (;;) {
    bool progressed = false;
    switch (state_) {
      case State::kSeekDelimiter: progressed = StepSeek(); break;
      case State::kHeaders: progressed = StepHeaders(); break;
      case State::kBodyWithLength: progressed = StepBodyWithLength(out); break;
      case State::kBodyToDelimiter: progressed = StepBodyToDelimiter(out); break;
    }
    if (!progressed) break;
  }
  // Drop the consumed prefix (amortised: only when it is at least half the buffer).
  if (start_ > 0 && start_ * 2 >= buffer_.size()) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  return out;
}

bool MjpegParser::StepSeek() {
  const std::string_view view(buffer_.data() + start_, buffer_.size() - start_);
  const std::size_t pos = view.find(delimiter_);
  if (pos == std::string_view::npos) {
    // Keep the tail that could be the start of a delimiter.
    const std::size_t keep = std::min(view.size(), delimiter_.size() - 1);
    skipped_bytes_ += view.size() - keep;
    Consume(view.size() - keep);
    return false;
  }
  skipped_bytes_ += pos;
  Consume(pos + delimiter_.size());
  state_ = State::kHeaders;
  return true;
}

bool MjpegParser::StepHeaders() {
  const std::string_view view(buffer_.data() + start_, buffer_.size() - start_);
  // The rest of the delimiter line, then header lines, then an empty line.
  std::size_t end = std::string_view::npos;
  std::size_t end_len = 0;
  const std::size_t crlf = view.find("\r\n\r\n");
  const std::size_t lflf = view.find("\n\n");
  if (crlf != std::string_view::npos && (lflf == std::string_view::npos || crlf <= lflf)) {
    end = crlf;
    end_len = 4;
  } else if (lflf != std::string_view::npos) {
    end = lflf;
    end_len = 2;
  }
  const std::size_t limit = options_.max_header_bytes;
  if (end == std::string_view::npos) {
    if (view.size() > limit) {
      ++malformed_parts_;
      state_ = State::kSeekDelimiter;
      return true;
    }
    return false;
  }
  if (end > limit) {
    ++malformed_parts_;
    state_ = State::kSeekDelimiter;
    return true;
  }
  const std::string_view block = view.substr(0, end);
  // The closing delimiter "--BOUNDARY--" ends the multipart body: look for a new one.
  if (block.rfind("--", 0) == 0) {
    Consume(2);
    state_ = State::kSeekDelimiter;
    return true;
  }
  part_type_.clear();
  bool have_length = false;
  bool bad_length = false;
  std::size_t length = 0;
  std::size_t line_start = 0;
  bool first_line = true;
  while (line_start <= block.size()) {
    std::size_t line_end = block.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = block.size();
    const std::string_view line = TrimAsciiSpace(block.substr(line_start, line_end - line_start));
    line_start = line_end + 1;
    if (first_line) {  // the remainder of the delimiter line (transport padding)
      first_line = false;
      continue;
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string name = AsciiLower(TrimAsciiSpace(line.substr(0, colon)));
    const std::string_view value = TrimAsciiSpace(line.substr(colon + 1));
    if (name == "content-type") {
      part_type_ = std::string(value);
    } else if (name == "content-length") {
      if (value.empty() || value.size() > 12 ||
          !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        bad_length = true;
      } else {
        length = std::stoull(std::string(value));
        have_length = true;
      }
    }
  }
  Consume(end + end_len);
  if (bad_length || (have_length && length > options_.max_part_bytes)) {
    ++malformed_parts_;
    state_ = State::kSeekDelimiter;
    return true;
  }
  if (have_length) {
    part_length_ = length;
    state_ = State::kBodyWithLength;
  } else {
    state_ = State::kBodyToDelimiter;
  }
  return true;
}

bool MjpegParser::StepBodyWithLength(std::vector<MjpegPart>& out) {
  if (buffer_.size() - start_ < part_length_) return false;
  out.push_back(MjpegPart{std::move(part_type_), buffer_.substr(start_, part_length_)});
  part_type_.clear();
  Consume(part_length_);
  state_ = State::kSeekDelimiter;
  return true;
}

bool MjpegParser::StepBodyToDelimiter(std::vector<MjpegPart>& out) {
  const std::string_view view(buffer_.data() + start_, buffer_.size() - start_);
  const std::string marker = "\r\n" + delimiter_;
  const std::size_t pos = view.find(marker);
  if (pos == std::string_view::npos) {
    if (view.size() > options_.max_part_bytes + marker.size()) {
      ++malformed_parts_;
      Consume(view.size() - (marker.size() - 1));
      state_ = State::kSeekDelimiter;
      return true;
    }
    return false;
  }
  if (pos > options_.max_part_bytes) {
    ++malformed_parts_;
  } else {
    out.push_back(MjpegPart{std::move(part_type_), std::string(view.substr(0, pos))});
  }
  part_type_.clear();
  Consume(pos + 2);  // leave the delimiter for StepSeek
  state_ = State::kSeekDelimiter;
  return true;
}

}  // namespace plantshadow
