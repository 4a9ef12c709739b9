// Subcommand registry of the `plantshadow` CLI.
//
// Each subcommand lives in its own file and registers itself at static
// initialisation with PLANTSHADOW_COMMAND(name, setup): `setup` adds the
// subcommand's options to CLI11 and returns the function that runs it. The
// function returns the process exit code (0 success, 1 failure with a message
// already printed, 2 usage error).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace plantshadow::cli {

using RunFn = std::function<int()>;
using SetupFn = std::function<RunFn(CLI::App& subcommand)>;

struct CommandEntry {
  std::string name;
  std::string description;
  SetupFn setup;
};

std::vector<CommandEntry>& Registry();
bool RegisterCommand(std::string name, std::string description, SetupFn setup);

// Prints "plantshadow: error: <message>" to stderr and returns 1.
int Fail(const std::string& message);

}  // namespace plantshadow::cli

#define PLANTSHADOW_COMMAND(ident, name, description, setup) \
  static const bool ident##_registered = ::plantshadow::cli::RegisterCommand(name, description, setup)
