// The plant model: what a plant engineer writes in plant.yaml (docs/plant-file.md)
// and what every later stage reads. Plain values; SI units (metres, radians).
//
// Tag frame T (landmarks and measure marks alike): origin at the tag's centre,
// +x to the right and +y up of the printed tag as one reads it, +z out of the
// printed face toward the reader. A measure mark lying face-up on a facility
// has +z along the plant's +z, and its yaw is the angle of its +x axis.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/plant/floor.h"

namespace plantshadow {

// Which edge of the printed tag `size` measures.
enum class TagSizeEdge {
  kOuter,   // the whole printed square (tagStandard52h13: 10 cells)
  kBorder,  // the detected black border quad (tagStandard52h13: 6 cells)
};

struct MarkerSpec {
  std::string family = "tagStandard52h13";
  double size = 0.1;  // metres, along `edge`
  TagSizeEdge edge = TagSizeEdge::kOuter;
  // σ of one tag's print scale about the batch's (relative; 0.0005 = 0.05 %). The
  // batch's own scale error is calibrated in each capture from the landmarks.
  double print_scale_sigma = 0.0005;
  // The detected quad's edge length in metres (the geometry needs this one).
  double QuadEdge() const;
};

// A tag fixed at surveyed plant coordinates.
struct Landmark {
  std::string id;  // a name the engineer gave it, e.g. "L1 column C3"
  int tag_id = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // surveyed tag centre, plant frame
  double survey_sigma = 0.005;                          // metres, per axis
  // The tag's orientation in the plant (plant_from_tag rotation). Resection
  // uses only the position; the virtual camera renders with the orientation.
  Eigen::Matrix3d plant_from_tag_rotation = Eigen::Matrix3d::Identity();
};

struct Shape {
  enum class Kind { kBox, kModel };
  Kind kind = Kind::kBox;
  // Box: edge lengths along the facility's x, y, z, and the facility-frame
  // position of the box's centre of its bottom face.
  Eigen::Vector3d size = Eigen::Vector3d(1.0, 1.0, 1.0);
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  // Model file (resolved relative to the plant file), its unit in metres and up axis.
  std::string model_path;
  double units = 1.0;
  std::string up_axis = "z";
};

// An AMR station, relative to its facility.
struct Station {
  std::string id;
  std::string kind = "source";  // source | target | both
  PlanarPose facility_from_station;
};

struct Facility {
  std::string id;    // unique, stable across captures
  std::string name;  // for people
  std::string kind;  // table, conveyor, shelf, press, ...
  int tag_id = -1;
  // The measure mark's mounting pose on the facility (the paper's F_xi_M).
  PlanarPose facility_from_marker;
  Shape shape;
  std::vector<Station> stations;
  // The planned (or last known) pose, used to aim and as a prior; optional.
  std::optional<PlanarPose> expected_plant_from_facility;
  // The planned height of the facility's base above the floor (a plinth, a pallet), metres.
  double base_height = 0.0;
  // How well the mark sits where `marker` says: σ per axis (x, y, z) and of its yaw.
  double mounting_sigma_position = 0.002;      // metres
  double mounting_sigma_yaw = 0.0034906585;    // radians (0.2 deg)
  bool mounting_sigma_given = false;           // the file states it (written back only then)
};

// The building: a rectangular hall [0, length] x [0, width] x [0, height] plus columns.
struct Column {
  std::string id;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d(0.4, 0.4);
};

struct Hall {
  double length = 20.0;  // along x
  double width = 15.0;   // along y
  double height = 8.0;   // along z
  std::vector<Column> columns;
};

// The AMRs that serve the stations (plant file `amr:`): a rectangular
// footprint, length along the vehicle's heading (x), width across it (y),
// and the gap it must keep to anything (docs/plant-file.md).
struct AmrSpec {
  double width = 0.6;           // m
  double length = 0.9;          // m
  double safety_margin = 0.1;   // m
  double HalfWidth() const { return 0.5 * width; }
  // The clearance a station or route needs: half the width plus the margin.
  double RequiredClearance() const { return HalfWidth() + safety_margin; }
};

struct CameraSpec {
  // Empty for the one camera of a `camera:` section; the id of a `cameras:` entry
  // (plant/cameras.h): what observations and reports name the camera by.
  std::string id;
  std::string uri = "sim:";  // sim: | vapix://user@host[:port] | onvif://user@host[:port][/path]
  std::string profile;       // camera profile YAML (axis and zoom calibration); empty = defaults
  // Approximate mounting, to aim the first scan (optional).
  std::optional<Eigen::Vector3d> approximate_position;
};

// The virtual camera's truth and error model: only in simulated plants.
struct MechanicsModel {
  // The paper's measured figures (section 4.1).
  double pan_backlash_deg = 0.04;
  double tilt_backlash_deg = 0.02;
  double repeatability_at_full_speed_deg = 0.11;  // range (max - min) at 100 % speed
  double repeatability_at_min_speed_deg = 0.02;   // range at 1 % speed
  double tilt_error_slope = 0.0132;               // Eq. 23: real = set + a*set + b
  double tilt_error_offset_deg = 1.241;
  double tilt_axis_offset_deg = 0.06;  // pan axis vs optical axis at tilt -90
  double pan_offset_deg = 0.0;
  double readout_resolution_deg = 0.01;
  // Motion.
  double min_speed_deg_s = 1.8;
  double max_speed_deg_s = 150.0;
  double acceleration_deg_s2 = 300.0;
  double settle_time_s = 0.15;
  double zoom_travel_time_s = 2.5;  // full range wide <-> tele
  double command_latency_s = 0.05;
  double frame_rate_hz = 25.0;
  double stream_latency_s = 0.12;
  // The camera reports rest this long before its axes have stopped and settled,
  // so the first frame after a move may be exposed while the head still moves
  // (slowly: the end of the deceleration, or a slow move's cruise) and is smeared
  // (ImagingModel::exposure_time_s). 0: the paper's camera, which does not.
  double rest_report_lead_s = 0.0;
};

struct ImagingModel {
  int width = 1920;
  int height = 1080;
  double hfov_wide_deg = 59.2;  // Axis M5525-E datasheet (see camera/sim docs)
  double hfov_tele_deg = 6.0;
  double defocus_blur_px = 0.6;  // Gaussian sigma
  double noise_sigma = 2.0;      // grey levels (0..255)
  double exposure_variation = 0.08;
  int jpeg_quality = 85;
  // The camera response of the frames (vision/camera_response.h): "linear",
  // "srgb" or "gamma <g>". The scene's light is linear; blur mixes it before
  // the response encodes it, as in a real camera.
  std::string response = "srgb";
  double exposure = 1.0;   // gain on the scene's light; above about 1.15 the white paper clips (over-exposure)
  double contrast = 1.0;   // lighting contrast: light' = c light + (1 - c) half scale (veiling glare, haze)
  double exposure_time_s = 0.01;  // shutter: how far a frame exposed while the head moves is smeared
  // After a move that changes the zoom the camera reports rest only this much
  // later (its autofocus; no published figure for the M5525-E: a sensitivity).
  double autofocus_time_s = 0.0;
};

// How the tags were really printed: the batch's scale error and each tag's own.
struct PrintScaleTruth {
  double batch = 0.0;          // relative, e.g. 0.003 = +0.3 %
  double per_tag_sigma = 0.0;  // relative σ of each tag about the batch
  bool Any() const { return batch != 0.0 || per_tag_sigma != 0.0; }
};

struct SimulationSpec {
  unsigned seed = 1;
  // The real hall (plant/hall_truth.h): the floor under the facilities (a
  // facility's true z is its stated z, its base above the floor, plus the floor's
  // height at its origin), marks not quite level, tags not printed to scale.
  FloorTruthSpec floor;
  std::map<std::string, Eigen::Vector2d> marker_tilt;  // (roll, pitch) of a facility's mark, radians
  PrintScaleTruth print_scale;
  Rigid3d plant_from_camera;                                   // the true camera pose
  // A plant with a `cameras:` list: the true pose of every camera, by id
  // (`simulation.cameras`); plant_from_camera is then the first camera's.
  std::map<std::string, Rigid3d> plant_from_camera_by_id;
  std::map<std::string, PlanarPose> plant_from_facility;       // true pose per facility id
  std::map<std::string, Eigen::Vector3d> landmark_true_position;  // if it differs from the survey (bumped)
  MechanicsModel mechanics;
  ImagingModel imaging;
};

struct Plant {
  std::string name;
  std::string hall_name;
  std::string source_path;  // the file it was loaded from, for messages
  Hall hall;
  CameraSpec camera;            // the one camera; with a `cameras:` list the first of them
  std::vector<CameraSpec> cameras;  // the `cameras:` list (plant/cameras.h); empty: one camera, `camera:`
  MarkerSpec markers;
  std::vector<Landmark> landmarks;
  std::vector<Facility> facilities;
  AmrSpec amr;              // the defaults above when the file has no `amr:`
  bool amr_given = false;   // the file has an `amr:` section (written back only then)
  FloorKnowledge floor;     // what the user knows about the floor (`floor:`; default DIN 18202 row 3)
  bool floor_given = false;  // the file has a `floor:` section (written back only then)
  std::optional<SimulationSpec> simulation;

  const Facility* FindFacility(const std::string& id) const;
  const Landmark* FindLandmarkByTag(int tag_id) const;
  const Facility* FindFacilityByTag(int tag_id) const;
};

}  // namespace plantshadow
