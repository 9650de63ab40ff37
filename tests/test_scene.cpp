#include <gtest/gtest.h>

#include <cmath>

#include "regrasp/error.h"
#include "regrasp/scene.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Loads a variant and returns the LoadError it raises.
LoadError loadError(const std::string& name, const std::string& text) {
  const std::string path = writeTemp(name, text);
  try {
    loadScene(path);
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file().find(path) == 0 || e.file().find(".urdf") != std::string::npos ||
                  e.file().find(".stl") != std::string::npos,
              true)
        << e.what();
    return e;
  }
  ADD_FAILURE() << name << ": expected a LoadError";
  return LoadError(path, 0, "none");
}

}  // namespace

TEST(Scene, CageLoads) {
  auto s = loadScene(sourcePath("scenes/cage/scene.yaml"));
  EXPECT_EQ(s->robot.dof(), 6);
  EXPECT_EQ(s->passiveVariables.size(), 6u);
  EXPECT_TRUE(s->activeVariables.empty());
  ASSERT_EQ(s->grasps.size(), 1u);
  ASSERT_EQ(s->placements.size(), 1u);
  EXPECT_EQ(s->grasps[0].chain.dimension(), 1);
  EXPECT_EQ(s->placements[0].chain.dimension(), 3);
  // Face translations are clipped to the 1.6 m x 1.6 m support face.
  EXPECT_DOUBLE_EQ(s->placements[0].chain.joints[0].lower, -0.8);
  EXPECT_DOUBLE_EQ(s->placements[0].chain.joints[1].upper, 0.8);
  EXPECT_NEAR(s->placements[0].chain.joints[2].upper, kPi, 1e-12);  // `pi` in YAML
  EXPECT_DOUBLE_EQ(s->planner.alpha, 0.9);
  EXPECT_EQ(s->start.mode, ManipulationState::Mode::Placed);
  // The bar rests on the floor top (z = -0.0005) lifted by the 1 mm clearance: centre 0.0205.
  EXPECT_NEAR(s->placements[0].objectPose(s->start.params).translation().z(), 0.0205, 1e-12);
}

TEST(Scene, MissingFile) {
  try {
    loadScene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(Scene, YamlSyntaxErrorHasALine) {
  LoadError e = loadError("syntax.yaml", "name: x\nrobot: [1, 2\nobstacles: {\n");
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(e.reason().find("YAML syntax"), std::string::npos);
}

TEST(Scene, UnknownKey) {
  LoadError e = loadError("unknown.yaml", replaced(cageText(), "  end_effector: tcp", "  end_efector: tcp"));
  EXPECT_NE(e.reason().find("robot.end_efector"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("unknown key"), std::string::npos);
  EXPECT_GT(e.line(), 0);
}

TEST(Scene, WrongType) {
  LoadError e = loadError("type.yaml", replaced(cageText(), "alpha: 0.9", "alpha: high"));
  EXPECT_NE(e.reason().find("planner.alpha"), std::string::npos) << e.what();
}

TEST(Scene, SwitchParametersTakeTrueFalseOrOneZero) {
  // The Cage sets static_roadmap_lazy: true; false and 0 turn it off; anything else names the key.
  EXPECT_TRUE(loadScene(sourcePath("scenes/cage/scene.yaml"))->planner.staticRoadmapLazy);
  for (const char* off : {"false", "0"}) {
    const std::string path =
        writeTemp("switch-off.yaml", replaced(cageText(), "static_roadmap_lazy: true", std::string("static_roadmap_lazy: ") + off));
    EXPECT_FALSE(loadScene(path)->planner.staticRoadmapLazy) << off;
  }
  LoadError e = loadError("switch.yaml", replaced(cageText(), "static_roadmap_lazy: true", "static_roadmap_lazy: 2"));
  EXPECT_NE(e.reason().find("planner.static_roadmap_lazy"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("expected true, false, 1 or 0, got '2'"), std::string::npos) << e.what();
  LoadError w = loadError("switch.yaml", replaced(cageText(), "static_roadmap_lazy: true", "static_roadmap_lazy: yes please"));
  EXPECT_NE(w.reason().find("planner.static_roadmap_lazy"), std::string::npos) << w.what();
  EXPECT_NE(w.reason().find("expected true, false, 1 or 0"), std::string::npos) << w.what();
}

TEST(Scene, MissingMesh) {
  LoadError e = loadError("mesh.yaml", replaced(cageText(), "shape: {type: box, size: [0.40, 0.04, 0.04], color: [0.90, 0.20, 0.15]}",
                                                "shape: {type: mesh, file: missing_bar.stl}"));
  EXPECT_NE(e.reason().find("object.shape.file"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("not found"), std::string::npos) << e.what();
}

TEST(Scene, UnknownLink) {
  LoadError e = loadError("link.yaml", replaced(cageText(), "gripper_links: [left_finger, right_finger]", "gripper_links: [left_finger, thumb]"));
  EXPECT_NE(e.reason().find("unknown link 'thumb'"), std::string::npos) << e.what();
}

TEST(Scene, EmptyRange) {
  LoadError e = loadError("range.yaml", replaced(cageText(), "range: [-0.18, 0.18]", "range: [0.18, -0.18]"));
  EXPECT_NE(e.reason().find("empty range"), std::string::npos) << e.what();
}

TEST(Scene, NaNIsRejected) {
  LoadError e = loadError("nan.yaml", replaced(cageText(), "params: [0.45, -0.02, 1.5708]", "params: [.nan, 0.0, 1.5708]"));
  EXPECT_NE(e.reason().find("NaN"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("start.placement.params[0]"), std::string::npos) << e.what();
}

TEST(Scene, WrongStartSizeAndUnknownDomain) {
  LoadError a = loadError("size.yaml", replaced(cageText(), "robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]\n  placement: {domain: floor, params: [0.45",
                                                "robot: [0, -1.5708, 0]\n  placement: {domain: floor, params: [0.45"));
  EXPECT_NE(a.reason().find("expected 6 joint values"), std::string::npos) << a.what();
  LoadError b = loadError("domain.yaml", replaced(cageText(), "placement: {domain: floor, params: [0.0, -0.62", "placement: {domain: table, params: [0.0, -0.62"));
  EXPECT_NE(b.reason().find("unknown placement domain 'table'"), std::string::npos) << b.what();
}

TEST(Scene, PackagePathResolvesRealRobots) {
  REGRASP_REQUIRE_SHARED_ROBOTS();
  std::string text = cageText();
  text = replaced(text, "urdf: " + sourcePath("resources/robots/regrasp_arm.urdf"),
                  "urdf: package://example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf\n  srdf: "
                  "package://example-robot-data/robots/ur_description/srdf/ur5_gripper.srdf");
  text = replaced(text, "end_effector: tcp", "end_effector: tool0");
  text = replaced(text, "gripper_links: [left_finger, right_finger]", "gripper_links: []");
  text = "package_path: [\"example-robot-data=" + sharedRobots() + "/ur5\"]\n" + text;
  auto s = loadScene(writeTemp("ur5.yaml", text));
  EXPECT_EQ(s->robot.dof(), 6);
  EXPECT_GT(s->disabledPairs.size(), 0u);
}

TEST(Scene, StowPostureNamesJointsWithinTheirLimits) {
  const std::string gripper = "gripper_links: [left_finger, right_finger]";
  const auto withStow = [&](const std::string& stow) { return replaced(cageText(), gripper, gripper + "\n  stow: " + stow); };
  auto s = loadScene(writeTemp("stow.yaml", withStow("{elbow_joint: -2.0, shoulder_lift_joint: -pi/2}")));
  ASSERT_EQ(s->stow.size(), 2u);
  EXPECT_EQ(s->stow[0].first, s->robot.variableIndex("elbow_joint"));
  EXPECT_DOUBLE_EQ(s->stow[0].second, -2.0);
  EXPECT_EQ(s->stow[1].first, s->robot.variableIndex("shoulder_lift_joint"));
  EXPECT_DOUBLE_EQ(s->stow[1].second, -M_PI / 2);
  EXPECT_TRUE(loadScene(writeTemp("nostow.yaml", cageText()))->stow.empty());

  LoadError e = loadError("stow-joint.yaml", withStow("{knee_joint: 0}"));
  EXPECT_NE(e.reason().find("robot.stow.knee_joint"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("unknown joint variable 'knee_joint'"), std::string::npos) << e.what();
  // The scene's joint_limits ([-pi, 0] for the elbow) apply, not only the URDF's ([-pi, pi]).
  e = loadError("stow-limit.yaml", withStow("{elbow_joint: 1}"));
  EXPECT_NE(e.reason().find("robot.stow.elbow_joint"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("outside the joint's limits [-3.14159, 0]"), std::string::npos) << e.what();
  e = loadError("stow-nan.yaml", withStow("{elbow_joint: .nan}"));
  EXPECT_NE(e.reason().find("NaN"), std::string::npos) << e.what();
  e = loadError("stow-list.yaml", withStow("[0, 1]"));
  EXPECT_NE(e.reason().find("expected a non-empty mapping joint: value"), std::string::npos) << e.what();
}
