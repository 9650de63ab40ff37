#pragma once
// Collision and visual geometry: primitives and triangle meshes loaded through assimp.
#include <memory>
#include <string>
#include <vector>

#include "regrasp/math.h"

namespace regrasp {

/// A triangle mesh in its own frame (already scaled).
struct Mesh {
  std::string path;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<int, 3>> triangles;
  Eigen::AlignedBox3d bounds() const;
};

/// One primitive or mesh shape; dimensions in metres.
struct Shape {
  enum class Type { Box, Cylinder, Sphere, Mesh };
  Type type = Type::Box;
  Vec3 size = Vec3::Zero();  // box: full extents
  double radius = 0.0;       // cylinder, sphere
  double length = 0.0;       // cylinder, along its z axis
  std::shared_ptr<const Mesh> mesh;
  /// Axis-aligned bounds in the shape's own frame.
  Eigen::AlignedBox3d localBounds() const;
};

/// A shape placed in the frame of its owner (link, obstacle or object), with a display colour.
struct Geometry {
  Shape shape;
  Pose origin = Pose::Identity();
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
  bool placeholder = false;  // visual mesh that could not be found: drawn as a marker
};

/// How far the farthest corner of `box` (in some shape's frame, placed by `origin`) lies from
/// the origin of the frame `origin` maps into: the reach of a shape from its owner's frame.
double farthestCorner(const Pose& origin, const Eigen::AlignedBox3d& box);

struct MeshLoadOptions {
  Vec3 scale = Vec3::Ones();
  std::size_t maxFileBytes = 256u << 20;  // refuse larger files rather than exhaust memory
  std::size_t maxTriangles = 2'000'000;
};

/// Loads a mesh file (STL, OBJ, DAE, ... through assimp), applying Collada unit scales.
/// Throws LoadError naming the file on a missing, unreadable, empty or non-finite mesh.
std::shared_ptr<const Mesh> loadMesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace regrasp
