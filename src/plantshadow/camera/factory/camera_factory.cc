#include "plantshadow/camera/factory/camera_factory.h"

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/log.h"

namespace plantshadow {
namespace {

Result<std::unique_ptr<PtzCamera>> OpenSim(const Plant& plant, std::optional<unsigned> seed, double start_time_s) {
  if (!plant.simulation) {
    return MakeError(ErrorCode::kInvalidArgument,
                     plant.source_path + ": camera sim: needs a simulation section in the plant file");
  }
  Plant simulated = plant;
  if (seed) simulated.simulation->seed = *seed;
  SimCameraOptions sim;
  sim.start_time_s = start_time_s;
  auto camera = SimPtzCamera::Create(simulated, sim);
  if (!camera.ok()) return camera.error();
  return std::unique_ptr<PtzCamera>(std::move(*camera));
}

// Constructs a real driver with the password and connects it.
template <typename Driver, typename Make>
Result<std::unique_ptr<PtzCamera>> OpenReal(const CameraUri& uri, const OpenCameraOptions& options, Make make) {
  auto password = LoadCameraPassword(options.credentials_file);
  if (!password.ok()) return password.error().WithContext("camera " + uri.ToString());
  std::unique_ptr<Driver> camera = make(*password);
  PS_RETURN_IF_ERROR(camera->Connect());
  return std::unique_ptr<PtzCamera>(std::move(camera));
}

}  // namespace

Status OpenCameraOptions::Check() const {
  PS_RETURN_IF_ERROR(vapix.Check());
  PS_RETURN_IF_ERROR(onvif.Check());
  return Status::Ok();
}

void UseCameraProfile(const CameraProfile& profile, OpenCameraOptions* options) {
  options->vapix.motion_start_timeout_s = MotionStartTimeout(profile, options->vapix.motion_start_timeout_s);
  options->onvif.motion_start_timeout_s = MotionStartTimeout(profile, options->onvif.motion_start_timeout_s);
}

Result<std::unique_ptr<PtzCamera>> OpenCamera(const Plant& plant, const std::string& uri,
                                              const OpenCameraOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  const std::string chosen = uri.empty() ? plant.camera.uri : uri;
  auto parsed = ParseCameraUri(chosen);
  if (!parsed.ok()) return parsed.error();
  const CameraUri& u = *parsed;
  switch (u.scheme) {
    case CameraUri::Scheme::kSim:
      return OpenSim(plant, options.seed, options.sim_start_time_s);
    case CameraUri::Scheme::kVapix:
      return OpenReal<VapixCamera>(u, options, [&](const std::string& password) {
        return std::make_unique<VapixCamera>(u.host, u.port, u.user, password, options.vapix);
      });
    case CameraUri::Scheme::kOnvif:
      return OpenReal<OnvifCamera>(u, options, [&](const std::string& password) {
        return std::make_unique<OnvifCamera>(u.host, u.port, u.path, u.user, password, options.onvif);
      });
  }
  return MakeError(ErrorCode::kInvalidArgument, "camera " + Redact(chosen) + ": unknown scheme");
}

Result<std::unique_ptr<PtzCamera>> OpenCamera(const Plant& plant, const std::string& uri,
                                              std::optional<unsigned> seed) {
  OpenCameraOptions options;
  options.seed = seed;
  return OpenCamera(plant, uri, options);
}

}  // namespace plantshadow
