#pragma once
// Scenes shared by the connection-planner tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "regrasp/collision.h"
#include "regrasp/scene.h"

namespace regrasp::testing {

inline std::string connectData(const std::string& file) {
  return std::string(REGRASP_SOURCE_DIR) + "/tests/connect/data/" + file;
}

inline VectorX xy(double x, double y) {
  VectorX q(2);
  q << x, y;
  return q;
}

/// The planar door scene: a disc robot, a wall with a 1 m door at x = 5, a closed room.
struct PlanarDoor : ::testing::Test {
  void SetUp() override {
    scene = loadScene(connectData("planar_door.yaml"));
    world = std::make_unique<CollisionWorld>(scene);
    ctx = std::make_unique<CollisionContext>(*world);
  }
  /// The box resting on the floor with its centre at (x, y).
  ObjectState boxAt(double x, double y) const {
    const auto& p = scene->placements[0];
    Eigen::Vector2d params(x - 5.0, y - 5.0);
    return ObjectState::placed(p.objectPose(params));
  }
  /// The box held by the body (box bottom 0.45 m below the tool, 5 cm off the floor, as the "top" grasp says).
  ObjectState boxHeld() const { return ObjectState::grasped(scene->grasps[0].eeInObject(VectorX()).inverse()); }

  std::shared_ptr<const Scene> scene;
  std::unique_ptr<CollisionWorld> world;
  std::unique_ptr<CollisionContext> ctx;
};

/// Path of the bundled Cage scene, or "" when it is not there yet.
inline std::string cageScene() {
  const std::string p = std::string(REGRASP_SOURCE_DIR) + "/scenes/cage/scene.yaml";
  return std::filesystem::exists(p) ? p : std::string();
}

}  // namespace regrasp::testing
