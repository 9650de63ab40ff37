#include "regrasp/collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <set>
#include <stdexcept>

#include "regrasp/error.h"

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

// The convex hull of a point set (qhull; QJ joggles flat or degenerate input into a thin hull
// instead of failing). Null when there are too few points.
std::shared_ptr<fcl::CollisionGeometry<double>> convexHull(const std::vector<Vec3>& input) {
  if (input.size() < 4) return nullptr;
  std::vector<coordT> points;
  points.reserve(3 * input.size());
  for (const auto& v : input)
    for (int a = 0; a < 3; ++a) points.push_back(static_cast<coordT>(v[a]));
  qhT qhData;
  qhT* qh = &qhData;
  qh_zero(qh, nullptr);
  char options[] = "qhull QJ";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(input.size()), points.data(), False, options, nullptr, nullptr);
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  auto faces = std::make_shared<std::vector<int>>();
  int faceCount = 0;
  if (code == 0) {
    std::vector<int> remap(input.size(), -1);
    Vec3 centre = Vec3::Zero();
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      remap[static_cast<std::size_t>(id)] = static_cast<int>(vertices->size());
      vertices->push_back(input[static_cast<std::size_t>(id)]);
      centre += vertices->back();
    }
    centre /= static_cast<double>(std::max<std::size_t>(1, vertices->size()));
    facetT* facet;
    FORALLfacets {
      int ids[3], n = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) if (n < 3) ids[n++] = remap[static_cast<std::size_t>(qh_pointid(qh, vertex->point))];
      if (n != 3) continue;
      const fcl::Vector3d& a = (*vertices)[ids[0]];
      const fcl::Vector3d normal = ((*vertices)[ids[1]] - a).cross((*vertices)[ids[2]] - a);
      if (normal.dot(a - centre) < 0) std::swap(ids[1], ids[2]);  // faces face outwards
      faces->insert(faces->end(), {3, ids[0], ids[1], ids[2]});
      ++faceCount;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (code != 0 || faceCount < 4) return nullptr;
  return std::make_shared<fcl::Convexd>(vertices, faceCount, faces);
}

// Convex pieces of a mesh for robot.convex_hulls: its surface clipped to each cell of a grid over
// its bounds, one hull per non-empty cell. Every triangle lies in the union of the pieces, so no
// contact is missed; GJK on a hull costs microseconds where a mesh BVH traversal costs tens.
std::vector<std::pair<std::shared_ptr<fcl::CollisionGeometry<double>>, Eigen::AlignedBox3d>> convexPieces(
    const Mesh& mesh, const std::array<int, 3>& grid) {
  const Eigen::AlignedBox3d box = mesh.bounds();
  const Vec3 cell = box.sizes().cwiseQuotient(Vec3(grid[0], grid[1], grid[2]));
  std::vector<std::vector<Vec3>> cells(static_cast<std::size_t>(grid[0] * grid[1] * grid[2]));
  for (const auto& t : mesh.triangles) {
    const std::vector<Vec3> triangle{mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>(),
                                     mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>(),
                                     mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>()};
    for (int i = 0; i < grid[0]; ++i)
      for (int j = 0; j < grid[1]; ++j)
        for (int k = 0; k < grid[2]; ++k) {
          const Vec3 lo = box.min() + cell.cwiseProduct(Vec3(i, j, k));
          const Vec3 hi = lo + cell;
          // Sutherland-Hodgman against the six faces of the cell (outer cells unbounded outwards,
          // so rounding never drops a sliver of the mesh).
          std::vector<Vec3> poly = triangle;
          for (int a = 0; a < 3 && !poly.empty(); ++a)
            for (int side = 0; side < 2 && !poly.empty(); ++side) {
              const int index = a == 0 ? i : a == 1 ? j : k;
              if ((side == 0 && index == 0) || (side == 1 && index == grid[static_cast<std::size_t>(a)] - 1)) continue;
              const double bound = side == 0 ? lo[a] : hi[a];
              auto inside = [&](const Vec3& p) { return side == 0 ? p[a] >= bound : p[a] <= bound; };
              std::vector<Vec3> clipped;
              for (std::size_t v = 0; v < poly.size(); ++v) {
                const Vec3& p = poly[v];
                const Vec3& q = poly[(v + 1) % poly.size()];
                if (inside(p)) clipped.push_back(p);
                if (inside(p) != inside(q)) clipped.push_back(p + (q - p) * ((bound - p[a]) / (q[a] - p[a])));
              }
              poly.swap(clipped);
            }
          auto& points = cells[static_cast<std::size_t>((i * grid[1] + j) * grid[2] + k)];
          points.insert(points.end(), poly.begin(), poly.end());
        }
  }
  std::vector<std::pair<std::shared_ptr<fcl::CollisionGeometry<double>>, Eigen::AlignedBox3d>> pieces;
  for (auto& points : cells) {
    if (points.empty()) continue;
    if (points.size() == 3) {  // one clipped triangle: qhull needs a fourth point off its plane
      const Vec3 normal = (points[1] - points[0]).cross(points[2] - points[0]);
      points.push_back((points[0] + points[1] + points[2]) / 3.0 + 1e-7 * normal.normalized());
    }
    auto hull = convexHull(points);
    if (!hull) throw LoadError(mesh.path, 0, "robot.convex_hulls: a grid cell holds a degenerate piece; use fewer cells");
    Eigen::AlignedBox3d bounds;
    for (const auto& p : points) bounds.extend(p);
    pieces.emplace_back(hull, bounds);
  }
  return pieces;
}

// Cost rank of a pair for ordering: primitives are cheap, mesh-mesh is the most expensive.
int cost(const Shape& s) { return s.type == Shape::Type::Mesh ? 2 : 1; }

Eigen::AlignedBox3d worldBox(const Pose& t, const Eigen::AlignedBox3d& local) {
  // |R| * half-extent gives the AABB of the transformed box without visiting corners.
  const Vec3 c = t * local.center();
  const Vec3 h = t.linear().cwiseAbs() * (0.5 * local.sizes());
  return {c - h, c + h};
}

// A capsule containing a geometry whose local bounds are `bounds`. A cylinder's is its own axis
// and radius; a sphere's is itself; anything else's is the bounds' longest axis, with the
// half-diagonal of the other two as radius (every point of the box is that close to the axis).
CollisionWorld::Capsule boundingCapsule(const fcl::CollisionGeometry<double>& g, const Eigen::AlignedBox3d& bounds) {
  CollisionWorld::Capsule c;
  if (g.getNodeType() == fcl::GEOM_CYLINDER) {
    const auto& cyl = static_cast<const fcl::Cylinderd&>(g);
    c.a = Vec3(0.0, 0.0, -0.5 * cyl.lz);
    c.b = Vec3(0.0, 0.0, 0.5 * cyl.lz);
    c.radius = cyl.radius;
    return c;
  }
  if (g.getNodeType() == fcl::GEOM_SPHERE) {
    c.radius = static_cast<const fcl::Sphered&>(g).radius;
    return c;
  }
  const Vec3 half = 0.5 * bounds.sizes();
  int axis = 0;
  half.maxCoeff(&axis);
  Vec3 offset = Vec3::Zero();
  offset[axis] = half[axis];
  c.a = bounds.center() - offset;
  c.b = bounds.center() + offset;
  c.radius = std::hypot(half[(axis + 1) % 3], half[(axis + 2) % 3]);
  return c;
}

// Joints from a link up to the root (none for link -1, the world).
std::vector<int> jointsAbove(const RobotModel& m, int link) {
  std::vector<int> out;
  for (int l = link; l >= 0 && m.links()[l].parentJoint >= 0; l = m.joints()[m.links()[l].parentJoint].parentLink)
    out.push_back(m.links()[l].parentJoint);
  return out;
}

// Adds to `arms` how far points within `reach` of link's frame can move per unit of each
// variable, for the joints of its chain not in `skip` (triangle inequality along the chain:
// a joint turns them about its centre, which is at most the sum of the offsets below it away).
void addChainArms(const RobotModel& m, int link, double reach, const std::vector<int>& skip, VectorX& arms) {
  double offset = 0.0;  // from the current joint's centre to the link's frame origin
  const double inf = std::numeric_limits<double>::infinity();
  for (int ji : jointsAbove(m, link)) {
    const Joint& j = m.joints()[ji];
    const bool counted = std::find(skip.begin(), skip.end(), ji) == skip.end();
    auto [var, scale] = m.drivingVariable(ji);
    scale = std::abs(scale);
    auto travel = [&](int v) {
      const Variable& x = m.variables()[static_cast<std::size_t>(v)];
      return std::max(std::abs(x.lower), std::abs(x.upper));
    };
    if (counted && var >= 0) {
      switch (j.type) {
        case JointType::Fixed: break;
        case JointType::Revolute:
        case JointType::Continuous: arms[var] += scale * (offset + reach); break;
        case JointType::Prismatic: arms[var] += scale; break;
        case JointType::Planar:
          arms[var] += 1.0;
          arms[var + 1] += 1.0;
          arms[var + 2] += offset + reach;
          break;
        case JointType::Floating:
          for (int k = 0; k < 3; ++k) arms[var + k] += 1.0;
          for (int k = 3; k < 6; ++k) arms[var + k] += offset + reach;
          break;
      }
    }
    // The joint's own travel moves the link's frame away from the centres above it.
    double moved = 0.0;
    if (j.type == JointType::Prismatic) moved = var >= 0 ? scale * travel(var) : inf;
    if (j.type == JointType::Planar) moved = std::hypot(travel(j.firstVariable), travel(j.firstVariable + 1));
    if (j.type == JointType::Floating) moved = Vec3(travel(j.firstVariable), travel(j.firstVariable + 1), travel(j.firstVariable + 2)).norm();
    offset += j.origin.translation().norm() + moved;
  }
}

// Arms of the relative motion of points within ra of link la and within rb of link lb (-1: the
// world): their gap does not depend on the joints above both.
VectorX relativeArms(const RobotModel& m, int la, double ra, int lb, double rb) {
  VectorX arms = VectorX::Zero(m.dof());
  const std::vector<int> a = jointsAbove(m, la), b = jointsAbove(m, lb);
  addChainArms(m, la, ra, b, arms);
  if (lb >= 0) addChainArms(m, lb, rb, a, arms);
  return arms;
}

// The moving joints between links la and lb: those above la and not lb, and those above lb and
// not la (the joints above both move them together).
std::pair<std::vector<int>, std::vector<int>> jointsBetween(const RobotModel& m, int la, int lb) {
  const std::vector<int> a = jointsAbove(m, la), b = jointsAbove(m, lb);
  auto side = [&](const std::vector<int>& own, const std::vector<int>& other) {
    std::vector<int> out;
    for (int ji : own)
      if (m.joints()[ji].type != JointType::Fixed && std::find(other.begin(), other.end(), ji) == other.end())
        out.push_back(ji);
    return out;
  };
  return {side(a, b), side(b, a)};
}

// The relative motion of links la and lb as one chain, for the local model of certificates:
// when every moving joint between them lies on one side (the other link is fixed to their common
// ancestor), that side's link moves in the other's frame along those joints alone. Returns which
// moves (0: la, 1: lb; -1: both sides move, or a floating joint) and, in `rotations`, the
// rotations those joints drive per variable; in `turning`, those joints that turn.
int oneSidedMotion(const RobotModel& m, int la, int lb, VectorX& rotations, std::vector<int>& turning) {
  const auto [sa, sb] = jointsBetween(m, la, lb);
  if (!sa.empty() && !sb.empty()) return -1;
  rotations = VectorX::Zero(m.dof());
  turning.clear();
  for (int ji : sa.empty() ? sb : sa) {
    const Joint& j = m.joints()[ji];
    const auto [var, scale] = m.drivingVariable(ji);
    if (var < 0) continue;
    if (j.type == JointType::Revolute || j.type == JointType::Continuous) rotations[var] += std::abs(scale);
    if (j.type == JointType::Planar) rotations[var + 2] += 1.0;
    if (j.type == JointType::Floating) return -1;
    if (j.type == JointType::Revolute || j.type == JointType::Continuous || j.type == JointType::Planar)
      turning.push_back(ji);
  }
  return sa.empty() ? 1 : 0;
}

}  // namespace

double segmentDistanceSquared(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, §5.1.9), with the
  // degenerate (point) cases folded in.
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.squaredNorm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).squaredNorm();
}

namespace {

// Ericson, Real-Time Collision Detection, §4.4.1, in A's frame: visit(gap, length, axis) for each
// of the 15 axes, gap / length being the separation along the unit axis, `axis(length)` the unit
// axis in A's frame (a caller that wants only separating axes divides only for those). Edge pairs
// that are nearly parallel are skipped: their axis is ill-defined, and a skipped axis only loosens
// the bound. The nine edge pairs are written out (edgeAxis) because this runs for every pending
// pair of a certified check.
template <int I, int J, class Visit>
inline void edgeAxis(const Vec3& ea, const Vec3& eb, const Eigen::Matrix3d& R, const Eigen::Matrix3d& absR, const Vec3& t,
                     Visit& visit) {
  constexpr int i1 = (I + 1) % 3, i2 = (I + 2) % 3, j1 = (J + 1) % 3, j2 = (J + 2) % 3;
  const double length2 = std::max(0.0, 1.0 - R(I, J) * R(I, J));
  if (length2 < 1e-12) return;  // length below 1e-6
  const double ra = ea[i1] * absR(i2, J) + ea[i2] * absR(i1, J);
  const double rb = eb[j1] * absR(I, j2) + eb[j2] * absR(I, j1);
  const double gap = std::abs(t[i2] * R(i1, J) - t[i1] * R(i2, J)) - (ra + rb);
  visit(gap, std::sqrt(length2), [&](double length) { return Vec3(Vec3::Unit(I).cross(R.col(J)) / length); });
}

template <class Visit>
void forEachSeparatingAxis(const Eigen::AlignedBox3d& a, const Pose& ta, const Eigen::AlignedBox3d& b, const Pose& tb,
                           Visit&& visit) {
  const Vec3 ea = 0.5 * a.sizes(), eb = 0.5 * b.sizes();
  const Eigen::Matrix3d R = ta.linear().transpose() * tb.linear();
  const Vec3 t = ta.linear().transpose() * (tb * b.center() - ta * a.center());
  const Eigen::Matrix3d absR = R.cwiseAbs();
  for (int i = 0; i < 3; ++i)
    visit(std::abs(t[i]) - (ea[i] + absR.row(i).dot(eb)), 1.0, [i](double) { return Vec3(Vec3::Unit(i)); });
  for (int j = 0; j < 3; ++j)
    visit(std::abs(t.dot(R.col(j))) - (absR.col(j).dot(ea) + eb[j]), 1.0, [&R, j](double) { return Vec3(R.col(j)); });
  edgeAxis<0, 0>(ea, eb, R, absR, t, visit);
  edgeAxis<0, 1>(ea, eb, R, absR, t, visit);
  edgeAxis<0, 2>(ea, eb, R, absR, t, visit);
  edgeAxis<1, 0>(ea, eb, R, absR, t, visit);
  edgeAxis<1, 1>(ea, eb, R, absR, t, visit);
  edgeAxis<1, 2>(ea, eb, R, absR, t, visit);
  edgeAxis<2, 0>(ea, eb, R, absR, t, visit);
  edgeAxis<2, 1>(ea, eb, R, absR, t, visit);
  edgeAxis<2, 2>(ea, eb, R, absR, t, visit);
}

// The frames a link body's space moves with, its own link's first: while the body is a solid of
// revolution about the axis of the revolute joint turning the current link, the link above it
// too. `reach` bounds how far the body's bounding box, turned any way about that axis, lies from
// each frame's origin (the box turns with the joint; only the body inside it does not).
std::vector<CollisionWorld::BodyFrame> bodyFrames(const RobotModel& m, const CollisionWorld::Body& b, double ownReach) {
  std::vector<CollisionWorld::BodyFrame> frames{{b.owner, ownReach}};
  const fcl::NODE_TYPE type = b.geometry->getNodeType();
  if (type != fcl::GEOM_CYLINDER && type != fcl::GEOM_SPHERE) return frames;
  const Vec3 half = 0.5 * b.bounds.sizes();
  Pose inLink = b.origin;  // the geometry in the current frame (at joint angle 0: any angle would do)
  Vec3 axis = Vec3::Zero();  // the common axis of the joints passed, in the geometry's frame
  for (int link = b.owner; m.links()[link].parentJoint >= 0;) {
    const Joint& j = m.joints()[m.links()[link].parentJoint];
    if (j.type != JointType::Revolute && j.type != JointType::Continuous) break;
    // The joint turns the link about j.axis through the link frame's origin.
    const Vec3 n = j.axis.normalized();
    const Vec3 centre = inLink.translation();
    const Vec3 nInGeometry = inLink.linear().transpose() * n;
    const double tolerance = 1e-9 * std::max(1.0, centre.norm());
    if ((centre - n.dot(centre) * n).norm() > tolerance) break;  // the centre is off the axis
    if (type == fcl::GEOM_CYLINDER && nInGeometry.cross(Vec3::UnitZ()).norm() > 1e-9) break;
    if (axis.isZero()) axis = nInGeometry;
    else if (nInGeometry.cross(axis).norm() > 1e-9) break;  // one axis, or the box's sweep grows
    inLink = j.origin * inLink;
    link = j.parentLink;
    // The box turned about the axis through the geometry's origin: its corners stay within
    // `along` of that origin along the axis and within `across` of the axis.
    const Vec3 a = axis.normalized(), mid = b.bounds.center();
    const double along = std::abs(mid.dot(a)) + half.dot(a.cwiseAbs());
    const double across = mid.norm() + half.norm();
    const Vec3 c = inLink.translation(), d = inLink.linear() * a;
    const double cAlong = c.dot(d), cAcross = (c - cAlong * d).norm();
    frames.push_back({link, std::hypot(std::abs(cAlong) + along, cAcross + across)});
  }
  return frames;
}

}  // namespace

double boxSeparation(const Eigen::AlignedBox3d& a, const Pose& ta, const Eigen::AlignedBox3d& b, const Pose& tb,
                     Vec3* axis) {
  double best = -std::numeric_limits<double>::infinity();
  Vec3 bestAxis = Vec3::UnitX();  // in A's frame
  forEachSeparatingAxis(a, ta, b, tb, [&](double gap, double length, auto unit) {
    const double separation = gap / length;
    if (separation > best) {
      best = separation;
      bestAxis = unit(length);
    }
  });
  if (axis) *axis = ta.linear() * bestAxis;
  return best;
}

CollisionWorld::CollisionWorld(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
  const Scene& s = *scene_;
  const RobotModel& m = s.robot;
  linkHasBodies.assign(m.links().size(), false);
  std::vector<const Shape*> linkShapes;
  for (std::size_t li = 0; li < m.links().size(); ++li) {
    const auto spec = std::find_if(s.convexHulls.begin(), s.convexHulls.end(),
                                   [&](const ConvexHullSpec& c) { return c.link == static_cast<int>(li); });
    auto add = [&](const Geometry& g, bool urdf) {
      if (urdf && g.shape.type == Shape::Type::Mesh && spec != s.convexHulls.end()) {
        for (const auto& [hull, bounds] : convexPieces(*g.shape.mesh, spec->grid)) {
          linkBodies.push_back({hull, g.origin, bounds, static_cast<int>(li)});
          linkShapes.push_back(&g.shape);
          gripperBody.push_back(std::find(s.gripperLinks.begin(), s.gripperLinks.end(), static_cast<int>(li)) !=
                                s.gripperLinks.end());
        }
        linkHasBodies[li] = true;
        return;
      }
      linkBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), static_cast<int>(li)});
      linkShapes.push_back(&g.shape);
      gripperBody.push_back(std::find(s.gripperLinks.begin(), s.gripperLinks.end(), static_cast<int>(li)) !=
                            s.gripperLinks.end());
      linkHasBodies[li] = true;
    };
    for (const auto& g : m.links()[li].collision) add(g, true);
    // Shapes the scene adds (a gripper the URDF lacks) are part of their link in every pair list.
    for (const auto& lg : s.linkGeometries)
      if (lg.link == static_cast<int>(li)) add(lg.geometry, false);
  }
  for (std::size_t oi = 0; oi < s.obstacles.size(); ++oi) {
    obstacleGroups.push_back({static_cast<int>(obstacleBodies.size()),
                              static_cast<int>(obstacleBodies.size() + s.obstacles[oi].geometries.size()), {}});
    for (const auto& g : s.obstacles[oi].geometries) {
      obstacleBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), static_cast<int>(oi)});
      obstaclePoses.push_back(s.obstacles[oi].pose * g.origin);
      obstacleWorldBounds.push_back(worldBox(obstaclePoses.back(), g.shape.localBounds()));
      obstacleGroups.back().bounds.extend(obstacleWorldBounds.back());
    }
  }
  for (const auto& g : s.object.geometries)
    objectBodies.push_back({makeGeometry(g.shape), g.origin, g.shape.localBounds(), -1});
  for (auto* bodies : {&linkBodies, &obstacleBodies, &objectBodies})
    for (Body& b : *bodies) {
      b.capsule = boundingCapsule(*b.geometry, b.bounds);
      b.originTurns = turns(b.origin);
    }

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

  std::vector<double>& reach = bodyReach;
  for (const Body& b : linkBodies) reach.push_back(farthestCorner(b.origin, b.bounds));
  // Each pair moves with the frames of its bodies that have the fewest joints between them, then
  // the smallest arms; against the world, the highest frame.
  std::vector<std::vector<BodyFrame>> frames;
  for (std::size_t i = 0; i < linkBodies.size(); ++i) frames.push_back(bodyFrames(m, linkBodies[i], reach[i]));
  auto bestPair = [&](const std::vector<BodyFrame>& fa, const std::vector<BodyFrame>& fb) {
    std::pair<BodyFrame, BodyFrame> best{fa.front(), fb.front()};
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    double smallest = std::numeric_limits<double>::infinity();
    for (const BodyFrame& x : fa)
      for (const BodyFrame& y : fb) {
        const auto [above, below] = jointsBetween(m, x.link, y.link);
        const std::size_t between = above.size() + below.size();
        const double arms = relativeArms(m, x.link, x.reach, y.link, y.reach).sum();
        if (between < fewest || (between == fewest && arms < smallest)) {
          fewest = between;
          smallest = arms;
          best = {x, y};
        }
      }
    return best;
  };
  const std::vector<BodyFrame> toolFrame{{s.endEffector, 0.0}};
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    envFrame.push_back(frames[i].back());
    heldFrame.push_back(bestPair(toolFrame, frames[i]).second);
  }
  for (const auto& [i, j] : selfPairs) selfFrames.push_back(bestPair(frames[i], frames[j]));
  // The local model: every link against the world (the root link never moves), each self pair
  // and each link against the held object (rigid with the tool's link) where one side moves.
  localModel = !m.hasFloatingJoint();
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    LocalMotion world, held;
    world.moving = oneSidedMotion(m, 0, envFrame[i].link, world.rotations, world.turning);
    held.moving = oneSidedMotion(m, s.endEffector, heldFrame[i].link, held.rotations, held.turning);
    bodyLocal.push_back(world);
    heldLocal.push_back(held);
  }
  for (const Body& b : objectBodies) objectBodyReach.push_back(farthestCorner(b.origin, b.bounds));
  const int tool = s.endEffector;
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    bodyArms.push_back(relativeArms(m, envFrame[i].link, envFrame[i].reach, -1, 0.0));
    const BodyFrame& h = heldFrame[i];
    heldBase.push_back(relativeArms(m, tool, 0.0, h.link, h.reach));
    heldRot.push_back(relativeArms(m, tool, 1.0, h.link, h.reach) - heldBase.back());
  }
  for (const auto& [a, b] : selfFrames) {
    selfArms.push_back(relativeArms(m, a.link, a.reach, b.link, b.reach));
    LocalMotion local;
    local.moving = oneSidedMotion(m, a.link, b.link, local.rotations, local.turning);
    selfLocal.push_back(local);
  }
  heldWorldLocal.moving = oneSidedMotion(m, 0, s.endEffector, heldWorldLocal.rotations, heldWorldLocal.turning);
  heldWorldBase = relativeArms(m, tool, 0.0, -1, 0.0);
  heldWorldRot = relativeArms(m, tool, 1.0, -1, 0.0) - heldWorldBase;
  armRows.resize(static_cast<Eigen::Index>(3 * linkBodies.size() + selfPairs.size() + 2), m.dof());
  Eigen::Index row = 0;
  for (const auto* arms : {&bodyArms, &selfArms, &heldBase, &heldRot})
    for (const VectorX& a : *arms) armRows.row(row++) = a.transpose();
  armRows.row(row++) = heldWorldBase.transpose();
  armRows.row(row++) = heldWorldRot.transpose();
  assert(row == heldWorldRotRow() + 1);

  // Links that no variable moves keep one pose: check them against the obstacles once, here.
  // A fixed base resting on the floor is common; such a contact is reported, not fatal.
  KinematicsData kin(m);
  forwardKinematics(m, s.robotBase, VectorX::Zero(m.dof()), kin);
  // A link moved by a planar joint about the world vertical alone keeps the height of every
  // point: against an obstacle wholly above or below it, it never collides (a mobile base over
  // the floor). Dropping those pairs changes no verdict, and spares certificates a gap that
  // never closes.
  auto keepsHeight = [&](int link) {
    bool planar = false;
    for (int ji : jointsAbove(m, link)) {
      const Joint& j = m.joints()[ji];
      if (j.type == JointType::Fixed) continue;
      if (j.type != JointType::Planar || planar) return false;
      planar = true;
      const Vec3 normal = (kin.linkPoses[j.parentLink] * j.origin).linear() * j.axis.normalized();
      if (std::abs(normal.z()) < 1.0 - 1e-9) return false;
    }
    return planar;
  };
  for (std::size_t i = 0; i < linkBodies.size(); ++i) {
    const int link = linkBodies[i].owner;
    bool moves = false;
    for (int v = 0; v < m.dof() && !moves; ++v) moves = m.linkMovesWith(link, v);
    const bool level = moves && keepsHeight(link);
    const Eigen::AlignedBox3d box = worldBox(kin.linkPoses[link] * linkBodies[i].origin, linkBodies[i].bounds);
    for (std::size_t o = 0; o < obstacleBodies.size(); ++o) {
      if (level && (box.max().z() < obstacleWorldBounds[o].min().z() || box.min().z() > obstacleWorldBounds[o].max().z()))
        continue;
      if (moves) {
        const int owner = obstacleBodies[o].owner;
        if (envGroups.empty() || envPairs.back().first != static_cast<int>(i) ||
            obstacleBodies[envPairs.back().second].owner != owner)
          envGroups.push_back({static_cast<int>(envPairs.size()), static_cast<int>(envPairs.size()), {}});
        envPairs.emplace_back(static_cast<int>(i), static_cast<int>(o));
        envGroups.back().end = static_cast<int>(envPairs.size());
        envGroups.back().bounds.extend(obstacleWorldBounds[o]);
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
  bodyShrink_.resize(world.linkBodies.size());
  bodyMotion_.resize(world.linkBodies.size());
}

CollisionContext::~CollisionContext() = default;

void CollisionContext::updateRobot(const VectorX& q) {
  const Scene& s = world_.scene();
  forwardKinematics(s.robot, s.robotBase, q, kin_);
  Pose t;
  for (std::size_t i = 0; i < world_.linkBodies.size(); ++i) {
    const auto& b = world_.linkBodies[i];
    composeInto(kin_.linkPoses[b.owner], b.origin, b.originTurns, t);
    linkObjects_[i]->setTransform(t);
    linkWorldBounds_[i] = worldBox(t, b.bounds);
  }
}

namespace {

// A speed computed in floating point, nudged up so that rounding cannot make it too small.
double speedBound(double v) { return v * (1.0 + 1e-9) + 1e-12; }

// Squared distance between two boxes: its root bounds the distance of anything they contain.
double boxGapSquared(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (b.min() - a.max()).cwiseMax(a.min() - b.max()).cwiseMax(0.0).squaredNorm();
}

// fcl::distance's GJK stops within its tolerance above the true distance: a certificate takes
// this much off what it reports.
constexpr double kDistanceSlack = 1e-5;

// Pairs whose gap is worth an fcl::distance call: between primitives GJK takes about a
// microsecond; on the convex pieces of a mesh it scans every vertex (KR5: 3x the plan's time for
// its certificates). Two boxes are not refined past their separating axes (boxSeparation), which
// give their distance whenever faces or edges are closest, as a finger's face beside a bar's.
bool worthDistance(const fcl::CollisionGeometry<double>& a, const fcl::CollisionGeometry<double>& b) {
  auto primitive = [](fcl::NODE_TYPE t) {
    return t == fcl::GEOM_BOX || t == fcl::GEOM_SPHERE || t == fcl::GEOM_CYLINDER || t == fcl::GEOM_CAPSULE;
  };
  const fcl::NODE_TYPE ta = a.getNodeType(), tb = b.getNodeType();
  return primitive(ta) && primitive(tb) && !(ta == fcl::GEOM_BOX && tb == fcl::GEOM_BOX);
}

// Steps a gap lasts when it shrinks by at most `shrink` per step, and, with a local model
// (speed >= 0), by at most speed t + quad t^2 after t steps: the larger of the two roots.
double gapSteps(double gap, double shrink, double speed, double quad) {
  double steps = gap / shrink;
  if (speed >= 0.0) {
    const double root = speed + std::sqrt(speed * speed + 4.0 * quad * gap);
    steps = std::max(steps, root > 0.0 ? 2.0 * gap / root : std::numeric_limits<double>::infinity());
  }
  return steps;
}

// Steps a separation lasts when it closes by at most speed t + quad t^2 + cubic t^3 after t
// steps, from below: the quadratic's root t0 bounds it above, and before t0 the cubic term is at
// most cubic t0 t^2.
double cubicSteps(double separation, double speed, double quad, double cubic) {
  const double inf = std::numeric_limits<double>::infinity();
  const double above = gapSteps(separation, inf, speed, quad);
  return above == inf ? inf : gapSteps(separation, inf, speed, quad + cubic * above);
}

}  // namespace

double CollisionContext::Pending::gapLasts() const { return gapSteps(gap, shrink, rate.speed, quad); }
double CollisionContext::Pending::lasts() const { return std::max(gapLasts(), std::min(forward, backward)); }
double CollisionContext::Pending::lastsForward() const { return std::max(gapLasts(), forward); }
double CollisionContext::Pending::lastsBackward() const { return std::max(gapLasts(), backward); }

void CollisionContext::separatingAxes(Pending& p) {
  // Along any axis that separates the boxes, only the moving side's motion across it counts: a
  // hand backing out beside a bar, or a bar carried level over the floor, hardly moves across the
  // axis that keeps them apart, which need not be the axis of largest separation. A side moving
  // away along it (a hand lifting off) keeps its separation ahead for far longer than behind.
  const Pose& ta = p.a->getTransform();
  const Pose& tb = p.b->getTransform();
  const Vec3 apart = (p.rate.movingIsA ? 1.0 : -1.0) * (ta * p.boundsA->center() - tb * p.boundsB->center());
  const double inf = std::numeric_limits<double>::infinity();
  const double cubic = p.rate.rho * p.rate.rho * p.shrink / 6.0;
  std::optional<RelativeAcceleration> acceleration;  // the pair's, for every axis followed
  // The separating axes, widest first: the widest usually lasts longest. Only the two widest
  // are followed, as a third rarely wins (Cage queries: 17.9 checks each with two, 17.6 with all
  // fifteen, for 14 % more time).
  constexpr std::size_t kAxesFollowed = 2;
  std::array<std::pair<double, Vec3>, kAxesFollowed> axes;
  std::size_t count = 0;
  forEachSeparatingAxis(*p.boundsA, ta, *p.boundsB, tb, [&](double gap, double length, auto unit) {
    if (!(gap > 0.0)) return;
    const double separation = gap / length;
    // Kept in order, a later axis after an earlier one as wide.
    std::size_t k = std::min(count, kAxesFollowed);
    for (; k > 0 && axes[k - 1].first < separation; --k)
      if (k < kAxesFollowed) axes[k] = axes[k - 1];
    if (k < kAxesFollowed) axes[k] = {separation, unit(length)};
    ++count;
  });
  if (count == 0) return;
  p.gap = std::max(p.gap, axes[0].first);
  if (p.rate.speed < 0.0) return;
  for (std::size_t k = 0; k < std::min(count, kAxesFollowed); ++k) {
    const double separation = axes[k].first;
    Vec3 axis = ta.linear() * axes[k].second;  // from the anchor towards the moving side
    if (axis.dot(apart) < 0.0) axis = -axis;
    const double away = axis.dot(p.rate.linear);
    const double turn = axis.cross(p.rate.angular).norm() * p.rate.reach;
    const double closingAhead = speedBound(std::max(0.0, turn - away));
    const double closingBehind = speedBound(std::max(0.0, turn + away));
    // Each way it lasts at most separation / closing speed (the first-order term alone): an axis
    // that cannot beat the best so far either way is left at that.
    auto most = [&](double closing) { return std::min(steps_, separation / closing); };
    const bool ahead = most(closingAhead) > p.forward, behind = most(closingBehind) > p.backward;
    if (!ahead && !behind) continue;
    double quadAcross = -1.0;  // rho_n S, on demand: the turning joints' rotation across the axis
    double quadExact = -1.0;   // half the moving points' largest acceleration towards the other side
    auto lasting = [&](double closing) {
      const double quadratic = gapSteps(separation, inf, closing, p.quad);
      if (quadratic >= steps_) return quadratic;
      if (quadAcross < 0.0) {
        double rhoAcross = 0.0;
        for (int j : *p.rate.turning) rhoAcross += axis.cross(jointTurns_[j]).norm();
        quadAcross = speedBound(rhoAcross * p.shrink);
        if (!acceleration) acceleration = relativeAcceleration(p.rate);
        quadExact = speedBound(0.5 * std::max(0.0, acceleration->largestAlong(-axis, p.rate.reach)));
      }
      double best = quadratic;
      if (quadAcross < p.quad) best = std::max(best, cubicSteps(separation, closing, quadAcross, cubic));
      // Second order exact at the checked state, third order bounded: each third partial
      // derivative of a point's position is at most a lever arm and vanishes unless two rotations
      // lie above, so the third derivative is at most 3 rho^2 S.
      if (quadExact < p.quad) best = std::max(best, cubicSteps(separation, closing, quadExact, 3.0 * cubic));
      return best;
    };
    if (ahead) p.forward = std::max(p.forward, lasting(closingAhead));
    if (behind) p.backward = std::max(p.backward, lasting(closingBehind));
  }
}

inline bool CollisionContext::boxesApart(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double need,
                                         bool& overlap, double& gap2) {
  overlap = a.intersects(b);
  gap2 = 0.0;
  if (overlap) return false;
  if (need <= 0.0) return true;
  gap2 = boxGapSquared(a, b);
  return gap2 >= need * need;
}

inline bool CollisionContext::pairFree(int kindA, int a, const Eigen::AlignedBox3d& boxA, int kindB, int b,
                                       const Eigen::AlignedBox3d& boxB, double shrink, const PairMotion& motion) {
  // Most pairs end here, on their world boxes: a gap this large cannot lower the certificate.
  const double need = shrink * steps_;
  bool overlap;
  double gap2;
  if (boxesApart(boxA, boxB, need, overlap, gap2)) return true;
  return closePairFree(kindA, a, kindB, b, overlap, gap2, need, shrink, motion);
}

bool CollisionContext::closePairFree(int kindA, int a, int kindB, int b, bool overlap, double gap2, double need,
                                     double shrink, const PairMotion& motion) {
  // Only now the local model, which may ask less of the gap.
  const LocalRate rate = local_ ? localModel(motion) : LocalRate{};
  const double speed = rate.speed;
  const double quad = speed >= 0.0 ? rate.rho * shrink : 0.0;
  if (speed >= 0.0) {
    need = std::min(need, (speed + quad * steps_) * steps_);
    if (!overlap && gap2 >= need * need) return true;
  }
  double gap = std::sqrt(gap2);
  auto object = [&](int kind, int i) -> fcl::CollisionObjectd* {
    return kind == kLink ? linkObjects_[i].get() : kind == kObstacle ? obstacleObjects_[i].get() : objectObjects_[i].get();
  };
  // Most pairs whose world boxes overlap are still apart; their bounding capsules say so for a
  // few dozen flops, where FCL runs GJK/MPR on them (cylinder pairs have no closed form there).
  auto body = [&](int kind, int i) -> const CollisionWorld::Body& {
    return kind == kLink ? world_.linkBodies[i] : kind == kObstacle ? world_.obstacleBodies[i] : world_.objectBodies[i];
  };
  const CollisionWorld::Capsule& ca = body(kindA, a).capsule;
  const CollisionWorld::Capsule& cb = body(kindB, b).capsule;
  const fcl::Transform3d& ta = object(kindA, a)->getTransform();
  const fcl::Transform3d& tb = object(kindB, b)->getTransform();
  const double reach = ca.radius + cb.radius;
  const double d2 = segmentDistanceSquared(ta * ca.a, ta * ca.b, tb * cb.a, tb * cb.b);
  if (d2 > reach * reach) {
    if (overlap) ++counters.capsuleCulled;
    gap = std::max(gap, std::sqrt(d2) - reach);
  } else if (overlap) {
    ++counters.narrowPhase;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(object(kindA, a), object(kindB, b), request, result);
    if (result.isCollision()) {
      const Scene& s = world_.scene();
      auto name = [&](int kind, int i) -> std::string {
        if (kind == kLink) return "link " + s.robot.links()[world_.linkBodies[i].owner].name;
        if (kind == kObstacle) return "obstacle " + s.obstacles[world_.obstacleBodies[i].owner].name;
        return "object " + s.object.name;
      };
      lastCollision_ = name(kindA, a) + " vs " + name(kindB, b);
      return false;
    }
  }
  if (gap < need) {
    Pending p{object(kindA, a), object(kindB, b), &body(kindA, a).bounds, &body(kindB, b).bounds, shrink, quad, gap, rate,
              0.0, 0.0, 0.0, false, worthDistance(*body(kindA, a).geometry, *body(kindB, b).geometry)};
    p.steps = p.lasts();
    pending_.push_back(p);
  }
  return true;
}

CollisionContext::LocalRate CollisionContext::localModel(const PairMotion& motion) const {
  if (!motion.local || motion.local->moving < 0) return {};
  const CollisionWorld::LocalMotion& local = *motion.local;
  const int moving = local.moving == 0 ? motion.first : motion.second;
  const int anchor = local.moving == 0 ? motion.second : motion.first;
  const double reach = local.moving == 0 ? motion.firstReach : motion.secondReach;
  const Vec3 d = kin_.linkPoses[moving].translation() - kin_.linkPoses[anchor].translation();
  LocalRate rate;
  rate.linear = linkLinear_[moving] - linkLinear_[anchor] - linkAngular_[anchor].cross(d);
  rate.angular = linkAngular_[moving] - linkAngular_[anchor];
  rate.reach = reach;
  rate.speed = speedBound(rate.linear.norm() + rate.angular.norm() * reach);
  rate.rho = local.rotations.dot(absStep_);
  rate.movingIsA = (local.moving == 1) == motion.aIsSecond;
  rate.turning = &local.turning;
  rate.movingLink = moving;
  rate.anchorLink = anchor;
  return rate;
}

RelativeAcceleration CollisionContext::relativeAcceleration(const LocalRate& rate) {
  if (!accelerations_) {
    accelerations_ = linkAccelerations(world_.scene().robot, kin_, *step_, linkAngular_, linkAngularAcc_, linkLinearAcc_);
    if (!accelerations_) throw std::logic_error("CollisionContext: the local model met a floating joint");
  }
  return RelativeAcceleration(kin_, linkAngular_, linkLinear_, linkAngularAcc_, linkLinearAcc_, rate.movingLink,
                              rate.anchorLink);
}

bool CollisionContext::groupClear(const Eigen::AlignedBox3d& box, const Eigen::AlignedBox3d& bounds,
                                  double shrink) const {
  bool overlap;
  double gap2;
  return boxesApart(box, bounds, shrink * steps_, overlap, gap2);
}

bool CollisionContext::robotPairsFree() {
  for (std::size_t i = 0; i < bodyShrink_.size(); ++i) {
    bodyShrink_[i] = shrink(static_cast<Eigen::Index>(i));
    bodyMotion_[i] = {&world_.bodyLocal[i], 0, 0.0, world_.envFrame[i].link, world_.envFrame[i].reach, true};
  }
  for (const CollisionWorld::EnvGroup& g : world_.envGroups) {
    const int i = world_.envPairs[static_cast<std::size_t>(g.begin)].first;
    if (g.end - g.begin > 1 && groupClear(linkWorldBounds_[i], g.bounds, bodyShrink_[i])) continue;
    for (int k = g.begin; k < g.end; ++k) {
      const int o = world_.envPairs[static_cast<std::size_t>(k)].second;
      if (!pairFree(kLink, i, linkWorldBounds_[i], kObstacle, o, world_.obstacleWorldBounds[o], bodyShrink_[i],
                    bodyMotion_[i]))
        return false;
    }
  }
  const Eigen::Index selfRow = world_.selfArmRow(0);  // + pair
  for (std::size_t p = 0; p < world_.selfPairs.size(); ++p) {
    const auto [i, j] = world_.selfPairs[p];
    const auto& [fi, fj] = world_.selfFrames[p];
    const PairMotion motion{&world_.selfLocal[p], fi.link, fi.reach, fj.link, fj.reach};
    if (!pairFree(kLink, i, linkWorldBounds_[i], kLink, j, linkWorldBounds_[j],
                  shrink(selfRow + static_cast<Eigen::Index>(p)), motion))
      return false;
  }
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
  // A resting object never moves; a held one moves with the end effector, its points at most
  // `reach` from its frame.
  double reach = 0.0;
  if (grasped && steps_ > 0.0) {
    const double offset = (world_.scene().tool * object.pose).translation().norm();
    for (double r : world_.objectBodyReach) reach = std::max(reach, offset + r);
  }
  const double toStatic =
      grasped ? shrink(world_.heldWorldBaseRow()) + reach * shrink(world_.heldWorldRotRow()) : 0.0;
  const Eigen::Index heldBase = world_.heldBaseRow(0), heldRot = world_.heldRotRow(0);  // + body
  const int ee = world_.scene().endEffector;
  const PairMotion heldMotion = grasped ? PairMotion{&world_.heldWorldLocal, 0, 0.0, ee, reach, true} : PairMotion{};
  for (std::size_t i = 0; i < bodyShrink_.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const CollisionWorld::BodyFrame& h = world_.heldFrame[i];
    const CollisionWorld::BodyFrame& e = world_.envFrame[i];
    bodyShrink_[i] = grasped ? shrink(heldBase + r) + reach * shrink(heldRot + r) : shrink(r);
    bodyMotion_[i] = grasped ? PairMotion{&world_.heldLocal[i], ee, reach, h.link, h.reach}
                             : PairMotion{&world_.bodyLocal[i], 0, 0.0, e.link, e.reach};
  }
  for (std::size_t k = 0; k < objectObjects_.size(); ++k) {
    const int kk = static_cast<int>(k);
    for (const CollisionWorld::EnvGroup& g : world_.obstacleGroups) {
      if (g.end - g.begin > 1 && groupClear(objectWorldBounds_[k], g.bounds, toStatic)) continue;
      for (int o = g.begin; o < g.end; ++o)
        if (!pairFree(kObject, kk, objectWorldBounds_[k], kObstacle, o, world_.obstacleWorldBounds[o], toStatic,
                      heldMotion))
          return false;
    }
    for (std::size_t i = 0; i < linkObjects_.size(); ++i) {
      if (grasped && world_.gripperBody[i]) continue;  // the fingers hold the object
      if (!pairFree(kObject, kk, objectWorldBounds_[k], kLink, static_cast<int>(i), linkWorldBounds_[i], bodyShrink_[i],
                    bodyMotion_[i]))
        return false;
    }
  }
  return true;
}

std::vector<std::pair<int, int>> CollisionContext::collidingLinkPairs(const VectorX& q,
                                                                      const std::vector<std::pair<int, int>>& pairs) {
  updateRobot(q);
  std::vector<std::pair<int, int>> hits;
  for (const auto& [la, lb] : pairs) {
    bool hit = false;
    for (std::size_t i = 0; i < world_.linkBodies.size() && !hit; ++i) {
      if (world_.linkBodies[i].owner != la) continue;
      for (std::size_t j = 0; j < world_.linkBodies.size() && !hit; ++j)
        hit = world_.linkBodies[j].owner == lb &&
              !pairFree(kLink, static_cast<int>(i), linkWorldBounds_[i], kLink, static_cast<int>(j), linkWorldBounds_[j], 0,
                        PairMotion{});
    }
    if (hit) hits.emplace_back(la, lb);
  }
  return hits;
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

bool CollisionContext::certifiedValid(const VectorX& q, const ObjectState& object, CheckScope scope,
                                      const VectorX& step, double cap, Certificate& certificate) {
  ++counters.checks;
  updateRobot(q);
  steps_ = std::max(0.0, cap);
  // A walk's checks share their motion's step: its shrinks are computed once, and kept for a
  // few motions, as a query checks the ends of its motions in turn.
  auto isStep = [&step](const VectorX& absStep) {
    return absStep.size() == step.size() && (step.cwiseAbs().array() == absStep.array()).all();
  };
  if (!isStep(absStep_)) {
    auto hit = std::find_if(recentSteps_.begin(), recentSteps_.end(), [&](const auto& r) { return isStep(r.first); });
    if (hit == recentSteps_.end()) {
      hit = recentSteps_.begin() + static_cast<std::ptrdiff_t>(recentNext_);
      recentNext_ = (recentNext_ + 1) % recentSteps_.size();
    }
    absStep_.swap(hit->first);
    shrinks_.swap(hit->second);
    if (!isStep(absStep_)) {
      absStep_ = step.cwiseAbs();
      shrinks_.noalias() = world_.armRows * absStep_;
    }
  }
  step_ = &step;
  accelerations_ = false;
  local_ = steps_ > 0.0 && world_.localModel;
  if (local_) linkVelocities(world_.scene().robot, kin_, step, linkAngular_, linkLinear_, &jointTurns_);
  pending_.clear();
  bool free = true;
  if (scope != CheckScope::ObjectOnly) free = robotPairsFree();
  if (free && scope != CheckScope::RobotOnly) free = objectPairsFree(object);
  certificate = Certificate{};
  if (free) {
    // Boxes and capsules gave each pending pair a lower bound of its gap. Refining them from the
    // tightest on, the certificate is final once the next pair's bound cannot lower it: the same
    // as with every pending gap exact, for the few fcl::distance calls of the pairs that limit it.
    double steps = steps_;
    double forward = steps_, backward = steps_;  // of the pairs refined to the end
    std::size_t left = pending_.size();
    while (left > 0) {
      // The pending pair with the tightest bound (a few are refined, so no full sort).
      std::size_t best = 0;
      for (std::size_t k = 1; k < left; ++k)
        if (pending_[k].steps < pending_[best].steps) best = k;
      Pending& p = pending_[best];
      if (p.steps >= steps) break;
      if (!p.boxed) {  // the boxes' separation first: a few dozen flops, where GJK iterates
        p.boxed = true;
        separatingAxes(p);
        p.steps = p.lasts();
        continue;  // the pair stays pending, with its new bound
      }
      if (!p.refine) {  // its bound is final, and every other one is larger
        steps = p.steps;
        break;
      }
      ++counters.distanceQueries;
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      fcl::distance(p.a, p.b, request, result);
      p.gap = std::max(p.gap, result.min_distance - kDistanceSlack);
      p.steps = p.lasts();
      steps = std::min(steps, p.steps);
      forward = std::min(forward, p.lastsForward());
      backward = std::min(backward, p.lastsBackward());
      pending_[best] = pending_[--left];
    }
    // Each way, the pairs left pending hold it no lower than their bounds that way, which are at
    // least `steps`.
    for (std::size_t k = 0; k < left; ++k) {
      forward = std::min(forward, pending_[k].lastsForward());
      backward = std::min(backward, pending_[k].lastsBackward());
    }
    certificate.forward = std::max(0.0, forward);
    certificate.backward = std::max(0.0, backward);
  }
  steps_ = 0.0;
  local_ = false;
  step_ = nullptr;
  return free;
}

}  // namespace regrasp
