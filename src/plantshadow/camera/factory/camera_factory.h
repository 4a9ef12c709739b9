// OpenCamera: the one place a camera is opened from its URI (camera_uri.h), behind
// the PtzCamera interface, for every command (capture, calibrate, watch, serve).
//
//   sim:[SPEC]                        the plant file's virtual camera (its simulation
//                                     section; `seed` overrides the file's seed)
//   vapix://USER@HOST[:PORT]          VapixCamera (camera/vapix/vapix_camera.h), connected
//   onvif://USER@HOST[:PORT][/PATH]   OnvifCamera (camera/onvif/onvif_camera.h), connected
//
// Contract:
// - An empty `uri` means the plant file's camera.uri.
// - vapix/onvif: the password comes from LoadCameraPassword (camera_uri.h: the
//   environment variable kCameraPasswordEnv, else `options.credentials_file`, mode
//   0600), the one credentials path of every command. It is handed to the driver
//   only; no message, Describe() or file holds it (Describe() is
//   "vapix://USER@HOST:PORT" / "onvif://USER@HOST:PORT/PATH").
// - The real drivers are connected before they are returned (reachability and
//   credentials checked): a wrong password is a kAuth error, nobody answering a
//   kTimeout, both naming the camera and the step.
// - Errors: a bad URI (kInvalidArgument), `sim:` without a simulation section,
//   no password (kAuth), the driver's connection errors.
// Library plantshadow_camera_factory (it links every driver; the drivers link the
// camera base, so the factory cannot live in it).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "plantshadow/camera/camera_profile.h"
#include "plantshadow/camera/onvif/onvif_camera.h"
#include "plantshadow/camera/ptz_camera.h"
#include "plantshadow/camera/vapix/vapix_camera.h"
#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

struct OpenCameraOptions {
  std::optional<unsigned> seed;                           // sim: only
  double sim_start_time_s = 0.0;                          // sim: where the virtual clock starts
  std::optional<std::filesystem::path> credentials_file;  // vapix/onvif, if the environment has no password
  VapixOptions vapix;  // defaults suit a real Axis camera (settle delay 0.15 s)
  OnvifOptions onvif;
  Status Check() const;
};

Result<std::unique_ptr<PtzCamera>> OpenCamera(const Plant& plant, const std::string& uri,
                                              const OpenCameraOptions& options);

// What the drivers take from a camera profile: the wait for a move to begin
// (MotionStartTimeout: twice the measured command-to-motion latency + 0.25 s; the
// drivers' own default when the profile has no measurement).
void UseCameraProfile(const CameraProfile& profile, OpenCameraOptions* options);

// The same with default driver options (what `capture` uses unless told otherwise).
Result<std::unique_ptr<PtzCamera>> OpenCamera(const Plant& plant, const std::string& uri,
                                              std::optional<unsigned> seed);

}  // namespace plantshadow
