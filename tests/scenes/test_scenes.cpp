// Bundled scenes: each loads, its start and goal are collision-free, and a placed object rests
// on its support face (neither floating nor sunk), which checks the placement frames.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "cli.h"
#include "regrasp/cgcp/sampler.h"
#include "regrasp/collision.h"
#include "regrasp/kinematics.h"
#include "regrasp/scene.h"
#include "../test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

int runCli(const std::vector<std::string>& args, std::string* out = nullptr) {
  std::vector<const char*> argv{"regrasp"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  const int code = cli::run(static_cast<int>(argv.size()), argv.data(), o, e);
  if (out) *out = o.str() + e.str();
  return code;
}

// Lowest point of the object's geometry at `pose` (exact for boxes and axis-aligned cylinders).
double lowestPoint(const MovableObject& object, const Pose& pose) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& g : object.geometries) {
    const auto b = g.shape.localBounds();
    for (int c = 0; c < 8; ++c)
      z = std::min(z, (pose * g.origin * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).z());
  }
  return z;
}

// A start or goal state is valid (collision-free, within limits) and, when the object is placed,
// it touches its support face from above.
void expectValidState(const std::shared_ptr<const Scene>& scene, const ManipulationState& st, const char* which) {
  SCOPED_TRACE(which);
  const Scene& s = *scene;
  EXPECT_TRUE(s.robot.withinBounds(st.robot, 1e-9));
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  if (st.mode == ManipulationState::Mode::Placed) {
    const PlacementDomain& p = s.placements[st.domain];
    const Pose object = p.objectPose(st.params);
    EXPECT_TRUE(ctx.valid(st.robot, ObjectState::placed(object))) << ctx.lastCollision();
    EXPECT_NEAR(lowestPoint(s.object, object), p.surface.translation().z() + p.clearance, 1e-6) << p.name;
  } else {
    const GraspDomain& g = s.grasps[st.domain];
    EXPECT_TRUE(ctx.valid(st.robot, ObjectState::grasped(g.eeInObject(st.params).inverse()))) << ctx.lastCollision();
  }
}

// Every placement domain puts the object on its face, for a few parameter values.
void expectPlacementsRest(const Scene& s) {
  for (const auto& p : s.placements) {
    SCOPED_TRACE(p.name);
    for (double t : {0.0, 0.3, 1.0}) {
      const VectorX params = p.chain.interpolate(p.chain.lower(), p.chain.upper(), t);
      EXPECT_NEAR(lowestPoint(s.object, p.objectPose(params)), p.surface.translation().z() + p.clearance, 1e-6);
    }
  }
}

// `info`, when given, receives what `regrasp info` printed.
std::shared_ptr<const Scene> loadBundled(const std::string& name, std::string* info = nullptr) {
  const std::string file = sourcePath("scenes/" + name + "/scene.yaml");
  std::string out;
  EXPECT_EQ(runCli({"info", file}, &out), 0) << out;  // the user's check: regrasp info
  if (info) *info = out;
  EXPECT_NE(out.find("start: "), std::string::npos);
  EXPECT_EQ(out.find("INVALID"), std::string::npos) << out;
  auto scene = loadScene(file);
  expectValidState(scene, scene->start, "start");
  expectValidState(scene, scene->goal, "goal");
  expectPlacementsRest(*scene);
  EXPECT_TRUE(exists(sourcePath("scenes/" + name + "/README.md"))) << "every bundled scene says what makes it hard";
  return scene;
}

}  // namespace

TEST(BundledScenes, Cage) {
  auto s = loadBundled("cage");
  EXPECT_EQ(s->grasps.size(), 1u);
  EXPECT_EQ(s->placements.size(), 1u);
}

TEST(BundledScenes, Wall) { loadBundled("wall"); }

TEST(BundledScenes, MulGP) {
  auto s = loadBundled("mulgp");
  // Paper §7: eight grasp classes, one per thin face; three placement classes, one per large face.
  EXPECT_EQ(s->grasps.size(), 8u);
  EXPECT_EQ(s->placements.size(), 3u);
  EXPECT_EQ(s->robot.dof(), 6);
  // Each grasp holds a plate of the U: its tool centre lies inside the object's geometry.
  for (const auto& g : s->grasps) {
    SCOPED_TRACE(g.name);
    const VectorX mid = g.chain.interpolate(g.chain.lower(), g.chain.upper(), 0.5);
    const Vec3 tcp = g.eeInObject(mid).translation();
    bool inside = false;
    for (const auto& geom : s->object.geometries)
      inside = inside || geom.shape.localBounds().contains(geom.origin.inverse() * tcp);
    EXPECT_TRUE(inside) << tcp.transpose();
  }
  // The start is inside the clamp: lifting the part straight up hits the bridge.
  const PlacementDomain& p = s->placements[s->start.domain];
  Pose lifted = p.objectPose(s->start.params);
  lifted.translation().z() += 0.05;
  CollisionWorld world(s);
  CollisionContext ctx(world);
  EXPECT_FALSE(ctx.valid(s->start.robot, ObjectState::placed(lifted)));
}

TEST(BundledScenes, MobM) {
  std::string info;
  auto s = loadBundled("mobm", &info);
  EXPECT_NE(info.find("stow (travel posture): shoulder_pan_joint 0 shoulder_lift_joint -3.1 elbow_joint -1.1"), std::string::npos)
      << info;
  EXPECT_EQ(s->robot.dof(), 9);  // planar base (x, y, yaw) + 6-DoF arm
  EXPECT_EQ(s->activeVariables.size(), 3u);
  // The start and goal lie on opposite sides of the dividing wall (y = 0).
  const Pose a = s->placements[s->start.domain].objectPose(s->start.params);
  const Pose b = s->placements[s->goal.domain].objectPose(s->goal.params);
  EXPECT_LT(a.translation().y() * b.translation().y(), 0.0);
  // The robot travels stowed as it starts and ends: the arm tucked, the base free.
  ASSERT_EQ(s->stow.size(), 6u);
  for (const auto& [v, x] : s->stow) {
    EXPECT_GE(v, 3) << "the base is not stowed";
    EXPECT_NEAR(x, s->start.robot[v], 1e-4) << s->robot.variables()[static_cast<std::size_t>(v)].name;
    EXPECT_NEAR(x, s->goal.robot[v], 1e-4) << s->robot.variables()[static_cast<std::size_t>(v)].name;
  }
}

TEST(BundledScenes, KR5) {
  // The real arm comes from Debian's dart-doc (scripts/install-deps.sh), not from the project.
  if (!exists("/usr/share/doc/dart/data/urdf/KR5/KR5 sixx R650.urdf"))
    GTEST_SKIP() << "dart-doc's KR5 URDF not installed (apt-get install dart-doc); skipping";
  auto s = loadBundled("kr5");
  EXPECT_EQ(s->robot.dof(), 6);
  // The base pose undoes DART's y-up world: the arm's first axis is vertical, at the origin.
  KinematicsData data(s->robot);
  forwardKinematics(s->robot, s->robotBase, s->start.robot, data);
  const Pose& base = data.linkPoses[static_cast<std::size_t>(s->robot.linkIndex("base_link"))];
  EXPECT_NEAR(base.translation().norm(), 0.0, 1e-3);
  EXPECT_GT(base.linear().col(2).z(), 0.999);
  // No grasp class closes the chain at both ends, so the task needs a re-grasp; on the
  // pedestal both do, so it has one.
  const auto closes = [&](int grasp, int placement, const VectorX& qPlace) {
    CollisionWorld world(s);
    CollisionContext ctx(world);
    ClosedChainSampler sampler(world, s->planner);
    std::mt19937_64 rng(7);
    const VirtualChain& c = s->grasps[static_cast<std::size_t>(grasp)].chain;
    int n = 0;
    for (int k = 0; k < 10; ++k)
      n += sampler.close(grasp, c.interpolate(c.lower(), c.upper(), (k + 0.5) / 10), placement, qPlace, ctx, rng).empty() ? 0 : 1;
    return n;
  };
  const int top = s->graspIndex("top"), side = s->graspIndex("side"), pedestal = s->placementIndex("on_pedestal");
  ASSERT_GE(top, 0);
  ASSERT_GE(side, 0);
  ASSERT_GE(pedestal, 0);
  EXPECT_GT(closes(top, s->start.domain, s->start.params), 0);
  EXPECT_EQ(closes(side, s->start.domain, s->start.params), 0);
  EXPECT_EQ(closes(top, s->goal.domain, s->goal.params), 0);
  EXPECT_GT(closes(side, s->goal.domain, s->goal.params), 0);
  const VectorX onPost = Eigen::Vector3d(0, 0, 0.3);
  EXPECT_GT(closes(top, pedestal, onPost), 0);
  EXPECT_GT(closes(side, pedestal, onPost), 0);
}
