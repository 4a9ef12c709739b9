#include "plantshadow/camera/sim/scene.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include "plantshadow/geometry/line_box.h"
#include "plantshadow/plant/hall_truth.h"
#include "plantshadow/vision/tag_family.h"
#include "plantshadow/vision/tag_geometry.h"
#include "plantshadow/vision/tag_image.h"

namespace plantshadow {

namespace {

// A stable grey level in [lo, hi] from a string (FNV-1a).
float GreyFromName(const std::string& name, float lo, float hi) {
  std::uint32_t h = 2166136261u;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return lo + (hi - lo) * static_cast<float>(h % 1024u) / 1023.0f;
}

bool InsideHall(const Hall& hall, const Eigen::Vector3d& x) {
  return x.x() > 0.0 && x.x() < hall.length && x.y() > 0.0 && x.y() < hall.width && x.z() > 0.0 &&
         x.z() < hall.height;
}

}  // namespace

std::array<Eigen::Vector3d, 4> SceneTag::QuadCornersInTag() const {
  return plantshadow::QuadCornersInTag(quad_edge);  // vision/tag_geometry.h: the detector's order
}

double IntersectBox(const SceneBox& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    double t_min) {
  const Eigen::Matrix3d r_t = box.plant_from_box.RotationMatrix().transpose();
  const Eigen::Vector3d o = r_t * (origin - box.plant_from_box.translation);
  const Eigen::Vector3d d = r_t * direction;
  double t0 = 0.0;
  double t1 = 0.0;
  if (!LineBoxInterval(o, d, -box.half_size, box.half_size, &t0, &t1))
    return std::numeric_limits<double>::infinity();
  if (t0 >= t_min) return t0;
  if (t1 >= t_min) return t1;
  return std::numeric_limits<double>::infinity();
}

namespace {

// Adds tags to a scene: one bitmap per tag id, the geometry of the family's layout.
class SceneTagMaker {
 public:
  SceneTagMaker(const std::string& where, const TagFamily& family, double quad_edge, Scene& scene)
      : where_(where), family_(family), quad_edge_(quad_edge), scene_(scene) {}

  // `scale`: the printed size over the nominal (HallTruth::TagScale).
  Status Add(int tag_id, bool is_landmark, const std::string& owner, const Rigid3d& plant_from_tag, double scale) {
    const TagFamilyLayout& layout = family_.layout();
    if (tag_id < 0 || tag_id >= layout.num_codes) {
      return MakeError(ErrorCode::kInvalidArgument, where_ + ": " + (is_landmark ? "landmark '" : "facility '") +
                                                        owner + "': tag_id " + std::to_string(tag_id) +
                                                        " is outside " + layout.name + " (0.." +
                                                        std::to_string(layout.num_codes - 1) + ")");
    }
    auto it = bitmaps_.find(tag_id);
    if (it == bitmaps_.end()) {
      Result<cv::Mat> image = RenderTagImage(family_, tag_id);
      if (!image.ok()) return image.error();
      it = bitmaps_.emplace(tag_id, *image).first;
    }
    SceneTag tag;
    tag.tag_id = tag_id;
    tag.is_landmark = is_landmark;
    tag.owner = owner;
    tag.plant_from_tag = plant_from_tag;
    tag.quad_edge = quad_edge_ * scale;
    tag.total_width = layout.total_width;
    tag.width_at_border = layout.width_at_border;
    tag.cell = tag.quad_edge / layout.width_at_border;
    tag.outer_edge = tag.cell * layout.total_width;
    tag.bitmap = it->second;
    scene_.tags.push_back(std::move(tag));
    return Status::Ok();
  }

 private:
  const std::string& where_;
  const TagFamily& family_;
  double quad_edge_;
  Scene& scene_;
  std::map<int, cv::Mat> bitmaps_;
};

// Facilities: a box each (at its true pose, on the true floor) and its tag.
Status AddSceneFacilities(const Plant& plant, const HallTruth& truth, const std::string& where, SceneTagMaker& tags,
                          Scene& scene) {
  for (const Facility& f : plant.facilities) {
    const std::optional<PlanarPose> pose = truth.PlantFromFacility(f.id);
    if (!pose) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": simulation.plant_from_facility has no true pose for facility '" + f.id + "'");
    }
    const PlanarPose& plant_from_facility = *pose;
    if (!(f.shape.size.array() > 0.0).all()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": facility '" + f.id + "': shape size must be > 0 metres on every axis");
    }
    if (f.shape.kind == Shape::Kind::kModel) {
      scene.notes.push_back("facility '" + f.id + "': model '" + f.shape.model_path +
                            "' rendered as a box of its bounding size");
    }
    SceneBox box;
    box.owner = f.id;
    box.half_size = 0.5 * f.shape.size;
    const Rigid3d plant_from_f = plant_from_facility.ToRigid();
    const Eigen::Vector3d centre_in_f = f.shape.origin + Eigen::Vector3d(0.0, 0.0, 0.5 * f.shape.size.z());
    box.plant_from_box = Rigid3d(plant_from_f.rotation, plant_from_f * centre_in_f);
    box.albedo = GreyFromName(f.id, 70.0f, 170.0f);
    scene.boxes.push_back(box);
    if (f.tag_id >= 0)
      PS_RETURN_IF_ERROR(tags.Add(f.tag_id, false, f.id, truth.PlantFromMarker(f), truth.TagScale(f.tag_id)));
  }
  return Status::Ok();
}

// Hall columns: floor-to-ceiling boxes.
Status AddSceneColumns(const Plant& plant, const std::string& where, Scene& scene) {
  for (const Column& c : plant.hall.columns) {
    if (!(c.size.array() > 0.0).all()) {
      return MakeError(ErrorCode::kInvalidArgument, where + ": column '" + c.id + "': size must be > 0 metres");
    }
    SceneBox box;
    box.owner = c.id;
    box.half_size = Eigen::Vector3d(0.5 * c.size.x(), 0.5 * c.size.y(), 0.5 * plant.hall.height);
    box.plant_from_box = Rigid3d(Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d(c.centre.x(), c.centre.y(), 0.5 * plant.hall.height));
    box.albedo = 185.0f;
    scene.boxes.push_back(box);
  }
  return Status::Ok();
}

// Landmarks at their true positions (the simulation may have bumped them).
Status AddSceneLandmarks(const Plant& plant, const HallTruth& truth, const std::string& where, SceneTagMaker& tags) {
  const SimulationSpec& sim = *plant.simulation;
  for (const Landmark& l : plant.landmarks) {
    const auto bumped = sim.landmark_true_position.find(l.id);
    const Eigen::Vector3d position = bumped != sim.landmark_true_position.end() ? bumped->second : l.position;
    const Eigen::Matrix3d r = l.plant_from_tag_rotation;
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0.0)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       where + ": landmark '" + l.id + "': plant_from_tag_rotation is not a rotation matrix");
    }
    PS_RETURN_IF_ERROR(tags.Add(l.tag_id, true, l.id, Rigid3d(r, position), truth.TagScale(l.tag_id)));
  }
  return Status::Ok();
}

}  // namespace

Result<Scene> BuildScene(const Plant& plant) {
  const std::string where = plant.source_path.empty() ? plant.name : plant.source_path;
  if (!plant.simulation) {
    return MakeError(ErrorCode::kInvalidArgument,
                     where + ": the virtual camera needs a 'simulation' section (true camera and facility poses)");
  }
  const SimulationSpec& sim = *plant.simulation;
  Scene scene;
  scene.hall = plant.hall;
  scene.plant_from_camera = sim.plant_from_camera;
  if (!(plant.hall.length > 0.0 && plant.hall.width > 0.0 && plant.hall.height > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, where + ": hall length, width and height must be > 0 metres");
  }
  if (!InsideHall(plant.hall, sim.plant_from_camera.translation)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     where + ": simulation.camera: the true camera position must lie inside the hall");
  }
  Result<TagFamily> family = TagFamily::Create(plant.markers.family);
  if (!family.ok()) return family.error().WithContext(where + ": markers.family");
  const double quad_edge = plant.markers.QuadEdge();
  if (!(quad_edge > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, where + ": markers.size must be > 0 metres");
  }
  SceneTagMaker tags(where, *family, quad_edge, scene);
  const HallTruth truth(plant);
  PS_RETURN_IF_ERROR(AddSceneFacilities(plant, truth, where, tags, scene));
  PS_RETURN_IF_ERROR(AddSceneColumns(plant, where, scene));
  PS_RETURN_IF_ERROR(AddSceneLandmarks(plant, truth, where, tags));
  return scene;
}

}  // namespace plantshadow
