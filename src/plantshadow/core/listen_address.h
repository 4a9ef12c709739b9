// Parses a listening address given on the command line ("HOST:PORT",
// "[::1]:8080"). One parser for every command that listens: `serve`
// (--listen) and `camera-sim` (--listen).
//
// Contract: the host is returned without IPv6 brackets; the port is a whole
// number in 0..65535 (0 asks the system for a free port). An error names the
// flag and the text, and says what was expected.
#pragma once

#include <string>

#include "plantshadow/core/error.h"

namespace plantshadow {

struct ListenAddress {
  std::string host;
  int port = 0;
};

// `flag` names the option in errors, e.g. "--listen".
Result<ListenAddress> ParseListenAddress(const std::string& text, const std::string& flag = "--listen");

}  // namespace plantshadow
