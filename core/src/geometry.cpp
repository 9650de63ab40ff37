#include "regrasp/geometry.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "regrasp/error.h"

namespace regrasp {

Eigen::AlignedBox3d Mesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v.cast<double>());
  return b;
}

double farthestCorner(const Pose& origin, const Eigen::AlignedBox3d& box) {
  double r = 0.0;
  for (int c = 0; c < 8; ++c) r = std::max(r, (origin * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).norm());
  return r;
}

Eigen::AlignedBox3d Shape::localBounds() const {
  switch (type) {
    case Type::Box: return {-0.5 * size, 0.5 * size};
    case Type::Cylinder: return {Vec3(-radius, -radius, -0.5 * length), Vec3(radius, radius, 0.5 * length)};
    case Type::Sphere: return {Vec3::Constant(-radius), Vec3::Constant(radius)};
    case Type::Mesh: return mesh ? mesh->bounds() : Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Zero());
  }
  return {};
}

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Mesh& out,
             const MeshLoadOptions& options, const std::string& path) {
  aiMatrix4x4 t = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = t * mesh->mVertices[v];
      Eigen::Vector3f q(static_cast<float>(p.x * options.scale.x()), static_cast<float>(p.y * options.scale.y()),
                        static_cast<float>(p.z * options.scale.z()));
      if (!q.allFinite()) throw LoadError(path, 0, "mesh has a non-finite vertex (NaN or infinity)");
      out.vertices.push_back(q);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out.triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                               offset + static_cast<int>(face.mIndices[1]),
                               offset + static_cast<int>(face.mIndices[2])});
      if (out.triangles.size() > options.maxTriangles)
        throw LoadError(path, 0, "mesh has more than " + std::to_string(options.maxTriangles) + " triangles");
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], t, out, options, path);
}

}  // namespace

std::shared_ptr<const Mesh> loadMesh(const std::string& path, const MeshLoadOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw LoadError(path, 0, "mesh file not found");
  if (!S_ISREG(st.st_mode)) throw LoadError(path, 0, "mesh path is not a regular file");
  if (static_cast<std::size_t>(st.st_size) > options.maxFileBytes)
    throw LoadError(path, 0, "mesh file is " + std::to_string(st.st_size >> 20) + " MiB, above the " +
                                 std::to_string(options.maxFileBytes >> 20) + " MiB limit");
  if (!options.scale.allFinite()) throw LoadError(path, 0, "mesh scale is not finite");
  Assimp::Importer importer;
  // Collada files carry a <unit meter=...>, which assimp applies to the root transform; but it
  // also rotates Z_UP files into Y_UP, which ROS models do not expect, so keep the file's axes.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) throw LoadError(path, 0, std::string("cannot read mesh: ") + importer.GetErrorString());
  auto mesh = std::make_shared<Mesh>();
  mesh->path = path;
  collect(scene, scene->mRootNode, aiMatrix4x4(), *mesh, options, path);
  if (mesh->triangles.empty()) throw LoadError(path, 0, "mesh has no triangles");
  return mesh;
}

}  // namespace regrasp
