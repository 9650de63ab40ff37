#include "regrasp/collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <set>

namespace regrasp {

namespace {

enum BodyKind { kLink = 0, kObstacle = 1, kObject = 2 };

std::shared_ptr<fcl::CollisionGeometry<double>> makeGeometry(const Shape& s) {
  switch (s.type) {
    case Shape::Type::Box: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case Shape::Type::Cylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case Shape::Type::Sphere: return std::make_shared<fcl::Sphered>(s.radius);
    case Shape::Type::Mesh: {
      // OBBRSS: AABB and RSS trees are rebuilt on every mesh-mesh call in FCL 0.7 (design.md §5).
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> pts;
      pts.reserve(s.mesh->vertices.size());
      for (const auto& v : s.mesh->vertices) pts.emplace_back(v.cast<double>());
      std::vector<fcl::Triangle> tris;
      tris.reserve(s.mesh->triangles.size());
      for (const auto& t : s.mesh->triangles)
        tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
      bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(pts.size()));
      bvh->addSubModel(pts, tris);
      bvh->endModel();
      return bvh;
    }
  }
  return nullptr;
}

// Cost rank of a pair for ordering: primitives are cheap, mesh-mesh is the most expensive.
int cost(const Shape& s) { return s.type == Shape::Type::Mesh ? 2 : 1; }

Eigen::AlignedBox3d worldBox(const Pose& t, const Eigen::AlignedBox3d& local) {
  // |R| * half-extent gives the AABB of the transformed box without visiting corners.
  const Vec3 c = t * local.center();
  const Vec3 h = t.linear().cwiseAbs() * (0.5 * local.sizes());
  return {c - h, c + h};
}

}  // namespace

CollisionWorld::CollisionWorld(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
  const Scene& s = *scene_;
  const RobotModel& m = s.robot;
  linkHasBodies.assign(m.links().size(), false);
  std::vector<const Shape*> linkShapes;
  for (std::size_t li = 0; li < m.links().size(); ++li) {
    for (const auto& g : m.links()[li].collision) {
      linkBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), static_cast<int>(li)});
      linkShapes.push_back(&g.shape);
      gripperBody.push_back(std::find(s.gripperLinks.begin(), s.gripperLinks.end(), static_cast<int>(li)) !=
                            s.gripperLinks.end());
      linkHasBodies[li] = true;
    }
  }
  for (std::size_t oi = 0; oi < s.obstacles.size(); ++oi) {
    for (const auto& g : s.obstacles[oi].geometries) {
      obstacleBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), static_cast<int>(oi)});
      obstaclePoses.push_back(s.obstacles[oi].pose * g.origin);
      obstacleWorldBounds.push_back(worldBox(obstaclePoses.back(), g.shape.localBounds()));
    }
  }
  for (const auto& g : s.object.geometries)
    objectBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), -1});

  // Self pairs: skip adjacent links, declared pairs, and links rigidly fixed to one another
  // (moved by exactly the same variables: their relative pose never changes).
  std::set<std::pair<int, int>> disabled(s.disabledPairs.begin(), s.disabledPairs.end());
  auto rigid = [&](int a, int b) {
    for (int v = 0; v < m.dof(); ++v)
      if (m.linkMovesWith(a, v) != m.linkMovesWith(b, v)) return false;
    return true;
  };
  std::vector<std::tuple<int, int, int>> pairs;
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    for (std::size_t j = i + 1; j < linkBodies.size(); ++j) {
      int a = linkBodies[i].owner, b = linkBodies[j].owner;
      if (a == b || m.adjacent(a, b) || rigid(a, b)) continue;
      if (disabled.count({std::min(a, b), std::max(a, b)})) continue;
      pairs.emplace_back(cost(*linkShapes[i]) + cost(*linkShapes[j]), static_cast<int>(i), static_cast<int>(j));
    }
  }
  std::stable_sort(pairs.begin(), pairs.end());
  for (const auto& [c, i, j] : pairs) selfPairs.emplace_back(i, j);

  // Links that no variable moves keep one pose: check them against the obstacles once, here.
  // A fixed base resting on the floor is common; such a contact is reported, not fatal.
  KinematicsData kin(m);
  forwardKinematics(m, s.robotBase, VectorX::Zero(m.dof()), kin);
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    const int link = linkBodies[i].owner;
    bool moves = false;
    for (int v = 0; v < m.dof() && !moves; ++v) moves = m.linkMovesWith(link, v);
    for (std::size_t o = 0; o < obstacleBodies.size(); ++o) {
      if (moves) {
        envPairs.emplace_back(static_cast<int>(i), static_cast<int>(o));
        continue;
      }
      fcl::CollisionObjectd a(linkBodies[i].geometry, kin.linkPoses[link] * linkBodies[i].origin);
      fcl::CollisionObjectd b(obstacleBodies[o].geometry, obstaclePoses[o]);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&a, &b, request, result);
      if (result.isCollision())
        warnings.push_back("fixed link '" + m.links()[link].name + "' touches obstacle '" +
                           s.obstacles[obstacleBodies[o].owner].name + "'; that pair is not checked");
    }
  }
}

CollisionWorld::~CollisionWorld() = default;

CollisionContext::CollisionContext(const CollisionWorld& world) : world_(world), kin_(world.scene().robot) {
  for (const auto& b : world.linkBodies) linkObjects_.push_back(std::make_unique<fcl::CollisionObjectd>(b.geometry));
  for (std::size_t i = 0; i < world.obstacleBodies.size(); ++i) {
    obstacleObjects_.push_back(std::make_unique<fcl::CollisionObjectd>(world.obstacleBodies[i].geometry));
    obstacleObjects_.back()->setTransform(world.obstaclePoses[i]);
  }
  for (const auto& b : world.objectBodies) objectObjects_.push_back(std::make_unique<fcl::CollisionObjectd>(b.geometry));
  linkWorldBounds_.resize(world.linkBodies.size());
  objectWorldBounds_.resize(world.objectBodies.size());
}

CollisionContext::~CollisionContext() = default;

void CollisionContext::updateRobot(const VectorX& q) {
  const Scene& s = world_.scene();
  forwardKinematics(s.robot, s.robotBase, q, kin_);
  for (std::size_t i = 0; i < world_.linkBodies.size(); ++i) {
    const auto& b = world_.linkBodies[i];
    const Pose t = kin_.linkPoses[b.owner] * b.origin;
    linkObjects_[i]->setTransform(t);
    linkWorldBounds_[i] = worldBox(t, b.bounds);
  }
}

bool CollisionContext::collide(int kindA, int a, int kindB, int b) {
  auto object = [&](int kind, int i) -> fcl::CollisionObjectd* {
    return kind == kLink ? linkObjects_[i].get() : kind == kObstacle ? obstacleObjects_[i].get() : objectObjects_[i].get();
  };
  ++counters.narrowPhase;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(object(kindA, a), object(kindB, b), request, result);
  if (!result.isCollision()) return false;
  const Scene& s = world_.scene();
  auto name = [&](int kind, int i) -> std::string {
    if (kind == kLink) return "link " + s.robot.links()[world_.linkBodies[i].owner].name;
    if (kind == kObstacle) return "obstacle " + s.obstacles[world_.obstacleBodies[i].owner].name;
    return "object " + s.object.name;
  };
  lastCollision_ = name(kindA, a) + " vs " + name(kindB, b);
  return true;
}

bool CollisionContext::robotPairsFree() {
  for (const auto& [i, o] : world_.envPairs)
    if (linkWorldBounds_[i].intersects(world_.obstacleWorldBounds[o]) && collide(kLink, i, kObstacle, o)) return false;
  for (const auto& [i, j] : world_.selfPairs)
    if (linkWorldBounds_[i].intersects(linkWorldBounds_[j]) && collide(kLink, i, kLink, j)) return false;
  return true;
}

bool CollisionContext::objectPairsFree(const ObjectState& object) {
  if (object.kind == ObjectState::Kind::Absent) return true;
  const Pose objectWorld = object.kind == ObjectState::Kind::Placed
                               ? object.pose
                               : kin_.linkPoses[world_.scene().endEffector] * world_.scene().tool * object.pose;
  for (std::size_t k = 0; k < objectObjects_.size(); ++k) {
    const Pose t = objectWorld * world_.objectBodies[k].origin;
    objectObjects_[k]->setTransform(t);
    objectWorldBounds_[k] = worldBox(t, world_.objectBodies[k].bounds);
  }
  const bool grasped = object.kind == ObjectState::Kind::Grasped;
  for (std::size_t k = 0; k < objectObjects_.size(); ++k) {
    const int kk = static_cast<int>(k);
    for (std::size_t o = 0; o < obstacleObjects_.size(); ++o)
      if (objectWorldBounds_[k].intersects(world_.obstacleWorldBounds[o]) && collide(kObject, kk, kObstacle, static_cast<int>(o)))
        return false;
    for (std::size_t i = 0; i < linkObjects_.size(); ++i) {
      if (grasped && world_.gripperBody[i]) continue;  // the fingers hold the object
      if (objectWorldBounds_[k].intersects(linkWorldBounds_[i]) && collide(kObject, kk, kLink, static_cast<int>(i)))
        return false;
    }
  }
  return true;
}

bool CollisionContext::valid(const VectorX& q, const ObjectState& object) {
  ++counters.checks;
  updateRobot(q);
  return robotPairsFree() && objectPairsFree(object);
}

bool CollisionContext::robotValid(const VectorX& q) {
  ++counters.checks;
  updateRobot(q);
  return robotPairsFree();
}

bool CollisionContext::objectValid(const VectorX& q, const ObjectState& object) {
  ++counters.checks;
  updateRobot(q);
  return objectPairsFree(object);
}

}  // namespace regrasp
