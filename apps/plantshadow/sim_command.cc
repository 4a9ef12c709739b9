// `plantshadow sim frame --scenario NAME | --plant FILE --pan DEG --tilt DEG --zoom N
//  --out FRAME.png [--truth FILE.json] [--speed F]`: one frame of the virtual camera
// (camera/sim/sim_ptz_camera.h), after moving it there from (0, 0, 1) with all the
// mechanics' errors, and optionally the true pixel corners of every tag in it.
// Truth JSON: {"timestamp_s", "reported": {pan_deg, tilt_deg, zoom}, "tags": [{id,
// landmark, owner, corners: [[u, v] x 4] (libapriltag order), centre: [u, v],
// min_edge_px, distance_m, in_image, occluded, visible_fraction, fully_visible}]}.
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command.h"
#include "plantshadow/camera/sim/sim_ptz_camera.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"

namespace plantshadow::cli {
namespace {

struct SimFrameArgs {
  std::string scenario;
  std::string plant_file;
  double pan_deg = 0.0;
  double tilt_deg = -45.0;
  double zoom = 1.0;
  double speed = 1.0;
  std::string out;
  std::string truth;
};

nlohmann::json TruthJson(const Frame& frame, const std::vector<TagTruth>& truth) {
  nlohmann::json j;
  j["timestamp_s"] = frame.timestamp;
  j["reported"] = {{"pan_deg", RadToDeg(frame.position.pan)},
                   {"tilt_deg", RadToDeg(frame.position.tilt)},
                   {"zoom", frame.position.zoom}};
  nlohmann::json tags = nlohmann::json::array();
  for (const TagTruth& t : truth) {
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : t.corners) corners.push_back({c.x(), c.y()});
    tags.push_back({{"id", t.tag_id},
                    {"landmark", t.is_landmark},
                    {"owner", t.owner},
                    {"corners", corners},
                    {"centre", {t.centre.x(), t.centre.y()}},
                    {"min_edge_px", t.min_edge_px},
                    {"distance_m", t.distance_m},
                    {"in_image", t.in_image},
                    {"occluded", t.occluded},
                    {"visible_fraction", t.visible_fraction},
                    {"fully_visible", t.fully_visible}});
  }
  j["tags"] = tags;
  return j;
}

RunFn SetupSim(CLI::App& sub) {
  sub.require_subcommand(1);
  CLI::App* frame = sub.add_subcommand("frame", "Render one frame of the virtual camera (and its tag truth)");
  auto args = std::make_shared<SimFrameArgs>();
  frame->add_option("--scenario", args->scenario, "Built-in scenario (plantshadow scenario list)");
  frame->add_option("--plant", args->plant_file, "Plant file with a simulation section");
  frame->add_option("--pan", args->pan_deg, "Pan, degrees")->required();
  frame->add_option("--tilt", args->tilt_deg, "Tilt, degrees (0 horizon .. -90 down)")->required();
  frame->add_option("--zoom", args->zoom, "Zoom step 1..9999")->required();
  frame->add_option("--speed", args->speed, "Speed fraction (0, 1] of the move")->capture_default_str();
  frame->add_option("--out", args->out, "Output image (.png, .jpg, .pgm)")->required();
  frame->add_option("--truth", args->truth, "Write the true tag corners of the frame as JSON");
  return [args, frame]() -> int {
    if (!frame->parsed()) return 2;
    if (args->scenario.empty() == args->plant_file.empty()) {
      return Fail("sim frame: give exactly one of --scenario NAME or --plant FILE");
    }
    Result<Plant> plant = args->scenario.empty() ? LoadPlantFile(args->plant_file) : LoadScenario(args->scenario);
    if (!plant.ok()) return Fail(plant.error().ToString());
    Result<std::unique_ptr<SimPtzCamera>> camera = SimPtzCamera::Create(*plant);
    if (!camera.ok()) return Fail(camera.error().ToString());
    SimPtzCamera& cam = **camera;
    const Status moved =
        cam.MoveAbsolute({DegToRad(args->pan_deg), DegToRad(args->tilt_deg), args->zoom}, args->speed);
    if (!moved.ok()) return Fail(moved.error().ToString());
    const Status idle = cam.WaitUntilIdle(120.0);
    if (!idle.ok()) return Fail(idle.error().ToString());
    Result<Frame> grabbed = cam.GrabFrame();
    if (!grabbed.ok()) return Fail(grabbed.error().ToString());
    std::vector<unsigned char> encoded;
    const std::size_t dot = args->out.rfind('.');
    const std::string ext = dot == std::string::npos ? "" : args->out.substr(dot);
    try {
      if (ext.empty() || !cv::imencode(ext, grabbed->image, encoded)) {
        return Fail("sim frame: --out '" + args->out + "': cannot encode an image of that type (use .png, .jpg, .pgm)");
      }
    } catch (const cv::Exception&) {
      return Fail("sim frame: --out '" + args->out + "': unknown image type (use .png, .jpg, .pgm)");
    }
    const Status written = WriteFileAtomically(args->out, std::string(encoded.begin(), encoded.end()));
    if (!written.ok()) return Fail(written.error().ToString());
    const Result<std::vector<TagTruth>> truth = cam.TruthOf(*grabbed);
    if (!truth.ok()) return Fail(truth.error().ToString());
    int visible = 0;
    for (const TagTruth& t : *truth) visible += t.fully_visible ? 1 : 0;
    if (!args->truth.empty()) {
      const Status t = WriteFileAtomically(args->truth, TruthJson(*grabbed, *truth).dump(2) + "\n");
      if (!t.ok()) return Fail(t.error().ToString());
    }
    std::cout << "sim frame: " << args->out << " (" << grabbed->image.cols << "x" << grabbed->image.rows
              << ", camera time " << grabbed->timestamp << " s), " << truth->size() << " tags in view, " << visible
              << " fully visible\n";
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(sim, "sim", "The virtual camera: render frames and their tag truth", SetupSim);

}  // namespace plantshadow::cli
