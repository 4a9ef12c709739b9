// ASCII text helpers for protocol text (HTTP headers, Digest parameters, MJPEG
// part headers), where case and white space are defined over ASCII only:
//   AsciiLower       'A'..'Z' to 'a'..'z'; every other byte unchanged (no locale).
//   TrimAsciiSpace   the view without leading and trailing ' ', '\t', '\r', '\n'.
#pragma once

#include <string>
#include <string_view>

namespace plantshadow {

std::string AsciiLower(std::string_view text);
std::string_view TrimAsciiSpace(std::string_view text);

}  // namespace plantshadow
