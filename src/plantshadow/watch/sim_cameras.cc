#include "plantshadow/watch/sim_cameras.h"

#include <cmath>
#include <sstream>

#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/units.h"

namespace plantshadow {

Result<SimMove> ParseSimMove(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "--sim-move \"" + text + "\": " + why + " (expected ID:DX:DY:DYAW_DEG[@PASS], metres and degrees)");
  };
  std::string body = text;
  SimMove move;
  if (const auto at = body.find('@'); at != std::string::npos) {
    try {
      size_t used = 0;
      move.after_pass = std::stoi(body.substr(at + 1), &used);
      if (used != body.size() - at - 1 || move.after_pass < 0) return bad("PASS must be an integer >= 0");
    } catch (const std::exception&) {
      return bad("PASS must be an integer >= 0");
    }
    body = body.substr(0, at);
  }
  std::vector<std::string> parts;
  std::stringstream ss(body);
  for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
  if (parts.size() != 4 || parts[0].empty()) return bad("four fields needed");
  move.facility = parts[0];
  double values[3];
  for (int i = 0; i < 3; ++i) {
    try {
      size_t used = 0;
      values[i] = std::stod(parts[static_cast<size_t>(i) + 1], &used);
      if (used != parts[static_cast<size_t>(i) + 1].size() || !std::isfinite(values[i])) return bad("not a number");
    } catch (const std::exception&) {
      return bad("not a number: \"" + parts[static_cast<size_t>(i) + 1] + "\"");
    }
  }
  move.dx = values[0];
  move.dy = values[1];
  move.dyaw = DegToRad(values[2]);
  return move;
}

Result<CameraFactory> SimCameraFactory(const Plant& plant, unsigned seed, std::vector<SimMove> moves) {
  if (!plant.simulation)
    return MakeError(ErrorCode::kInvalidArgument,
                     plant.source_path + ": the virtual camera needs a simulation section in the plant file");
  for (const SimMove& m : moves)
    if (!plant.simulation->plant_from_facility.count(m.facility))
      return MakeError(ErrorCode::kNotFound, "--sim-move: facility \"" + m.facility +
                                                 "\" has no true pose in the simulation section of " +
                                                 plant.source_path);
  return CameraFactory([plant, seed, moves](int pass, double start_time_s) -> Result<std::unique_ptr<PtzCamera>> {
    Plant simulated = plant;
    simulated.simulation->seed = seed + static_cast<unsigned>(pass);
    for (const SimMove& m : moves) {
      if (pass <= m.after_pass) continue;
      PlanarPose& p = simulated.simulation->plant_from_facility[m.facility];
      p.position.x() += m.dx;
      p.position.y() += m.dy;
      p.yaw = WrapAngle(p.yaw + m.dyaw);
    }
    SimCameraOptions options;
    options.start_time_s = start_time_s;
    auto camera = SimPtzCamera::Create(simulated, options);
    if (!camera.ok()) return camera.error();
    return std::unique_ptr<PtzCamera>(std::move(*camera));
  });
}

}  // namespace plantshadow
