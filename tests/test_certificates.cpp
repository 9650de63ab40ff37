// Certificates of free states (CollisionContext::certifiedValid): the lever arms bound how far
// points move, states within a certificate are free, and segment checks that skip the states
// certificates prove free reach the verdict of checking every state.
#include <fcl/geometry/collision_geometry.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "regrasp/collision.h"
#include "regrasp/kinematics.h"
#include "regrasp/motion.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

const char* const kScenes[] = {"cage", "mulgp", "mobm", "kr5"};
// Scenes of primitives: the KR5's links are convex pieces of meshes, whose gaps are not refined
// (CollisionContext::certifiedValid), so its certificates stay near zero.
const char* const kPrimitiveScenes[] = {"cage", "mulgp", "mobm"};

std::shared_ptr<const Scene> bundled(const std::string& name) {
  if (name == "kr5" && !exists("/usr/share/doc/dart/data/urdf/KR5/KR5 sixx R650.urdf")) return nullptr;
  return loadScene(sourcePath("scenes/" + name + "/scene.yaml"));
}

// The held object's pose in the tool frame for the middle of grasp domain g.
Pose heldPose(const Scene& s, int g) {
  const auto& chain = s.grasps[g].chain;
  VectorX p(chain.dimension());
  for (int i = 0; i < p.size(); ++i) p[i] = 0.5 * (chain.joints[i].lower + chain.joints[i].upper);
  return s.grasps[g].eeInObject(p).inverse();
}

std::vector<Vec3> corners(const Pose& t, const Eigen::AlignedBox3d& b) {
  std::vector<Vec3> out;
  for (int c = 0; c < 8; ++c) out.push_back(t * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

// The corners of link body i's box placed as at `ka`, carried from there by link `frame` to its
// pose in `k`: how the certificates take a body to move (CollisionWorld::BodyFrame).
std::vector<Vec3> carriedCorners(const CollisionWorld& world, const KinematicsData& ka, const KinematicsData& k,
                                 int frame, int i) {
  const auto& body = world.linkBodies[static_cast<std::size_t>(i)];
  const Pose carry = k.linkPoses[frame] * ka.linkPoses[frame].inverse();
  return corners(carry * ka.linkPoses[body.owner] * body.origin, body.bounds);
}

class Certificates : public ::testing::TestWithParam<const char*> {};
// A scene of primitives with two contexts: `ctx` certifies, `plain` checks state by state.
class CertifiedMotions : public ::testing::TestWithParam<const char*> {
protected:
  void SetUp() override {
    scene = bundled(GetParam());
    ASSERT_TRUE(scene);
    world = std::make_unique<CollisionWorld>(scene);
    ctx = std::make_unique<CollisionContext>(*world);
    plain = std::make_unique<CollisionContext>(*world);
    metric = std::make_unique<MotionMetric>(*scene);
    resting = scene->placements[scene->start.domain].objectPose(scene->start.params);
  }
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<CollisionWorld> world;
  std::unique_ptr<CollisionContext> ctx, plain;
  std::unique_ptr<MotionMetric> metric;
  Pose resting = Pose::Identity();
};

}  // namespace

TEST_P(Certificates, ArmRowsAreTheArmsTheTestsBelowBound) {
  // Checks take every shrink from CollisionWorld::armRows; the bounds below are proven for the
  // per-pair vectors, so each row must be its vector.
  auto scene = bundled(GetParam());
  if (!scene) GTEST_SKIP() << "dart-doc's KR5 URDF not installed (apt-get install dart-doc); skipping";
  const CollisionWorld world(scene);
  auto same = [&](Eigen::Index row, const VectorX& arms, const std::string& what) {
    EXPECT_EQ(world.armRows.row(row).transpose(), arms) << what;
  };
  for (std::size_t i = 0; i < world.linkBodies.size(); ++i) {
    same(static_cast<Eigen::Index>(i), world.bodyArms[i], "body " + std::to_string(i));
    same(world.heldBaseRow(i), world.heldBase[i], "held base " + std::to_string(i));
    same(world.heldRotRow(i), world.heldRot[i], "held rot " + std::to_string(i));
  }
  for (std::size_t p = 0; p < world.selfPairs.size(); ++p) same(world.selfArmRow(p), world.selfArms[p], "self pair");
  same(world.heldWorldBaseRow(), world.heldWorldBase, "held object, world base");
  same(world.heldWorldRotRow(), world.heldWorldRot, "held object, world rot");
  EXPECT_EQ(world.armRows.rows(), world.heldWorldRotRow() + 1);
}

TEST_P(Certificates, BodiesOfRevolutionFillTheSameSpaceCarriedByTheLinkAbove) {
  // A body that moves with a frame other than its link's (CollisionWorld::BodyFrame) is a
  // cylinder or a sphere on the axis of every joint between: placed by its own link, it is the
  // same body as carried by the frame, turned about its own axis at most.
  auto scene = bundled(GetParam());
  if (!scene) GTEST_SKIP() << "dart-doc's KR5 URDF not installed (apt-get install dart-doc); skipping";
  const CollisionWorld world(scene);
  const RobotModel& m = scene->robot;
  std::vector<std::pair<int, CollisionWorld::BodyFrame>> moved;  // (body, frame above its link)
  for (std::size_t i = 0; i < world.linkBodies.size(); ++i)
    for (const auto* f : {&world.envFrame[i], &world.heldFrame[i]})
      if (f->link != world.linkBodies[i].owner) moved.emplace_back(static_cast<int>(i), *f);
  for (std::size_t p = 0; p < world.selfPairs.size(); ++p) {
    const auto [i, j] = world.selfPairs[p];
    const auto& [fi, fj] = world.selfFrames[p];
    if (fi.link != world.linkBodies[i].owner) moved.emplace_back(i, fi);
    if (fj.link != world.linkBodies[j].owner) moved.emplace_back(j, fj);
  }
  KinematicsData ka(m), kb(m);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const VectorX a = uniformConfig(m, rng), b = uniformConfig(m, rng);
    forwardKinematics(m, scene->robotBase, a, ka);
    forwardKinematics(m, scene->robotBase, b, kb);
    for (const auto& [i, frame] : moved) {
      const auto& body = world.linkBodies[static_cast<std::size_t>(i)];
      const auto type = body.geometry->getNodeType();
      ASSERT_TRUE(type == fcl::GEOM_CYLINDER || type == fcl::GEOM_SPHERE) << "body " << i;
      const Pose own = kb.linkPoses[body.owner] * body.origin;
      const Pose carried = kb.linkPoses[frame.link] * ka.linkPoses[frame.link].inverse() * ka.linkPoses[body.owner] * body.origin;
      const Pose turn = carried.inverse() * own;
      EXPECT_LT(turn.translation().norm(), 1e-9) << "body " << i << ", trial " << trial;
      if (type == fcl::GEOM_CYLINDER) {
        EXPECT_LT((turn.linear() * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-9) << "body " << i << ", trial " << trial;
      }
      for (const Vec3& c : corners(carried, body.bounds))  // the box, however turned, within the reach
        EXPECT_LE((c - kb.linkPoses[frame.link].translation()).norm(), frame.reach + 1e-9) << "body " << i;
    }
  }
  if (std::string(GetParam()) == "kr5") return;  // convex pieces of meshes: no body of revolution
  // The UR-like arm of the other scenes: its wrists' cylinders are on their joints' axes.
  auto linkOf = [&](const char* name) {
    for (std::size_t l = 0; l < m.links().size(); ++l)
      if (m.links()[l].name == name) return static_cast<int>(l);
    return -1;
  };
  for (const char* wrist : {"wrist_1_link", "wrist_2_link", "wrist_3_link"}) {
    bool found = false;
    for (std::size_t i = 0; i < world.linkBodies.size(); ++i)
      if (world.linkBodies[i].owner == linkOf(wrist)) {
        found = true;
        EXPECT_NE(world.envFrame[i].link, linkOf(wrist)) << wrist;
      }
    EXPECT_TRUE(found) << wrist;
  }
  for (std::size_t i = 0; i < world.linkBodies.size(); ++i)
    if (world.linkBodies[i].owner == linkOf("forearm_link") || world.linkBodies[i].owner == linkOf("gripper_palm")) {
      EXPECT_EQ(world.envFrame[i].link, world.linkBodies[i].owner) << "body " << i << " is no body of revolution";
    }
}

TEST_P(Certificates, ArmsBoundHowFarPointsMoveAndGapsChange) {
  auto scene = bundled(GetParam());
  if (!scene) GTEST_SKIP() << "dart-doc's KR5 URDF not installed (apt-get install dart-doc); skipping";
  const CollisionWorld world(scene);
  const RobotModel& m = scene->robot;
  KinematicsData ka(m), kb(m);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  double tightest = 0.0;  // largest ratio of a measured change to its bound
  for (int trial = 0; trial < 300; ++trial) {
    const VectorX a = uniformConfig(m, rng);
    VectorX dq(m.dof());
    for (int i = 0; i < m.dof(); ++i) dq[i] = 0.02 * n(rng);
    const VectorX b = a + dq;
    forwardKinematics(m, scene->robotBase, a, ka);
    forwardKinematics(m, scene->robotBase, b, kb);
    const VectorX step = dq.cwiseAbs();
    auto bodyCorners = [&](const KinematicsData& k, int i, const CollisionWorld::BodyFrame& frame) {
      return carriedCorners(world, ka, k, frame.link, i);
    };
    auto check = [&](double change, double bound, const std::string& what) {
      EXPECT_LE(change, bound + 1e-9) << what << ", trial " << trial;
      if (bound > 1e-6) tightest = std::max(tightest, change / bound);
    };
    for (std::size_t i = 0; i < world.linkBodies.size(); ++i) {
      const auto& f = world.envFrame[i];
      const auto pa = bodyCorners(ka, static_cast<int>(i), f), pb = bodyCorners(kb, static_cast<int>(i), f);
      for (int c = 0; c < 8; ++c) check((pb[c] - pa[c]).norm(), world.bodyArms[i].dot(step), "body " + std::to_string(i));
    }
    for (std::size_t p = 0; p < world.selfPairs.size(); ++p) {
      const auto [i, j] = world.selfPairs[p];
      const auto& [fi, fj] = world.selfFrames[p];
      const auto ia = bodyCorners(ka, i, fi), ib = bodyCorners(kb, i, fi), ja = bodyCorners(ka, j, fj),
                 jb = bodyCorners(kb, j, fj);
      for (int c = 0; c < 8; ++c)
        for (int d = 0; d < 8; ++d)
          check(std::abs((ib[c] - jb[d]).norm() - (ia[c] - ja[d]).norm()), world.selfArms[p].dot(step),
                "self pair " + std::to_string(p));
    }
    // A held object (the first grasp domain's middle) against the world and each link body.
    const Pose held = scene->tool * heldPose(*scene, 0);
    double reach = 0.0;
    for (double r : world.objectBodyReach) reach = std::max(reach, held.translation().norm() + r);
    std::vector<Vec3> oa, ob;
    for (const auto& body : world.objectBodies) {
      for (const Vec3& p : corners(ka.linkPoses[scene->endEffector] * held * body.origin, body.bounds)) oa.push_back(p);
      for (const Vec3& p : corners(kb.linkPoses[scene->endEffector] * held * body.origin, body.bounds)) ob.push_back(p);
    }
    for (std::size_t c = 0; c < oa.size(); ++c)
      check((ob[c] - oa[c]).norm(), world.heldWorldBase.dot(step) + reach * world.heldWorldRot.dot(step), "held object");
    for (std::size_t i = 0; i < world.linkBodies.size(); ++i) {
      const auto& f = world.heldFrame[i];
      const auto la = bodyCorners(ka, static_cast<int>(i), f), lb = bodyCorners(kb, static_cast<int>(i), f);
      const double bound = world.heldBase[i].dot(step) + reach * world.heldRot[i].dot(step);
      for (std::size_t c = 0; c < oa.size(); ++c)
        for (int d = 0; d < 8; ++d)
          check(std::abs((ob[c] - lb[d]).norm() - (oa[c] - la[d]).norm()), bound, "held object vs body " + std::to_string(i));
    }
  }
  // Not vacuous: some measured change comes within a factor 2 of its bound.
  EXPECT_GT(tightest, 0.5);
}

TEST_P(Certificates, LocalModelBoundsHowFarPointsMove) {
  // Where one body of a pair is fixed to their common ancestor, the other's corners move in its
  // frame by at most v t + rho S t^2 after t steps dq: v from the link velocities at the start,
  // S the pair's arms . |dq|, rho the rotations between them . |dq|. Across a unit axis n fixed
  // to the anchor, a corner leaves its first-order course by at most rho_n S t^2 + rho^2 S t^3 / 6,
  // rho_n summing |n x turn| over the turning joints between. Every kind of pair: links against
  // the world, self pairs, a held object against the world and against each link.
  auto scene = bundled(GetParam());
  if (!scene) GTEST_SKIP() << "dart-doc's KR5 URDF not installed (apt-get install dart-doc); skipping";
  const CollisionWorld world(scene);
  ASSERT_TRUE(world.localModel);
  const RobotModel& m = scene->robot;
  KinematicsData ka(m), kb(m);
  std::vector<Vec3> angular, linear, turns, angularAcc, linearAcc;
  std::mt19937_64 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  const int ee = scene->endEffector;
  const Pose held = scene->tool * heldPose(*scene, 0);
  double heldReach = 0.0;
  for (double r : world.objectBodyReach) heldReach = std::max(heldReach, held.translation().norm() + r);
  // A side of a pair: link body `body` moving with `frame`, or the held object (-1), or none (-2).
  struct Side {
    int body;
    CollisionWorld::BodyFrame frame;
  };
  const Side heldSide{-1, {ee, heldReach}}, worldSide{-2, {0, 0.0}};
  // Its corners in the world, carried from `ka` to `k` as the certificates take them.
  auto sideCorners = [&](const KinematicsData& k, const Side& side) {
    std::vector<Vec3> out;
    if (side.body >= 0) return carriedCorners(world, ka, k, side.frame.link, side.body);
    if (side.body == -1)
      for (const auto& b : world.objectBodies)
        for (const Vec3& p : corners(k.linkPoses[ee] * held * b.origin, b.bounds)) out.push_back(p);
    return out;
  };
  double tightest = 0.0, tightestAcross = 0.0;
  int tighter = 0, cases = 0, kinds[4] = {0, 0, 0, 0};  // where the model bounds below the lever arms
  int axes = 0, tighterAcross = 0;  // where the bound across n is below rho S t^2
  double tightestExact = 0.0;
  int tighterExact = 0;  // where the exact second order and the cubic rest are below rho S t^2
  for (int trial = 0; trial < 100; ++trial) {
    const VectorX a = uniformConfig(m, rng);
    VectorX dq(m.dof());
    for (int i = 0; i < m.dof(); ++i) dq[i] = 0.004 * n(rng);
    const VectorX step = dq.cwiseAbs();
    forwardKinematics(m, scene->robotBase, a, ka);
    linkVelocities(m, ka, dq, angular, linear, &turns);
    ASSERT_TRUE(linkAccelerations(m, ka, dq, angular, angularAcc, linearAcc));
    // Axes fixed to the anchor (given in the world at the start): the vertical, about which arms
    // and mobile bases turn, and two random ones.
    std::vector<Vec3> across{Vec3::UnitZ()};
    for (int k = 0; k < 2; ++k) across.push_back(Vec3(n(rng), n(rng), n(rng)).normalized());
    for (double t : {1.0, 3.0, 10.0, 30.0}) {
      forwardKinematics(m, scene->robotBase, a + t * dq, kb);
      auto check = [&](int kind, const CollisionWorld::LocalMotion& local, const Side& first, const Side& second,
                       double S) {
        if (local.moving < 0) return;
        ++kinds[kind];
        const Side& moving = local.moving == 0 ? first : second;
        const Side& anchor = local.moving == 0 ? second : first;
        const int lm = moving.frame.link, la = anchor.frame.link;
        const double reach = moving.frame.reach;
        const Vec3 d = ka.linkPoses[lm].translation() - ka.linkPoses[la].translation();
        const double v = (linear[lm] - linear[la] - angular[la].cross(d)).norm() + (angular[lm] - angular[la]).norm() * reach;
        const double bound = v * t + local.rotations.dot(step) * S * t * t;
        ++cases;
        tighter += bound < S * t;
        const auto pa = sideCorners(ka, moving), pb = sideCorners(kb, moving);
        const Vec3 linearRate = linear[lm] - linear[la] - angular[la].cross(d), angularRate = angular[lm] - angular[la];
        const double rho = local.rotations.dot(step);
        const RelativeAcceleration acc(ka, angular, linear, angularAcc, linearAcc, lm, la);
        for (std::size_t c = 0; c < pa.size(); ++c) {
          const Vec3 shift = kb.linkPoses[la].inverse() * pb[c] - ka.linkPoses[la].inverse() * pa[c];  // anchor frame
          const double moved = shift.norm();
          EXPECT_LE(moved, bound + 1e-9) << "kind " << kind << ", trial " << trial << ", t = " << t;
          if (bound > 1e-6) tightest = std::max(tightest, moved / bound);
          const Vec3 velocity = linearRate + angularRate.cross(pa[c] - ka.linkPoses[lm].translation());  // world
          for (const Vec3& axis : across) {
            double rhoAcross = 0.0;
            for (int j : local.turning) rhoAcross += axis.cross(turns[j]).norm();
            const double acrossBound = rhoAcross * S * t * t + rho * rho * S * t * t * t / 6.0;
            const double offCourse = (ka.linkPoses[la].linear().transpose() * axis).dot(shift) - t * axis.dot(velocity);
            const double deviation = std::abs(offCourse);
            EXPECT_LE(deviation, acrossBound + 1e-9) << "kind " << kind << ", trial " << trial << ", t = " << t;
            if (acrossBound > 1e-6) tightestAcross = std::max(tightestAcross, deviation / acrossBound);
            // Second order exact at the start: the rest is at most rho^2 S t^3 / 2.
            const Vec3 r = pa[c] - ka.linkPoses[lm].translation();
            EXPECT_LE(r.norm(), reach + 1e-9);
            for (const Vec3& n : {axis, Vec3(-axis)})  // what the certificates take for the side's points
              EXPECT_LE(n.dot(acc.at(r)), acc.largestAlong(n, reach) + 1e-12);
            const double exactBound = 0.5 * rho * rho * S * t * t * t;
            const double third = std::abs(offCourse - 0.5 * t * t * axis.dot(acc.at(r)));
            EXPECT_LE(third, exactBound + 1e-9) << "kind " << kind << ", trial " << trial << ", t = " << t;
            if (exactBound > 1e-6) tightestExact = std::max(tightestExact, third / exactBound);
            tighterExact += std::abs(0.5 * axis.dot(acc.at(r))) + 0.5 * rho * rho * S * t < rho * S;
            ++axes;
            tighterAcross += acrossBound < rho * S * t * t;
          }
        }
      };
      for (std::size_t i = 0; i < world.linkBodies.size(); ++i) {
        const int b = static_cast<int>(i);
        check(0, world.bodyLocal[i], worldSide, Side{b, world.envFrame[i]}, world.bodyArms[i].dot(step));
        check(1, world.heldLocal[i], heldSide, Side{b, world.heldFrame[i]},
              world.heldBase[i].dot(step) + heldReach * world.heldRot[i].dot(step));
      }
      for (std::size_t p = 0; p < world.selfPairs.size(); ++p)
        check(2, world.selfLocal[p], Side{world.selfPairs[p].first, world.selfFrames[p].first},
              Side{world.selfPairs[p].second, world.selfFrames[p].second}, world.selfArms[p].dot(step));
      check(3, world.heldWorldLocal, worldSide, heldSide,
            world.heldWorldBase.dot(step) + heldReach * world.heldWorldRot.dot(step));
    }
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(kinds[k], 0) << "no pair of kind " << k << " has a local model";
  EXPECT_GT(tightest, 0.5);        // not vacuous: some motion comes within 2x of its bound
  EXPECT_GT(tighter, cases / 4);   // and the model is often the tighter bound
  EXPECT_GT(tightestAcross, 0.3) << "the bound across an axis, at its tightest";
  EXPECT_GT(tighterAcross, axes / 10) << "bounds across an axis below rho S t^2";
  EXPECT_GT(tightestExact, 0.05) << "the third-order rest, at its tightest";
  EXPECT_GT(tighterExact, axes / 2) << "exact second-order bounds below rho S t^2";
  std::printf("[ %s ] across an axis: %d of %d bounds below rho S t^2, tightest at %.2f of its bound; exact second "
              "order: %d below, the rest at most %.2f of its bound\n",
              GetParam(), tighterAcross, axes, tightestAcross, tighterExact, tightestExact);
}

TEST_P(CertifiedMotions, StatesWithinACertificateAreFree) {
  const RobotModel& m = scene->robot;
  const std::vector<std::pair<ObjectState, CheckScope>> cases{
      {ObjectState::absent(), CheckScope::RobotOnly},
      {ObjectState::placed(resting), CheckScope::Full},
      {ObjectState::placed(resting), CheckScope::ObjectOnly},
      {ObjectState::grasped(heldPose(*scene, 0)), CheckScope::Full},
      {ObjectState::grasped(heldPose(*scene, 0)), CheckScope::ObjectOnly}};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int certified = 0, wide = 0, lopsided = 0, blockedFarther = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const auto& [object, scope] = cases[trial % cases.size()];
    const VectorX q = uniformConfig(m, rng);
    // A step in a random direction moving no point more than 1 cm, as a motion's sub-step does.
    VectorX dir(m.dof());
    for (int i = 0; i < m.dof(); ++i) dir[i] = u(rng);
    const bool carrying = object.kind == ObjectState::Kind::Grasped;
    dir *= 0.01 / metric->displacementBound(VectorX::Zero(m.dof()), dir, carrying);
    Certificate c;
    if (!ctx->certifiedValid(q, object, scope, dir, 40.0, c)) continue;
    EXPECT_LE(c.forward, 40.0);
    EXPECT_LE(c.backward, 40.0);
    ++certified;
    wide += std::min(c.forward, c.backward) >= 3.0;
    lopsided += std::max(c.forward, c.backward) >= 2.0 * std::min(c.forward, c.backward) + 1.0;
    for (int k = 0; k < 12; ++k) {
      const double f = k < 2 ? 1.0 - 1e-9 : std::abs(u(rng));
      const double t = k % 2 == 0 ? f * c.forward : -f * c.backward;
      const VectorX p = q + t * dir;
      EXPECT_TRUE(stateValid(*plain, p, object, scope))
          << GetParam() << ", trial " << trial << ": t = " << t << " of " << c.forward << " ahead and " << c.backward
          << " behind, " << plain->lastCollision();
    }
    // Not vacuous: the samples run into obstacles past their certificate.
    for (double t : {3.0 * c.forward + 1.0, -3.0 * c.backward - 1.0})
      blockedFarther += !stateValid(*plain, q + t * dir, object, scope);
  }
  EXPECT_GT(certified, 300);
  EXPECT_GT(wide, certified / 10) << "certificates of 3 steps or more";
  EXPECT_GT(lopsided, 0) << "certificates that reach twice as far one way as the other";
  EXPECT_GT(blockedFarther, 10);
  EXPECT_GT(ctx->counters.distanceQueries, 0u);
}

TEST_P(CertifiedMotions, CertificatesEndBeforeTheFirstContact) {
  // Along a random straight motion from a free state, the first contact found by stepping (then
  // bisecting to a thousandth of a step) bounds where the certificate may reach: a bound that
  // missed how the motion curves towards an obstacle would reach past it.
  const RobotModel& m = scene->robot;
  const std::vector<std::pair<ObjectState, CheckScope>> cases{
      {ObjectState::absent(), CheckScope::RobotOnly},
      {ObjectState::placed(resting), CheckScope::Full},
      {ObjectState::grasped(heldPose(*scene, 0)), CheckScope::Full}};
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kCap = 40.0;
  int contacts = 0, close = 0;
  auto direction = [&](const ObjectState& object) {  // moving no point more than 1 cm
    VectorX dir(m.dof());
    for (int i = 0; i < m.dof(); ++i) dir[i] = u(rng);
    return VectorX(dir * (0.01 / metric->displacementBound(VectorX::Zero(m.dof()), dir,
                                                             object.kind == ObjectState::Kind::Grasped)));
  };
  // The first contact along q + t dir, 0 < t <= kCap, to a thousandth of a step (-1: none); the
  // last free t before it in `free`.
  auto firstContact = [&](const VectorX& q, const VectorX& dir, const ObjectState& object, CheckScope scope, double& free) {
    double hit = -1.0;
    free = 0.0;
    for (double t = 0.25; t <= kCap && hit < 0.0; t += 0.25) (stateValid(*plain, q + t * dir, object, scope) ? free : hit) = t;
    while (hit > 0.0 && hit - free > 1e-3) {
      const double t = 0.5 * (free + hit);
      (stateValid(*plain, q + t * dir, object, scope) ? free : hit) = t;
    }
    return hit;
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const auto& [object, scope] = cases[trial % cases.size()];
    VectorX q = uniformConfig(m, rng);
    if (!stateValid(*plain, q, object, scope)) continue;
    // The odd trials start a fraction of a step from a contact and leave in a new direction, where
    // how the motion curves matters most.
    if (trial % 2 == 1) {
      const VectorX towards = direction(object);
      double free = 0.0;
      if (firstContact(q, towards, object, scope, free) > 0.0) q += std::max(0.0, free - 0.3) * towards;
    }
    for (const double sign : {1.0, -1.0}) {
      const VectorX dir = sign * direction(object);
      Certificate c;
      if (!ctx->certifiedValid(q, object, scope, dir, kCap, c)) break;
      double free = 0.0;
      const double hit = firstContact(q, dir, object, scope, free);
      if (hit < 0.0) continue;
      ++contacts;
      EXPECT_LE(c.forward, hit) << GetParam() << ", trial " << trial << ": " << plain->lastCollision();
      close += c.forward > 0.5 * hit;
    }
  }
  EXPECT_GT(contacts, 50);
  EXPECT_GT(close, contacts / 20) << "certificates reaching past half the way to the contact";
  std::printf("[ %s ] %d contacts; %d certificates past half the way to them\n", GetParam(), contacts, close);
}

TEST_P(CertifiedMotions, SegmentVerdictsAreThoseOfCheckingEveryState) {
  const RobotModel& m = scene->robot;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int free = 0, blocked = 0, endsCertified = 0;
  std::uint64_t states = 0;
  for (int trial = 0; trial < 20000 && (free < 10 || blocked < 10); ++trial) {
    const ObjectState object = trial % 3 == 0   ? ObjectState::absent()
                               : trial % 3 == 1 ? ObjectState::placed(resting)
                                                : ObjectState::grasped(heldPose(*scene, 0));
    VectorX a = uniformConfig(m, rng);
    if (!plain->valid(a, object)) continue;
    // Short motions are mostly free, motions to anywhere mostly blocked.
    VectorX b = a;
    if (trial % 2 == 0) {
      b = uniformConfig(m, rng);
    } else {
      for (int i = 0; i < m.dof(); ++i) b[i] += 0.6 * u(rng);
      m.enforceBounds(b);
    }
    if (!plain->valid(b, object)) continue;
    SegmentCheck check;
    check.step = scene->planner.stepSize;
    const bool carrying = object.kind == ObjectState::Kind::Grasped;
    const int n = metric->steps(a, b, check.step, carrying);
    bool every = true;
    for (int k = 1; k < n && every; ++k) every = plain->valid(m.interpolate(a, b, double(k) / n), object);
    const auto before = ctx->counters.checks;
    EXPECT_EQ(segmentValid(*ctx, *metric, a, b, object, check), every) << GetParam() << ", trial " << trial;
    (every ? free : blocked) += 1;
    if (every) {
      states += n - 1;
      EXPECT_LE(ctx->counters.checks - before, static_cast<std::uint64_t>(n - 1));
    }
    // The same walk after both ends are checked as its ends (BisectionWalk::checkEnd, as the
    // connection planner checks a query's start and its escape configurations).
    BisectionWalk walk(m, a, b, n);
    EXPECT_TRUE(walk.checkEnd(*ctx, object, CheckScope::Full, false));
    EXPECT_TRUE(walk.checkEnd(*ctx, object, CheckScope::Full, true));
    endsCertified += (n - 1) - walk.unknown();
    bool walked = true;
    for (bool f = true; walked && walk.checkNext(*ctx, object, CheckScope::Full, f);) walked = f;
    EXPECT_EQ(walked, every) << GetParam() << ", trial " << trial << " (ends checked first)";
  }
  EXPECT_GE(free, 10) << blocked;
  EXPECT_GE(blocked, 10) << free;
  // Certificates stood in for checks along the free motions, the ends' too.
  EXPECT_GT(ctx->counters.certifiedStates, states / 4);
  EXPECT_GT(endsCertified, 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Certificates, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });
INSTANTIATE_TEST_SUITE_P(Scenes, CertifiedMotions, ::testing::ValuesIn(kPrimitiveScenes),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });
