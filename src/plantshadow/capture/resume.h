// Resumable capture: a capture the camera breaks off (a timeout or a 5xx after
// the driver's retries, a lost connection) keeps what it measured and can be
// continued (`capture --resume DIR`). The scan itself checkpoints
// (capture.h RunCapture with a ScanState); this file keeps that state on disk.
//
// PartialCapture: a ScanState plus what is needed to continue it (the plant
// file's text, the camera URI — never a password —, strategy, method, seed, the
// camera profile's YAML, and why it stopped). Saved as DIR/observations.partial.json
// (kPartialCaptureFile), atomically; never named observations.json, so an earlier
// shadow in DIR stays whole and `plantshadow solve` does not mistake it for one.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plantshadow/capture/capture.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

inline constexpr const char* kPartialCaptureFile = "observations.partial.json";

struct PartialCapture {
  std::string plant_yaml;    // the plant file's text
  std::string plant_source;  // the plant file's path (messages, relative model files)
  std::string camera_uri;    // as given; "" = the plant's camera
  std::string strategy = "fast";
  std::string method = "adjusted";
  std::optional<unsigned> seed;
  std::string profile_yaml;  // "" = the default profile
  std::string failure;       // why the capture stopped (the error message)
  ScanState state;
};

std::string PartialCaptureToJson(const PartialCapture& partial);
// Errors name `source` and the field (JsonReader paths).
Result<PartialCapture> PartialCaptureFromJson(const std::string& text, const std::string& source);
Status SavePartialCapture(const std::filesystem::path& dir, const PartialCapture& partial);
// kNotFound if DIR holds no partial capture.
Result<PartialCapture> LoadPartialCapture(const std::filesystem::path& dir);
// Removes DIR/observations.partial.json if it is there.
Status RemovePartialCapture(const std::filesystem::path& dir);

}  // namespace plantshadow
