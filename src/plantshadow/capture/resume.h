// Resumable capture: the scan of a capture cut at checkpoints, so that a capture
// the camera breaks off (a timeout or a 5xx after the driver's retries, a lost
// connection) keeps what it measured and can be continued (`capture --resume DIR`).
//
// RunResumableCapture(plant, camera, detector, options, start, checkpoint):
//   1. the rough scan (RunRoughScan), unless `start.rough_done`; then the rough
//      hits are rebuilt from the recorded rough sightings (HitFromDetection on the
//      recorded reading, zoom, centre and corners: the same aim and distance);
//   2. the fine scan (FastFineScan / PaperFineScan) over the hits not in
//      `start.fine_done_tags`, in chunks of `tags_per_checkpoint` hits taken in
//      order of their pan angle (a chunk is a sector of the hall, so the fast fine
//      scan still shares views inside it);
//   3. SolveRecorded over everything measured.
//   After the rough scan and after every chunk, `checkpoint` is called with the
//   state so far (a ResumeState: everything measured, what is done). A checkpoint
//   that fails ends the capture with its error.
//   Errors of the camera come back with the driver's message (camera, step, last
//   reply) prefixed by "capture with <Describe()>: <phase>: ".
//   Observations: as RunScan's (rough sightings then fine ones; missing tags =
//   the plant's tags without a fine observation; seconds summed over sessions).
//
// PartialCapture: a ResumeState plus what is needed to continue it (the plant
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

struct ResumeState {
  bool rough_done = false;
  std::vector<int> fine_done_tags;  // tags whose fine-scan chunk completed (seen or not)
  Observations observations;        // everything measured so far
};

using CheckpointFn = std::function<Status(const ResumeState&)>;

struct ResumableCaptureOptions {
  CaptureOptions capture;
  int tags_per_checkpoint = 8;
  Status Check() const;
};

Result<CaptureResult> RunResumableCapture(const Plant& plant, PtzCamera& camera, AprilTagDetector& detector,
                                          const ResumableCaptureOptions& options, const ResumeState& start,
                                          const CheckpointFn& checkpoint);

struct PartialCapture {
  std::string plant_yaml;    // the plant file's text
  std::string plant_source;  // the plant file's path (messages, relative model files)
  std::string camera_uri;    // as given; "" = the plant's camera
  std::string strategy = "fast";
  std::string method = "adjusted";
  std::optional<unsigned> seed;
  std::string profile_yaml;  // "" = the default profile
  std::string failure;       // why the capture stopped (the error message)
  ResumeState state;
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
