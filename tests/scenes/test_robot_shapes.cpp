// What a scene adds to a real arm: shapes fixed to a link (a gripper), convex pieces of concave
// link meshes, and `regrasp disable-pairs` choosing the self pairs to skip.
#include <gtest/gtest.h>

#include <fstream>

#include "regrasp/collision.h"
#include "regrasp/error.h"
#include "regrasp/kinematics.h"
#include "regrasp/scene.h"
#include "../test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

std::string withRobotKey(std::string s, const std::string& lines) {
  const std::string at = "  gripper_links: [left_finger, right_finger]\n";
  s.replace(s.find(at), at.size(), at + lines);
  return s;
}

// A U-shaped mesh (three overlapping closed boxes) in OBJ: arms at |x| in [0.02, 0.03], a floor
// z in [0, 0.01], 4 cm tall. Its notch (0, 0, 0.025) is outside the mesh, inside its hull.
std::string writeUMesh() {
  const double boxes[3][6] = {{-0.03, -0.02, -0.02, 0.02, 0.0, 0.04},
                              {0.02, 0.03, -0.02, 0.02, 0.0, 0.04},
                              {-0.03, 0.03, -0.02, 0.02, 0.0, 0.01}};
  std::ostringstream obj;
  for (int b = 0; b < 3; ++b) {
    const double* x = boxes[b];
    for (int c = 0; c < 8; ++c) obj << "v " << x[(c & 1) ? 1 : 0] << " " << x[(c & 2) ? 3 : 2] << " " << x[(c & 4) ? 5 : 4] << "\n";
  }
  // Box corners c = x | y << 1 | z << 2; two triangles per face.
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (int b = 0; b < 3; ++b)
    for (const auto& f : faces) obj << "f " << 8 * b + f[0] + 1 << " " << 8 * b + f[1] + 1 << " " << 8 * b + f[2] + 1 << "\n";
  return writeTemp("u_shape.obj", obj.str());
}

// The Cage with the gripper palm's collision box replaced by the U mesh, and `robotLines` added.
std::shared_ptr<const Scene> cageWithUPalm(const std::string& name, const std::string& robotLines) {
  std::string urdf = readFile(sourcePath("resources/robots/regrasp_arm.urdf"));
  const std::string box = "<collision><origin xyz=\"0 0 0.02\"/><geometry><box size=\"0.06 0.13 0.04\"/></geometry></collision>";
  const auto at = urdf.find(box);
  EXPECT_NE(at, std::string::npos);
  urdf.replace(at, box.size(), "<collision><geometry><mesh filename=\"" + writeUMesh() + "\"/></geometry></collision>");
  const std::string urdfPath = writeTemp(name + ".urdf", urdf);
  std::string scene = withRobotKey(cageText(), robotLines);
  const std::string key = sourcePath("resources/robots/regrasp_arm.urdf");
  scene.replace(scene.find(key), key.size(), urdfPath);
  // A small ball as the object, to probe the palm's geometry point by point.
  const std::string bar = "shape: {type: box, size: [0.40, 0.04, 0.04]";
  scene.replace(scene.find(bar), bar.size(), "shape: {type: sphere, radius: 0.008");
  return loadScene(writeTemp(name + ".yaml", scene));
}

// Whether the ball at `local` (palm frame) touches the robot at the start configuration.
bool ballHitsPalm(const std::shared_ptr<const Scene>& s, const Vec3& local) {
  CollisionWorld world(s);
  CollisionContext ctx(world);
  KinematicsData kin(s->robot);
  forwardKinematics(s->robot, s->robotBase, s->start.robot, kin);
  Pose at = Pose::Identity();
  at.translation() = kin.linkPoses[static_cast<std::size_t>(s->robot.linkIndex("gripper_palm"))] * local;
  const bool hit = !ctx.objectValid(s->start.robot, ObjectState::placed(at));
  if (hit) {
    EXPECT_NE(ctx.lastCollision().find("gripper_palm"), std::string::npos) << ctx.lastCollision();
  }
  return hit;
}

}  // namespace

TEST(LinkShapes, AddedShapeCollidesAsPartOfItsLink) {
  const std::string base = cageText();
  auto plain = loadScene(writeTemp("plain.yaml", base));
  auto withBall = loadScene(writeTemp(
      "ball.yaml", withRobotKey(base, "  link_shapes:\n    - link: gripper_palm\n      shape: {type: sphere, radius: 0.3}\n")));
  ASSERT_EQ(withBall->linkGeometries.size(), 1u);
  EXPECT_EQ(withBall->linkGeometries[0].link, withBall->robot.linkIndex("gripper_palm"));
  CollisionWorld w0(plain), w1(withBall);
  CollisionContext c0(w0), c1(w1);
  EXPECT_TRUE(c0.robotValid(plain->start.robot)) << c0.lastCollision();
  // A 30 cm ball on the palm reaches the floor and the cage at the start configuration.
  EXPECT_FALSE(c1.robotValid(withBall->start.robot));
  EXPECT_NE(c1.lastCollision().find("link gripper_palm"), std::string::npos) << c1.lastCollision();
}

TEST(LinkShapes, UnknownLinkIsALoadError) {
  const std::string text = withRobotKey(cageText(), "  link_shapes:\n    - {link: no_such_link, shape: {type: sphere, radius: 0.1}}\n");
  try {
    loadScene(writeTemp("bad_link.yaml", text));
    FAIL() << "expected a LoadError";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.link_shapes[0].link"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
}

TEST(ConvexHulls, HullCoversTheNotchAndAGridUncoversIt) {
  const Vec3 notch(0, 0, 0.025), arm(-0.025, 0, 0.03), outside(0, 0, 0.06);
  auto mesh = cageWithUPalm("u_mesh", "");
  auto hull = cageWithUPalm("u_hull", "  convex_hulls: [gripper_palm]\n");
  auto grid = cageWithUPalm("u_grid", "  convex_hulls: {gripper_palm: [3, 1, 1]}\n");
  EXPECT_EQ(hull->convexHulls.size(), 1u);
  ASSERT_EQ(grid->convexHulls.size(), 1u);
  EXPECT_EQ(grid->convexHulls[0].grid[0], 3);
  // The mesh: the notch is free, the arm is not.
  EXPECT_FALSE(ballHitsPalm(mesh, notch));
  EXPECT_TRUE(ballHitsPalm(mesh, arm));
  // One hull fills the notch (conservative); three cells across the arms leave it free again.
  EXPECT_TRUE(ballHitsPalm(hull, notch));
  EXPECT_TRUE(ballHitsPalm(hull, arm));
  EXPECT_FALSE(ballHitsPalm(grid, notch));
  EXPECT_TRUE(ballHitsPalm(grid, arm));
  for (const auto& s : {mesh, hull, grid}) EXPECT_FALSE(ballHitsPalm(s, outside));
  // The grid cut the mesh into three bodies of that link.
  CollisionWorld world(grid);
  int palmBodies = 0;
  for (const auto& b : world.linkBodies) palmBodies += b.owner == grid->robot.linkIndex("gripper_palm") ? 1 : 0;
  EXPECT_EQ(palmBodies, 3);
}

TEST(ConvexHulls, BadGridIsALoadError) {
  const std::string text = withRobotKey(cageText(), "  convex_hulls: {gripper_palm: [0, 1, 1]}\n");
  EXPECT_THROW(loadScene(writeTemp("bad_grid.yaml", text)), LoadError);
}

TEST(DisablePairs, WritesAnSrdfTheSceneLoadsAndIsDeterministic) {
  const std::string scene = writeTemp("dp_cage.yaml", cageText());
  const std::string srdf1 = ::testing::TempDir() + "/dp1.srdf", srdf2 = ::testing::TempDir() + "/dp2.srdf";
  std::string out1, out2, err;
  ASSERT_EQ(runCli({"disable-pairs", scene, "--samples", "300", "--seed", "4", "--out", srdf1}, &out1, &err), 0) << err;
  ASSERT_EQ(runCli({"disable-pairs", scene, "--samples", "300", "--seed", "4", "--out", srdf2}, &out2, &err), 0) << err;
  const std::string xml = readFile(srdf1);
  EXPECT_EQ(xml, readFile(srdf2));  // same seed, same pairs
  EXPECT_NE(xml.find("reason=\"Adjacent\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("reason=\"Never\""), std::string::npos) << xml;
  // A pair left checked was seen colliding; a Never pair never was.
  std::istringstream lines(out1);
  int checked = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" checked ") != std::string::npos) {
      ++checked;
      EXPECT_EQ(line.find("in collision in 0 samples"), std::string::npos) << line;
    }
    if (line.find(" Never ") != std::string::npos) {
      EXPECT_NE(line.find("in collision in 0 samples"), std::string::npos) << line;
    }
  }
  EXPECT_GT(checked, 0) << out1;  // the arm can hit itself: not every pair is disabled
  // The scene loads the SRDF: one disabled pair per <disable_collisions>, none of them checked.
  auto withSrdf = loadScene(writeTemp("dp_srdf.yaml", withRobotKey(cageText(), "  srdf: " + srdf1 + "\n")));
  std::size_t count = 0;
  for (auto p = xml.find("<disable_collisions"); p != std::string::npos; p = xml.find("<disable_collisions", p + 1)) ++count;
  EXPECT_EQ(withSrdf->disabledPairs.size(), count + loadScene(scene)->disabledPairs.size());  // and the scene's own
  CollisionWorld world(withSrdf);
  for (const auto& [i, j] : world.selfPairs) {
    const int a = std::min(world.linkBodies[i].owner, world.linkBodies[j].owner);
    const int b = std::max(world.linkBodies[i].owner, world.linkBodies[j].owner);
    EXPECT_EQ(std::count(withSrdf->disabledPairs.begin(), withSrdf->disabledPairs.end(), std::make_pair(a, b)), 0);
  }
}

TEST(DisablePairs, BadSamplesIsAUsageError) {
  std::string out, err;
  EXPECT_EQ(runCli({"disable-pairs", sourcePath("scenes/cage/scene.yaml"), "--samples", "0"}, &out, &err), 2);
  EXPECT_NE(err.find("--samples"), std::string::npos) << err;
}
