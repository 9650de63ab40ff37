#pragma once
// The scene tree dock: what the loaded problem contains, with visibility check boxes.
#include <QTreeWidget>

#include "regrasp/gui/scene_view.h"
#include "regrasp/scene.h"

namespace regrasp::gui {

/// Robot (links, joints with limits), obstacles, object, grasp and placement domains (virtual
/// joints with ranges), start and goal, load warnings. The robot, obstacle and object rows
/// carry check boxes that show or hide them in the view.
class SceneTree : public QTreeWidget {
  Q_OBJECT
public:
  explicit SceneTree(QWidget* parent = nullptr);
  void setScene(const Scene* scene);

signals:
  void layerToggled(regrasp::gui::Layer layer, bool visible);
  void obstacleToggled(int index, bool visible);

private:
  void changed(QTreeWidgetItem* item, int column);
  bool filling_ = false;
};

}  // namespace regrasp::gui
