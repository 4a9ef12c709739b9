// ASCII text helpers for protocol text (HTTP headers, Digest parameters, MJPEG
// part headers), where case and white space are defined over ASCII only:
//   AsciiLower       'A'..'Z' to 'a'..'z'; every other byte unchanged (no locale).
//   IsAsciiSpace     ' ', '\t', '\r' or '\n' (not '\v', '\f': no protocol here uses them).
//   TrimAsciiSpace   the view without leading and trailing IsAsciiSpace bytes.
#pragma once

#include <string>
#include <string_view>

namespace plantshadow {

std::string AsciiLower(std::string_view text);
bool IsAsciiSpace(char c);
std::string_view TrimAsciiSpace(std::string_view text);

}  // namespace plantshadow
