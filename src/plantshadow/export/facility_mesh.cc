#include "plantshadow/export/facility_mesh.h"

#include <cmath>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace plantshadow {

Eigen::Vector3d TriangleMesh::Min() const {
  PS_CHECK(!vertices.empty(), "Min() of an empty mesh");
  Eigen::Vector3d m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3d TriangleMesh::Max() const {
  PS_CHECK(!vertices.empty(), "Max() of an empty mesh");
  Eigen::Vector3d m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

TriangleMesh BoxMesh(const Eigen::Vector3d& size, const Eigen::Vector3d& bottom_centre) {
  TriangleMesh mesh;
  const Eigen::Vector3d lo = bottom_centre - Eigen::Vector3d(size.x() / 2, size.y() / 2, 0.0);
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(lo + Eigen::Vector3d((i & 1) ? size.x() : 0.0, (i & 2) ? size.y() : 0.0,
                                                 (i & 4) ? size.z() : 0.0));
  }
  // Faces as quads (a, b, c, d) counter-clockwise seen from outside.
  const std::uint32_t quads[6][4] = {
      {0, 2, 3, 1},  // bottom (-z)
      {4, 5, 7, 6},  // top (+z)
      {0, 1, 5, 4},  // -y
      {2, 6, 7, 3},  // +y
      {0, 4, 6, 2},  // -x
      {1, 3, 7, 5},  // +x
  };
  for (const auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

namespace {

Result<Eigen::Matrix3d> UpAxisRotation(const std::string& up_axis, const std::string& what) {
  Eigen::Matrix3d u = Eigen::Matrix3d::Identity();
  if (up_axis == "z") return u;
  if (up_axis == "y") {
    u << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    return u;
  }
  if (up_axis == "x") {
    u << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    return u;
  }
  return MakeError(ErrorCode::kInvalidArgument, what + ": up_axis: expected x, y or z, got '" + up_axis + "'");
}

void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriangleMesh* mesh) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& in = *scene.mMeshes[node.mMeshes[m]];
    if (!(in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const aiVector3D p = transform * in.mVertices[v];
      mesh->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by a mixed mesh
      mesh->triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) AppendNode(scene, *node.mChildren[c], transform, mesh);
}

}  // namespace

Result<TriangleMesh> LoadModelMesh(const std::filesystem::path& file, double units, const std::string& up_axis,
                                   const std::string& what) {
  const std::string where = what + ", model file " + file.string();
  if (!(units > 0.0) || !std::isfinite(units)) {
    return MakeError(ErrorCode::kInvalidArgument, where + ": units: expected a positive number of metres per file unit");
  }
  auto up = UpAxisRotation(up_axis, where);
  if (!up.ok()) return up.error();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return MakeError(ErrorCode::kIo, where + ": the file does not exist or is not a regular file");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                              aiProcess_SortByPType);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mRootNode == nullptr) {
    return MakeError(ErrorCode::kIo, where + ": cannot be read as a 3D model: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.triangles.empty()) {
    return MakeError(ErrorCode::kParse, where + ": the model holds no triangles (an empty mesh)");
  }
  for (auto& v : mesh.vertices) {
    if (!v.allFinite()) return MakeError(ErrorCode::kInvalidArgument, where + ": a vertex is not finite");
    v = units * (*up * v);
  }
  return mesh;
}

std::filesystem::path ResolveModelPath(const Shape& shape, const std::filesystem::path& model_dir) {
  std::filesystem::path p(shape.model_path);
  if (p.is_absolute() || model_dir.empty()) return p;
  return model_dir / p;
}

namespace {

std::string BoxKey(const Shape& s) {
  std::ostringstream out;
  out.precision(17);
  out << "box:" << s.size.x() << ',' << s.size.y() << ',' << s.size.z() << '@' << s.origin.x() << ',' << s.origin.y()
      << ',' << s.origin.z();
  return out.str();
}

std::string ModelKey(const Shape& s, const std::filesystem::path& file) {
  std::ostringstream out;
  out.precision(17);
  out << "model:" << file.lexically_normal().string() << '|' << s.units << '|' << s.up_axis;
  return out.str();
}

}  // namespace

Result<FacilityMeshes> FacilityMeshes::Load(const Plant& plant, const std::filesystem::path& model_dir) {
  FacilityMeshes meshes;
  const Eigen::Vector3d hall(plant.hall.length, plant.hall.width, plant.hall.height);
  for (const Facility& f : plant.facilities) {
    const std::string what = "facility " + f.id;
    std::string key;
    if (f.shape.kind == Shape::Kind::kBox) {
      if (!(f.shape.size.array() > 0.0).all() || !f.shape.size.allFinite() || !f.shape.origin.allFinite()) {
        return MakeError(ErrorCode::kInvalidArgument, what + ": box size: expected three positive lengths");
      }
      key = BoxKey(f.shape);
      if (!meshes.by_shape_.count(key)) {
        meshes.by_shape_[key] = std::make_shared<const TriangleMesh>(BoxMesh(f.shape.size, f.shape.origin));
      }
    } else {
      const std::filesystem::path file = ResolveModelPath(f.shape, model_dir);
      key = ModelKey(f.shape, file);
      if (!meshes.by_shape_.count(key)) {
        auto mesh = LoadModelMesh(file, f.shape.units, f.shape.up_axis, what);
        if (!mesh.ok()) return mesh.error();
        meshes.by_shape_[key] = std::make_shared<const TriangleMesh>(std::move(mesh).value());
      }
    }
    const TriangleMesh& mesh = *meshes.by_shape_.at(key);
    const Eigen::Vector3d extent = mesh.Max() - mesh.Min();
    for (int a = 0; a < 3; ++a) {
      if (extent[a] > hall[a]) {
        std::ostringstream msg;
        msg << what << (f.shape.kind == Shape::Kind::kModel ? ", model file " + f.shape.model_path : ", box")
            << ": the bounding box is " << extent.x() << " x " << extent.y() << " x " << extent.z()
            << " m, larger than the hall (" << hall.x() << " x " << hall.y() << " x " << hall.z()
            << " m) along " << "xyz"[a] << ": expected the model's units (metres per file unit) to be right";
        return MakeError(ErrorCode::kInvalidArgument, msg.str());
      }
    }
    meshes.shape_of_facility_[f.id] = key;
  }
  return meshes;
}

const TriangleMesh& FacilityMeshes::Of(const std::string& facility_id) const {
  return *by_shape_.at(ShapeKey(facility_id));
}

const std::string& FacilityMeshes::ShapeKey(const std::string& facility_id) const {
  auto it = shape_of_facility_.find(facility_id);
  PS_CHECK(it != shape_of_facility_.end(), "FacilityMeshes: unknown facility " + facility_id);
  return it->second;
}

}  // namespace plantshadow
