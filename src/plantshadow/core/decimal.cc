#include "plantshadow/core/decimal.h"

#include <charconv>

namespace plantshadow {

std::string ShortestDecimal(double v) {
  char buf[64];  // the longest shortest form of a double is 24 characters
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

}  // namespace plantshadow
