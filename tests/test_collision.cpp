#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "regrasp/collision.h"
#include "regrasp/motion.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {
std::shared_ptr<const Scene> cage() { return loadScene(sourcePath("scenes/cage/scene.yaml")); }
}  // namespace

TEST(Collision, CageStartIsFreeAndCountsChecks) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  const Pose bar = scene->placements[0].objectPose(scene->start.params);
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::placed(bar)));
  EXPECT_EQ(ctx.counters.checks, 1u);
  EXPECT_TRUE(ctx.robotValid(scene->start.robot));
  EXPECT_EQ(ctx.counters.checks, 2u);
}

TEST(Collision, ArmFoldedIntoTheFloorCollides) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  VectorX q(6);
  q << 0, 0.6, 0, 0, 0, 0;  // shoulder lift down past horizontal: the arm hits the floor
  EXPECT_FALSE(ctx.robotValid(q));
  EXPECT_NE(ctx.lastCollision().find("floor"), std::string::npos) << ctx.lastCollision();
}

TEST(Collision, SelfCollisionIsDetected) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  VectorX q(6);
  q << 0, -1.5708, 3.0, 0, 0, 0;  // elbow folded back onto the upper arm
  EXPECT_FALSE(ctx.robotValid(q));
  EXPECT_NE(ctx.lastCollision().find("link"), std::string::npos);
}

TEST(Collision, ObjectStatesAreChecked) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  // The bar placed inside the long wall collides with it.
  VectorX p(3);
  p << 0.0, -0.42, 0.0;
  EXPECT_FALSE(ctx.valid(scene->start.robot, ObjectState::placed(scene->placements[0].objectPose(p))));
  EXPECT_NE(ctx.lastCollision().find("long_wall"), std::string::npos);
  // Resting on the floor (lifted by the placement clearance) is not a collision.
  p << 0.0, 0.6, 0.0;
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::placed(scene->placements[0].objectPose(p))));
  // Held in the gripper: the fingers may touch it, the rest of the arm may not.
  VectorX s(1);
  s << 0.0;
  const Pose inTool = scene->grasps[0].eeInObject(s).inverse();
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::grasped(inTool)));
}

TEST(Collision, SegmentDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p1 = point(), p2 = point();
    Vec3 q1 = point(), q2 = point();
    if (trial % 10 == 0) q1 = p1;                           // a point and a segment
    if (trial % 10 == 1) q2 = p2 + (q1 - p1) * 0.7;          // parallel segments
    if (trial % 10 == 2) q1 = p1, q2 = p2;                  // two points
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j)
        sampled = std::min(sampled, (p1 + (q1 - p1) * (i / 200.0) - p2 - (q2 - p2) * (j / 200.0)).norm());
    const double exact = std::sqrt(segmentDistanceSquared(p1, q1, p2, q2));
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - 0.02) << "trial " << trial;  // grid points 1/200 apart on segments under 3.5 long
  }
}

TEST(Collision, BoxSeparationBoundsTheDistanceAndIsOftenExact) {
  // Random boxes in random poses, some turned by a quarter turn about one axis so that faces
  // are parallel (as a gripper's fingers and a bar often are), against FCL's GJK distance.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.02, 0.6);
  auto pose = [&](bool aligned) {
    Pose t = Pose::Identity();
    t.translation() = Vec3(u(rng), u(rng), u(rng)) * 0.7;
    if (aligned) t.linear() = Eigen::AngleAxisd(0.5 * kPi * std::round(2.0 * u(rng)), Vec3::UnitZ()).toRotationMatrix();
    else t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    return t;
  };
  int separated = 0, overlapping = 0, positive = 0, exact[2] = {0, 0}, separatedOf[2] = {0, 0};
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 sa(size(rng), size(rng), size(rng)), sb(size(rng), size(rng), size(rng));
    const bool aligned = trial % 2 == 0;
    const Pose ta = pose(aligned), tb = pose(aligned);
    // Bounds off centre, as a mesh piece's are: the box is the bounds, wherever they sit.
    const Vec3 offset = trial % 3 == 0 ? Vec3(0.1, -0.05, 0.02) : Vec3::Zero();
    const Eigen::AlignedBox3d ba(offset - 0.5 * sa, offset + 0.5 * sa), bb(-0.5 * sb, 0.5 * sb);
    Pose ca = ta;
    ca.translation() = ta * offset;
    fcl::CollisionObjectd a(std::make_shared<fcl::Boxd>(sa), ca), b(std::make_shared<fcl::Boxd>(sb), tb);
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    fcl::collide(&a, &b, creq, cres);
    Vec3 axis;
    const double bound = boxSeparation(ba, ta, bb, tb, &axis);
    // The bound is the gap between the boxes' projections on the axis it returns.
    ASSERT_NEAR(axis.norm(), 1.0, 1e-9);
    double loA = 1e9, hiA = -1e9, loB = 1e9, hiB = -1e9;
    for (int c = 0; c < 8; ++c) {
      const double pa = axis.dot(ta * ba.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      const double pb = axis.dot(tb * bb.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      loA = std::min(loA, pa), hiA = std::max(hiA, pa), loB = std::min(loB, pb), hiB = std::max(hiB, pb);
    }
    EXPECT_NEAR(bound, std::max(loB - hiA, loA - hiB), 1e-9) << "trial " << trial;
    if (cres.isCollision()) {
      ++overlapping;
      EXPECT_LE(bound, 1e-9) << "trial " << trial;
      continue;
    }
    fcl::DistanceRequestd dreq;
    fcl::DistanceResultd dres;
    fcl::distance(&a, &b, dreq, dres);
    ++separated;
    ++separatedOf[aligned];
    EXPECT_LE(bound, dres.min_distance + 1e-6) << "trial " << trial;
    if (bound > dres.min_distance - 1e-5) ++exact[aligned];
    if (bound > 0.5 * dres.min_distance) ++positive;  // at least half the distance
  }
  EXPECT_GT(separated, 1000);
  EXPECT_GT(overlapping, 100);
  // Faces or edges closest: the bound is the distance. Corners closest: it is lower.
  EXPECT_GT(exact[0], separatedOf[0] / 4);
  EXPECT_GT(exact[1], separatedOf[1] / 4);
  EXPECT_GT(positive, separated * 9 / 10);
}

TEST(Collision, CapsuleCullingAgreesWithPlainFcl) {
  // Every pair the context checks, checked again with FCL alone (no box, no capsule culling):
  // the culling must never hide a contact, on random arm configurations and bar placements.
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  const RobotModel& m = scene->robot;
  KinematicsData kin(m);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto touches = [](const CollisionWorld::Body& a, const Pose& ta, const CollisionWorld::Body& b, const Pose& tb) {
    fcl::CollisionObjectd oa(a.geometry, ta), ob(b.geometry, tb);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(&oa, &ob, request, result) > 0;
  };
  int free = 0, colliding = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const VectorX q = uniformConfig(m, rng);
    const Pose bar = Eigen::Translation3d(-0.7 + 1.4 * u(rng), -0.7 + 1.4 * u(rng), 0.6 * u(rng)) *
                     Eigen::AngleAxisd(kPi * u(rng), Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized());
    forwardKinematics(m, scene->robotBase, q, kin);
    std::vector<Pose> links;
    for (const auto& b : world.linkBodies) links.push_back(kin.linkPoses[b.owner] * b.origin);
    bool hit = false;
    for (const auto& [i, j] : world.selfPairs) hit = hit || touches(world.linkBodies[i], links[i], world.linkBodies[j], links[j]);
    for (const auto& [i, o] : world.envPairs)
      hit = hit || touches(world.linkBodies[i], links[i], world.obstacleBodies[o], world.obstaclePoses[o]);
    for (const auto& ob : world.objectBodies) {
      for (std::size_t o = 0; o < world.obstacleBodies.size(); ++o)
        hit = hit || touches(ob, bar * ob.origin, world.obstacleBodies[o], world.obstaclePoses[o]);
      for (std::size_t i = 0; i < world.linkBodies.size(); ++i)
        hit = hit || touches(ob, bar * ob.origin, world.linkBodies[i], links[i]);
    }
    EXPECT_EQ(ctx.valid(q, ObjectState::placed(bar)), !hit) << "trial " << trial << ": " << ctx.lastCollision();
    (hit ? colliding : free) += 1;
  }
  EXPECT_GT(free, 300);
  EXPECT_GT(colliding, 300);
  EXPECT_GT(ctx.counters.capsuleCulled, 1000u);  // the culling is exercised, not bypassed
}

TEST(Motion, SegmentChecksAreFineEnough) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  MotionMetric metric(*scene);
  VectorX a = scene->start.robot, b = a;
  b[0] += 1.0;
  // The bound covers the true displacement of the tool point.
  KinematicsData ka(scene->robot), kb(scene->robot);
  forwardKinematics(scene->robot, scene->robotBase, a, ka);
  forwardKinematics(scene->robot, scene->robotBase, b, kb);
  const double moved = (ka.linkPoses[scene->endEffector].translation() - kb.linkPoses[scene->endEffector].translation()).norm();
  EXPECT_GE(metric.displacementBound(a, b, false), moved);
  EXPECT_GE(metric.displacementBound(a, b, true), metric.displacementBound(a, b, false));
  const auto before = ctx.counters.checks, certifiedBefore = ctx.counters.certifiedStates;
  SegmentCheck check;
  check.step = 0.01;
  EXPECT_TRUE(segmentValid(ctx, metric, a, b, ObjectState::absent(), check));
  // Every interior state is checked or proven free by a certificate; in the open most are proven.
  const auto checked = ctx.counters.checks - before, proven = ctx.counters.certifiedStates - certifiedBefore;
  EXPECT_EQ(checked + proven, static_cast<std::uint64_t>(metric.steps(a, b, 0.01, false) - 1));
  EXPECT_GT(proven, checked);
  // Swinging down into the floor is rejected.
  VectorX c = a;
  c[1] += 2.2;
  EXPECT_FALSE(segmentValid(ctx, metric, a, c, ObjectState::absent(), check));
}

TEST(Motion, AGraspsOwnReachBoundsHowFarTheHeldObjectMoves) {
  // MotionMetric::leverArms(object): with the reach of the grasp held, not of the farthest one,
  // the bound still covers every point of the object, and is tighter for a bar held at its middle.
  for (const char* name : {"cage", "mulgp", "mobm"}) {
    auto scene = loadScene(sourcePath(std::string("scenes/") + name + "/scene.yaml"));
    const MotionMetric metric(*scene);
    const RobotModel& m = scene->robot;
    EXPECT_EQ(metric.leverArms(ObjectState::absent()), metric.leverArms(false)) << name;
    EXPECT_EQ(metric.leverArms(ObjectState::placed(Pose::Identity())), metric.leverArms(false)) << name;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    KinematicsData ka(m), kb(m);
    double tightest = 0.0;
    int tighter = 0, trials = 0;
    for (std::size_t g = 0; g < scene->grasps.size(); ++g) {
      const auto& chain = scene->grasps[g].chain;
      for (int trial = 0; trial < 40; ++trial, ++trials) {
        VectorX p(chain.dimension());
        for (int i = 0; i < p.size(); ++i) p[i] = chain.joints[i].lower + u(rng) * (chain.joints[i].upper - chain.joints[i].lower);
        const ObjectState held = ObjectState::grasped(scene->grasps[g].eeInObject(p).inverse());
        const VectorX arms = metric.leverArms(held);
        tighter += arms.sum() < metric.leverArms(true).sum() - 1e-9;
        // Half the trials move every joint, half one joint alone (where the bound is tightest).
        const int alone = trial % 2 ? static_cast<int>(u(rng) * m.dof()) % m.dof() : -1;
        const VectorX a = uniformConfig(m, rng);
        VectorX b = a;
        for (int i = 0; i < m.dof(); ++i)
          if (alone < 0 || alone == i) b[i] += 0.05 * n(rng);
        m.enforceBounds(b);
        forwardKinematics(m, scene->robotBase, a, ka);
        forwardKinematics(m, scene->robotBase, b, kb);
        const double bound = metric.displacementBound(a, b, arms);
        for (const auto& geometry : scene->object.geometries) {
          const auto box = geometry.shape.localBounds();
          for (int c = 0; c < 8; ++c) {
            const Vec3 point = held.pose * geometry.origin * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
            const Pose ta = ka.linkPoses[scene->endEffector] * scene->tool, tb = kb.linkPoses[scene->endEffector] * scene->tool;
            const double moved = (tb * point - ta * point).norm();
            EXPECT_LE(moved, bound + 1e-9) << name << ", grasp domain " << g << ", trial " << trial;
            if (bound > 1e-6) tightest = std::max(tightest, moved / bound);
          }
        }
      }
    }
    EXPECT_GT(tightest, 0.6) << name << ": not vacuous";
    EXPECT_GT(tighter, trials / 4) << name << ": most grasps reach less than the farthest one";
  }
}
