#pragma once
// Collision world (const, built once per scene) and per-thread collision contexts (FCL 0.7).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "regrasp/kinematics.h"
#include "regrasp/scene.h"

namespace fcl {
template <typename S> class CollisionGeometry;
template <typename S> class CollisionObject;
}

namespace regrasp {

/// Where the movable object is for a check.
struct ObjectState {
  enum class Kind { Absent, Placed, Grasped };
  Kind kind = Kind::Absent;
  Pose pose = Pose::Identity();  // Placed: world pose. Grasped: object pose in the tool frame.
  static ObjectState absent() { return {}; }
  static ObjectState placed(const Pose& world) { return {Kind::Placed, world}; }
  static ObjectState grasped(const Pose& inTool) { return {Kind::Grasped, inTool}; }
};

/// Which collision pairs a check considers.
enum class CheckScope {
  Full,         // robot self + obstacles + object
  RobotOnly,    // robot among obstacles (static roadmap)
  ObjectOnly,   // pairs involving the object (labelling static-roadmap edges)
};

/// Shared, immutable collision geometry of a scene: BVHs, local bounds, the pair lists.
class CollisionWorld {
public:
  explicit CollisionWorld(std::shared_ptr<const Scene> scene);
  ~CollisionWorld();
  const Scene& scene() const { return *scene_; }
  std::shared_ptr<const Scene> scenePtr() const { return scene_; }

  /// A capsule (segment a-b swept by a ball) containing a geometry, in the geometry's frame.
  struct Capsule {
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
    double radius = 0.0;
  };
  struct Body {  // one geometry of a link, obstacle or the object
    std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
    Pose origin;                  // in its owner's frame
    Eigen::AlignedBox3d bounds;   // local, in the geometry's own frame
    int owner = -1;               // link index, obstacle index, or -1 for the object
    Capsule capsule = {};         // contains the geometry: disjoint capsules, no contact
    bool originTurns = true;      // origin's rotation is not the identity (composeInto)
  };
  std::vector<Body> linkBodies, obstacleBodies, objectBodies;
  std::vector<Pose> obstaclePoses;          // world pose of each obstacle body
  std::vector<Eigen::AlignedBox3d> obstacleWorldBounds;
  std::vector<std::pair<int, int>> selfPairs;  // linkBodies index pairs, cheapest first
  std::vector<std::pair<int, int>> envPairs;   // (linkBody, obstacleBody) pairs that can change
  /// envPairs[begin, end): one link body against the bodies of one obstacle, within `bounds` (the
  /// world box of those bodies). A link box clear of it is clear of each of them by as much.
  struct EnvGroup {
    int begin, end;
    Eigen::AlignedBox3d bounds;
  };
  std::vector<EnvGroup> envGroups;
  std::vector<EnvGroup> obstacleGroups;        // obstacleBodies[begin, end) of one obstacle
  std::vector<std::string> warnings;           // e.g. a fixed base link touching the floor
  std::vector<bool> gripperBody;               // per linkBody: may touch the object when grasped
  std::vector<bool> linkHasBodies;             // per link
  // Lever arms of pairs for certificates (m per rad, 1 per m, per variable): a pair's gap can
  // shrink by at most arms . |dq| when the robot moves by dq. Only the joints between the two
  // bodies' frames (envFrame, heldFrame, selfFrames) count for a pair on the robot; a held
  // object's arms are base + reach * rot, with `reach` how far its points are from the end
  // effector's frame under the grasp.
  std::vector<VectorX> bodyArms;                   // per linkBody, against anything static
  std::vector<VectorX> selfArms;                   // per selfPairs entry
  std::vector<VectorX> heldBase, heldRot;          // per linkBody, against the held object
  VectorX heldWorldBase, heldWorldRot;             // the held object against the obstacles
  /// The arms above as rows, in this order: bodyArms, selfArms (the robot's rows, robotArmRows()
  /// of them), then heldBase, heldRot, heldWorldBase, heldWorldRot. A check's pair shrinks are
  /// one matrix-vector product with it (the held rows too when nothing is held: splitting the
  /// product costs more than they do).
  Eigen::MatrixXd armRows;
  Eigen::Index robotArmRows() const { return static_cast<Eigen::Index>(linkBodies.size() + selfPairs.size()); }
  Eigen::Index selfArmRow(std::size_t pair) const { return static_cast<Eigen::Index>(linkBodies.size() + pair); }
  Eigen::Index heldBaseRow(std::size_t body) const { return robotArmRows() + static_cast<Eigen::Index>(body); }
  Eigen::Index heldRotRow(std::size_t body) const { return heldBaseRow(linkBodies.size() + body); }
  Eigen::Index heldWorldBaseRow() const { return heldRotRow(linkBodies.size()); }
  Eigen::Index heldWorldRotRow() const { return heldWorldBaseRow() + 1; }
  std::vector<double> objectBodyReach;             // per objectBody: farthest point from the object frame
  // The local model of a certificate (CollisionContext::certifiedValid): when one body of a pair
  // is fixed to the pair's common ancestor, the other's points move in its frame by at most
  // v t + rho S t^2 in t steps, v their speed at the checked state, S the pair's arms . |dq| and
  // rho = rotations . |dq| over the joints between (each entry of the Hessian of a point's position
  // is at most a lever arm, and vanishes unless a rotation lies above). Not used with a floating
  // joint, whose Euler-angle rates break that bound. Across a unit axis n fixed to the anchor,
  // the points move by at most their speed across n times t, plus rho_n S t^2 + rho^2 S t^3 / 6:
  // rho_n sums |n x turn| over the turning joints between (a joint turning about n moves no point
  // across it at second order), and the cubic term covers their axes tilting as t grows.
  struct LocalMotion {
    int moving = -1;   // which of the pair moves in the other's frame (0 first, 1 second), -1 none
    VectorX rotations; // per variable: rotations of the joints between (|mimic scale|)
    std::vector<int> turning;  // the joints between that turn the moving side
  };
  std::vector<double> bodyReach;                   // per linkBody: farthest point from its link's frame
  /// A frame a link body's occupied space moves with, and how far from its origin that space
  /// reaches. A body of revolution about the axis of the joint that turns its link (a cylinder on
  /// that axis, a sphere centred on it) fills the same space at every angle of that joint, so it
  /// moves with the link above as well, without that joint's lever arm: a UR wrist's cylinders.
  struct BodyFrame {
    int link = 0;
    double reach = 0.0;
  };
  std::vector<BodyFrame> envFrame;                 // per linkBody, against anything static
  std::vector<BodyFrame> heldFrame;                // per linkBody, against the held object
  std::vector<std::pair<BodyFrame, BodyFrame>> selfFrames;  // per selfPairs entry
  std::vector<LocalMotion> bodyLocal;              // per linkBody: (world, body)
  std::vector<LocalMotion> selfLocal;              // per selfPairs entry: (first, second)
  std::vector<LocalMotion> heldLocal;              // per linkBody: (held object, body)
  LocalMotion heldWorldLocal;                      // (world, held object)
  bool localModel = false;

private:
  std::shared_ptr<const Scene> scene_;
};

/// Counters of one context (the paper's "collision checks" statistic is `checks`).
struct CollisionCounters {
  std::uint64_t checks = 0;        // configuration validity checks
  std::uint64_t narrowPhase = 0;   // fcl::collide calls after AABB and capsule culling
  std::uint64_t capsuleCulled = 0; // pairs whose boxes overlap but bounding capsules do not
  std::uint64_t distanceQueries = 0;  // fcl::distance calls refining a certificate
  std::uint64_t certifiedStates = 0;  // motion states proven free by a certificate, not checked
};

/// How far a free state's certificate reaches along a motion, in steps of it, each way.
struct Certificate {
  double forward = 0.0, backward = 0.0;
};

/// Squared distance between segments p1-q1 and p2-q2 (either may be a point).
double segmentDistanceSquared(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

/// Largest separation of two oriented boxes (local bounds `a`, `b` placed by `ta`, `tb`) along the
/// 15 axes of the separating-axis test: a lower bound of the distance between anything the boxes
/// contain, exact when the closest features are a face and anything, or two edges; <= 0 when the
/// boxes overlap. `axis` (when given) receives that axis, a world unit vector. Certificates follow
/// the same axes (CollisionContext::certifiedValid).
double boxSeparation(const Eigen::AlignedBox3d& a, const Pose& ta, const Eigen::AlignedBox3d& b, const Pose& tb,
                     Vec3* axis = nullptr);

/// Per-thread mutable collision state: FCL objects, kinematic buffers, counters.
class CollisionContext {
public:
  explicit CollisionContext(const CollisionWorld& world);
  ~CollisionContext();
  CollisionContext(const CollisionContext&) = delete;
  CollisionContext& operator=(const CollisionContext&) = delete;

  const CollisionWorld& world() const { return world_; }
  const Scene& scene() const { return world_.scene(); }

  /// Full validity: robot self + robot/obstacles + everything involving the object. One check.
  bool valid(const VectorX& q, const ObjectState& object);
  /// Robot alone among the static obstacles (self-collision included). One check.
  bool robotValid(const VectorX& q);
  /// Only the pairs involving the object (object/robot, object/obstacles). One check.
  bool objectValid(const VectorX& q, const ObjectState& object);
  /// Validity under `scope`, with a certificate when q is free: every q + t * step with
  /// -certificate.backward < t < certificate.forward (both in [0, cap]) is free for the same pairs.
  /// Each way it is the smallest over pairs of how many steps their gap lasts: gap / (pair arms .
  /// |step|), or longer where the pair's local model (CollisionWorld::LocalMotion) bounds its
  /// motion at q, overall or across an axis separating its boxes (there, a side moving away lasts
  /// longer ahead than behind). Gaps come from world boxes and capsules, then, for the pairs that
  /// would otherwise hold it below `cap`, from the separating axes of the geometries' oriented
  /// bounds and (primitives other than two boxes) fcl::distance. One check.
  bool certifiedValid(const VectorX& q, const ObjectState& object, CheckScope scope, const VectorX& step, double cap,
                      Certificate& certificate);

  /// The link pairs among `pairs` whose geometries (scene link shapes included) touch at q,
  /// whatever the pair lists say: how `regrasp disable-pairs` tells which pairs can collide.
  /// Not counted as a check.
  std::vector<std::pair<int, int>> collidingLinkPairs(const VectorX& q, const std::vector<std::pair<int, int>>& pairs);

  /// Human-readable name of the last colliding pair ("link forearm vs obstacle wall").
  const std::string& lastCollision() const { return lastCollision_; }
  /// Kinematics of the last checked configuration.
  const KinematicsData& kinematics() const { return kin_; }
  KinematicsData& kinematics() { return kin_; }
  CollisionCounters counters;

private:
  void updateRobot(const VectorX& q);
  bool robotPairsFree();
  bool objectPairsFree(const ObjectState& object);
  /// The local model of a pair: its LocalMotion (nullptr: none) and the two links (the root: the
  /// world) whose frames its bodies lie within `reach` of.
  struct PairMotion {
    const CollisionWorld::LocalMotion* local = nullptr;
    int first = 0;
    double firstReach = 0.0;
    int second = 0;
    double secondReach = 0.0;
    bool aIsSecond = false;  // the pair's first body (pairFree's a) is the second side here
  };
  /// Pair (a, b) free; while certifying, a pair whose gap bound over `shrink` (how much its gap
  /// can shrink per step, 0 when it cannot change) is below steps_ is added to pending_. The
  /// local model is evaluated only for a pair whose lever arms alone would limit the certificate.
  bool pairFree(int kindA, int a, const Eigen::AlignedBox3d& boxA, int kindB, int b,
                const Eigen::AlignedBox3d& boxB, double shrink, const PairMotion& motion);
  /// pairFree past its box test: boxes that overlap, or whose gap (squared) is below `need`.
  bool closePairFree(int kindA, int a, int kindB, int b, bool overlap, double gap2, double need, double shrink,
                     const PairMotion& motion);
  /// A pair's local model at this state: the moving side's velocity field in the anchor's frame.
  struct LocalRate {
    double speed = -1.0;  // v: how fast (m per step) its points move; -1 when the model does not apply
    double rho = 0.0;
    Vec3 linear = Vec3::Zero(), angular = Vec3::Zero();  // of the moving link's frame, per step
    double reach = 0.0;   // of the moving side's points from that frame
    bool movingIsA = false;  // the moving side is the pair's first body (pairFree's a)
    const std::vector<int>* turning = nullptr;  // LocalMotion::turning
    int movingLink = 0, anchorLink = 0;         // the links whose frames the two sides lie in
  };
  LocalRate localModel(const PairMotion& motion) const;
  /// How the moving side's points accelerate in the other side's frame at the checked state,
  /// per step squared (the links' accelerations are computed once per check, when first asked).
  RelativeAcceleration relativeAcceleration(const LocalRate& rate);
  /// How much pair gaps can shrink per step (CollisionWorld::armRows . |dq|), by row; 0 when not certifying.
  double shrink(Eigen::Index row) const { return steps_ > 0.0 ? shrinks_[row] : 0.0; }
  /// Boxes apart and, while certifying, at least `need` apart (then the pair cannot lower the
  /// certificate); `overlap` and the squared gap (0 when they overlap) for the closer tests.
  static bool boxesApart(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double need, bool& overlap,
                         double& gap2);
  /// A group of pairs whose boxes are all at least as far apart as `box` and `bounds`: each pair
  /// would end on its box test (boxesApart) for a shrink of `shrink`.
  bool groupClear(const Eigen::AlignedBox3d& box, const Eigen::AlignedBox3d& bounds, double shrink) const;
  const CollisionWorld& world_;
  KinematicsData kin_;
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> linkObjects_, obstacleObjects_,
      objectObjects_;
  std::vector<Eigen::AlignedBox3d> linkWorldBounds_, objectWorldBounds_;
  std::string lastCollision_;
  double steps_ = 0.0;              // the certificate asked for; 0 when not certifying
  VectorX absStep_;                 // |dq| of one step while certifying
  VectorX shrinks_;                 // armRows . absStep_ while certifying
  std::array<std::pair<VectorX, VectorX>, 3> recentSteps_;  // earlier (absStep_, shrinks_)
  std::size_t recentNext_ = 0;      // the slot the next new step takes
  bool local_ = false;              // the local model applies to this check
  std::vector<Vec3> linkAngular_, linkLinear_;  // link velocities for one step
  std::vector<Vec3> jointTurns_;                // per joint: the rotation it adds in one step
  const VectorX* step_ = nullptr;               // dq of one step while certifying
  std::vector<Vec3> linkAngularAcc_, linkLinearAcc_;  // link accelerations along it, once asked for
  bool accelerations_ = false;                  // they are this check's
  struct Pending {                  // a pair whose gap bound holds the certificate below steps_
    const fcl::CollisionObject<double>* a;
    const fcl::CollisionObject<double>* b;
    const Eigen::AlignedBox3d* boundsA;  // local bounds of the two geometries
    const Eigen::AlignedBox3d* boundsB;
    double shrink, quad, gap;
    LocalRate rate;
    double steps;                   // lasts(): how long the pair stays apart both ways
    double forward, backward;       // steps its boxes stay apart along a separating axis, each way
    bool boxed;                     // gap is already at least the boxes' separation
    bool refine;                    // worth an fcl::distance call
    double gapLasts() const;        // steps the gap lasts (gapSteps), whatever the way
    double lasts() const;           // steps both ways: the longer of gapLasts and the shorter way
    double lastsForward() const;    // steps along +step: the longer of gapLasts and forward
    double lastsBackward() const;   // likewise along -step
  };
  /// Raises p's gap to its boxes' separation and sets how long that lasts each way.
  void separatingAxes(Pending& p);
  std::vector<Pending> pending_;
  std::vector<double> bodyShrink_;  // per linkBody, for the pairs being checked
  std::vector<PairMotion> bodyMotion_;  // per linkBody, likewise
};

}  // namespace regrasp
