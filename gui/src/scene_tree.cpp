#include "regrasp/gui/scene_tree.h"

#include <QHeaderView>
#include <QStringList>
#include <algorithm>

namespace regrasp::gui {

namespace {
constexpr int kLayerRole = Qt::UserRole + 1;     // Layer of a top-level row, or -1
constexpr int kObstacleRole = Qt::UserRole + 2;  // obstacle index, or -1

QString num(double v) { return QString::number(v, 'g', 4); }

QString shapeText(const Geometry& g) {
  const Shape& s = g.shape;
  switch (s.type) {
    case Shape::Type::Box:
      return QStringLiteral("box %1 × %2 × %3").arg(num(s.size.x()), num(s.size.y()), num(s.size.z()));
    case Shape::Type::Cylinder:
      return QStringLiteral("cylinder r %1, l %2").arg(num(s.radius), num(s.length));
    case Shape::Type::Sphere:
      return QStringLiteral("sphere r %1").arg(num(s.radius));
    case Shape::Type::Mesh:
      return QStringLiteral("mesh %1 (%2 triangles)")
          .arg(QString::fromStdString(s.mesh ? s.mesh->path : std::string("?")))
          .arg(s.mesh ? static_cast<int>(s.mesh->triangles.size()) : 0);
  }
  return {};
}

QString vectorText(const VectorX& v) {
  QStringList parts;
  for (int i = 0; i < v.size(); ++i) parts << num(v[i]);
  return QStringLiteral("(") + parts.join(QStringLiteral(", ")) + QStringLiteral(")");
}

QTreeWidgetItem* add(QTreeWidgetItem* parent, const QString& a, const QString& b = {}) {
  auto* item = new QTreeWidgetItem(parent, QStringList{a, b});
  item->setData(0, kLayerRole, -1);
  item->setData(0, kObstacleRole, -1);
  return item;
}

void addChain(QTreeWidgetItem* parent, const VirtualChain& chain) {
  if (chain.joints.empty()) add(parent, QObject::tr("fixed (no parameters)"));
  for (const auto& j : chain.joints) {
    const bool t = j.type == VirtualJoint::Type::Translation;
    add(parent, QString::fromStdString(j.name),
        QStringLiteral("%1 %2 [%3, %4]%5")
            .arg(t ? QObject::tr("translation along") : QObject::tr("rotation about"))
            .arg(vectorText(j.axis))
            .arg(num(j.lower), num(j.upper))
            .arg(t ? QStringLiteral(" m") : QStringLiteral(" rad")));
  }
}

QString stateText(const Scene& s, const ManipulationState& st) {
  const bool placed = st.mode == ManipulationState::Mode::Placed;
  QString domain;
  if (placed && st.domain >= 0 && st.domain < static_cast<int>(s.placements.size()))
    domain = QString::fromStdString(s.placements[static_cast<std::size_t>(st.domain)].name);
  if (!placed && st.domain >= 0 && st.domain < static_cast<int>(s.grasps.size()))
    domain = QString::fromStdString(s.grasps[static_cast<std::size_t>(st.domain)].name);
  return QStringLiteral("%1 %2 %3").arg(placed ? QObject::tr("placed on") : QObject::tr("grasped with"),
                                         domain, vectorText(st.params));
}
}  // namespace

SceneTree::SceneTree(QWidget* parent) : QTreeWidget(parent) {
  setColumnCount(2);
  setHeaderLabels({tr("Item"), tr("Details")});
  header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  setUniformRowHeights(true);
  connect(this, &QTreeWidget::itemChanged, this, &SceneTree::changed);
}

void SceneTree::setScene(const Scene* scene) {
  filling_ = true;
  clear();
  if (!scene) {
    auto* none = new QTreeWidgetItem(this, QStringList{tr("No scene"), tr("File ▸ Open… (Ctrl+O)")});
    none->setDisabled(true);
    filling_ = false;
    return;
  }
  const Scene& s = *scene;
  auto* root = new QTreeWidgetItem(this, QStringList{QString::fromStdString(s.name),
                                                    QString::fromStdString(s.path)});
  root->setData(0, kLayerRole, -1);
  root->setData(0, kObstacleRole, -1);
  auto checkable = [](QTreeWidgetItem* item, Layer layer) {
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(0, Qt::Checked);
    item->setData(0, kLayerRole, static_cast<int>(layer));
  };

  auto* robot = add(root, tr("Robot"),
                    QStringLiteral("%1, %2 DoF").arg(QString::fromStdString(s.robot.name())).arg(s.robot.dof()));
  checkable(robot, Layer::Robot);
  const auto& links = s.robot.links();
  if (s.endEffector >= 0)
    add(robot, tr("End effector"), QString::fromStdString(links[static_cast<std::size_t>(s.endEffector)].name));
  auto* vars = add(robot, tr("Joints"), QString::number(s.robot.dof()));
  for (int i = 0; i < s.robot.dof(); ++i) {
    const Variable& v = s.robot.variables()[static_cast<std::size_t>(i)];
    const bool passive = std::find(s.passiveVariables.begin(), s.passiveVariables.end(), i) !=
                         s.passiveVariables.end();
    add(vars, QString::fromStdString(v.name),
        QStringLiteral("[%1, %2]%3%4")
            .arg(num(v.lower), num(v.upper))
            .arg(v.continuous ? tr(" continuous") : QString())
            .arg(passive ? tr(" · passive (IK)") : tr(" · active")));
  }
  auto* linkItems = add(robot, tr("Links"), QString::number(links.size()));
  for (const Link& l : links)
    add(linkItems, QString::fromStdString(l.name),
        tr("%1 visual, %2 collision shapes").arg(l.visual.size()).arg(l.collision.size()));

  auto* obstacles = add(root, tr("Obstacles"), QString::number(s.obstacles.size()));
  checkable(obstacles, Layer::Obstacles);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    QStringList shapes;
    for (const auto& g : o.geometries) shapes << shapeText(g);
    auto* item = add(obstacles, QString::fromStdString(o.name), shapes.join(QStringLiteral("; ")));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(0, Qt::Checked);
    item->setData(0, kObstacleRole, static_cast<int>(i));
  }

  QStringList objectShapes;
  for (const auto& g : s.object.geometries) objectShapes << shapeText(g);
  auto* object = add(root, tr("Object"), QString::fromStdString(s.object.name) + QStringLiteral(": ") +
                                             objectShapes.join(QStringLiteral("; ")));
  checkable(object, Layer::Object);

  auto* grasps = add(root, tr("Grasp domains"), QString::number(s.grasps.size()));
  for (const auto& g : s.grasps) addChain(add(grasps, QString::fromStdString(g.name)), g.chain);
  auto* placements = add(root, tr("Placement domains"), QString::number(s.placements.size()));
  for (const auto& p : s.placements)
    addChain(add(placements, QString::fromStdString(p.name),
                 tr("on %1, face %2 × %3 m")
                     .arg(QString::fromStdString(p.support), num(p.surfaceSize.x()), num(p.surfaceSize.y()))),
             p.chain);
  add(root, tr("Start"), stateText(s, s.start));
  auto* goal = add(root, tr("Goal"), stateText(s, s.goal) + tr("  (green ghost)"));
  checkable(goal, Layer::Goal);
  if (!s.warnings.empty() || !s.robot.warnings().empty()) {
    auto* w = add(root, tr("Warnings"), QString::number(s.warnings.size() + s.robot.warnings().size()));
    for (const auto& m : s.warnings) add(w, QString::fromStdString(m));
    for (const auto& m : s.robot.warnings()) add(w, QString::fromStdString(m));
  }
  root->setExpanded(true);
  robot->setExpanded(false);
  obstacles->setExpanded(true);
  filling_ = false;
}

void SceneTree::changed(QTreeWidgetItem* item, int column) {
  if (filling_ || column != 0 || !(item->flags() & Qt::ItemIsUserCheckable)) return;
  const bool on = item->checkState(0) == Qt::Checked;
  const int layer = item->data(0, kLayerRole).toInt();
  const int obstacle = item->data(0, kObstacleRole).toInt();
  if (obstacle >= 0) emit obstacleToggled(obstacle, on);
  else if (layer >= 0) emit layerToggled(static_cast<Layer>(layer), on);
}

}  // namespace regrasp::gui
