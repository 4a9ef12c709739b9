#include "plantshadow/core/listen_address.h"

#include <charconv>

namespace plantshadow {

Result<ListenAddress> ParseListenAddress(const std::string& text, const std::string& flag) {
  const std::string quoted = flag + " \"" + text + "\": ";
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    return MakeError(ErrorCode::kInvalidArgument, quoted + "expected HOST:PORT, e.g. 127.0.0.1:8080");
  ListenAddress address;
  address.host = text.substr(0, colon);
  if (address.host.size() > 2 && address.host.front() == '[' && address.host.back() == ']')
    address.host = address.host.substr(1, address.host.size() - 2);
  const char* first = text.data() + colon + 1;
  const char* last = text.data() + text.size();
  long port = -1;
  const auto [end, ec] = std::from_chars(first, last, port);
  if (ec != std::errc() || end != last) return MakeError(ErrorCode::kInvalidArgument, quoted + "the port is not a number");
  if (port < 0 || port > 65535) return MakeError(ErrorCode::kInvalidArgument, quoted + "the port must be in 0..65535");
  address.port = static_cast<int>(port);
  return address;
}

}  // namespace plantshadow
