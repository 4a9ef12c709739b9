// `plantshadow version`: the version of this build.
#include <iostream>

#include "command.h"

namespace plantshadow::cli {
namespace {

RunFn SetupVersion(CLI::App& /*sub*/) {
  return [] {
    std::cout << "plantshadow 0.1.0\n";
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(version, "version", "Print the version", SetupVersion);

}  // namespace plantshadow::cli
