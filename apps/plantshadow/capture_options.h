// Options shared by `demo` and `capture`: strategy, method, seed, profile,
// progress on stderr — and the one function that runs a capture and writes it.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "plantshadow/plant/plant.h"

namespace plantshadow::cli {

struct CaptureFlags {
  std::string strategy = "fast";
  std::string method = "adjusted";
  std::optional<unsigned> seed;
  std::string profile;
  std::string camera;
  std::string credentials;  // a 0600 file with the camera password
  std::optional<double> settle_s;  // real cameras: rest -> first usable frame (driver default 0.15 s)
  std::string resume;       // an output folder with an interrupted capture (not added by AddTo)
  bool quiet = false;

  void AddTo(CLI::App& app);
};

// Captures `plant` (its YAML text `plant_yaml` is copied into the output),
// writes the output folder with every export and prints the summary. `model_dir`
// is where the plant's relative model files are. Returns the exit code.
int RunCaptureCommand(const Plant& plant, const std::string& plant_yaml, const std::filesystem::path& model_dir,
                      const std::filesystem::path& out, const CaptureFlags& flags);

}  // namespace plantshadow::cli
