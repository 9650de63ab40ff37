#pragma once
// The 3D content of the studio: the scene (robot, obstacles, object), previews, the roadmap.
#include <osg/BoundingBox>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <array>
#include <memory>
#include <optional>
#include <unordered_set>
#include <vector>

#include "regrasp/gui/colors.h"
#include "regrasp/gui/roadmap_node.h"
#include "regrasp/gui/robot_node.h"
#include "regrasp/scene.h"

namespace regrasp::gui {

/// Parts of the view the user can show or hide.
enum class Layer { Grid, Obstacles, Robot, Object, Roadmap, Goal, Preview, Path, Count };

struct SceneViewOptions {
  bool collisionGeometry = false;  // draw collision shapes instead of visual ones
  bool roleColors = false;         // ignore file colours: robot / obstacles / object by role
  Palette palette;
};

/// Owns the OSG graph the viewer draws. Without a scene it shows only the floor grid.
/// The solid robot and object show one state (the start, a path frame); two ghost copies show
/// the goal and a preview (the sample of a selected expansion step).
class SceneView {
public:
  SceneView();
  ~SceneView();
  osg::Group* root() const { return root_.get(); }

  void setScene(std::shared_ptr<const Scene> scene, const SceneViewOptions& options = {});
  const Scene* scene() const { return scene_.get(); }
  const SceneViewOptions& options() const { return options_; }

  /// The solid robot and object (configuration q, object world pose).
  void showState(const VectorX& q, const Pose& object);
  /// The start state of the scene.
  void showStart();
  /// A ghost robot + object (transparent), e.g. the sample of an expansion step.
  void setPreview(const VectorX& q, const Pose& object);
  void clearPreview();
  bool previewVisible() const;

  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const;
  void setObstacleVisible(int index, bool visible);

  /// The solution's traces: where the object travels while carried (transfer) and where the
  /// tool travels with an empty gripper (transit). Empty lists clear them.
  void setPathTrace(const std::vector<std::vector<Vec3>>& transfer,
                    const std::vector<std::vector<Vec3>>& transit);

  void setRoadmap(const RoadmapSnapshot& snapshot, const RoadmapStyle& style,
                  const std::unordered_set<int>& highlight = {});
  const RoadmapNode& roadmap() const { return *roadmap_; }

  /// Bounds of the scene content (obstacles, robot, object), for camera framing.
  osg::BoundingBox contentBounds() const;
  /// Marker radius that reads well at this scene's size.
  float suggestedNodeRadius() const;

private:
  void rebuild();
  osg::ref_ptr<osg::Node> obstacleNode(const Obstacle& o, const Rgba& roleColor) const;
  osg::Group* layer(Layer l) const { return layers_[static_cast<std::size_t>(l)].get(); }
  std::shared_ptr<const Scene> scene_;
  SceneViewOptions options_;
  osg::ref_ptr<osg::Group> root_;
  static constexpr std::size_t kLayers = static_cast<std::size_t>(Layer::Count);
  std::array<osg::ref_ptr<osg::Group>, kLayers> layers_;  // indexed by Layer
  std::array<bool, kLayers> visible_{};
  bool previewSet_ = false;
  std::vector<osg::ref_ptr<osg::Node>> obstacleNodes_;
  std::unique_ptr<RobotNode> robot_, goalRobot_, previewRobot_;
  osg::ref_ptr<osg::MatrixTransform> object_, goalObject_, previewObject_;
  std::unique_ptr<RoadmapNode> roadmap_;
};

}  // namespace regrasp::gui
