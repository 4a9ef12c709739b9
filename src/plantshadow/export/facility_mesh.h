// FacilityMesh: a facility's geometry as a triangle mesh in its own frame F
// (metres, z up, floor at z = 0 when the facility stands on it).
//
// Contract:
//   Box shape:   the axis-aligned box of size (sx, sy, sz) whose bottom face is
//                centred at `origin`: x_in_facility in origin + [-sx/2, sx/2] x
//                [-sy/2, sy/2] x [0, sz]; 12 triangles, outward normals (CCW seen
//                from outside).
//   Model shape: the file is read with Assimp (STL, OBJ, PLY, glTF/GLB, COLLADA,
//                3MF, ... everything Assimp reads), node transforms applied,
//                triangulated; then x_in_facility = units * U * x_in_file, where
//                U turns the file's `up_axis` onto +z:
//                  up_axis z: U = I;
//                  up_axis y: U = Rx(+90 deg), (x, y, z) -> (x, -z, y)  (glTF/OBJ habit);
//                  up_axis x: U = Ry(-90 deg), (x, y, z) -> (-z, y, x).
//                The model's origin is the facility's origin F.
// Errors (each names the facility id and the file):
//   kIo        the file is missing or Assimp cannot read it;
//   kParse     the file holds no triangles (an empty mesh);
//   kInvalidArgument  the bounding box is larger than the hall along some axis
//                (most often a model in millimetres with units 1), a non-finite
//                vertex, an unknown up_axis.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;              // metres, facility frame
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside

  Eigen::Vector3d Min() const;  // precondition: not empty
  Eigen::Vector3d Max() const;
};

TriangleMesh BoxMesh(const Eigen::Vector3d& size, const Eigen::Vector3d& bottom_centre);

// Reads a model file with Assimp, applies `units` and `up_axis` (see above).
// `what` names the owner in messages ("facility T1").
Result<TriangleMesh> LoadModelMesh(const std::filesystem::path& file, double units, const std::string& up_axis,
                                   const std::string& what);

// The path of a facility's model file: absolute as given, else relative to
// `model_dir` (the plant file's folder).
std::filesystem::path ResolveModelPath(const Shape& shape, const std::filesystem::path& model_dir);

// Meshes of a plant's facilities, each distinct shape loaded once.
class FacilityMeshes {
 public:
  // Loads every facility's shape; the first failure is returned.
  static Result<FacilityMeshes> Load(const Plant& plant, const std::filesystem::path& model_dir);

  // The mesh of facility `id`; precondition: the facility was in the plant.
  const TriangleMesh& Of(const std::string& facility_id) const;
  // A key shared by facilities with the same shape (for instancing): "box:..." or the file.
  const std::string& ShapeKey(const std::string& facility_id) const;

 private:
  std::map<std::string, std::shared_ptr<const TriangleMesh>> by_shape_;
  std::map<std::string, std::string> shape_of_facility_;
};

}  // namespace plantshadow
