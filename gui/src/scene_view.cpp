#include "regrasp/gui/scene_view.h"

#include <osg/ComputeBoundsVisitor>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineStipple>
#include <osg/LineWidth>
#include <osg/Light>
#include <osg/LightModel>
#include <osg/LightSource>

#include <algorithm>
#include <cmath>
#include <set>

#include "regrasp/gui/osg_shapes.h"

namespace regrasp::gui {

namespace {

void setShown(osg::Node& n, bool shown) { n.setNodeMask(shown ? ~0u : 0u); }

Rgba colorFor(const Geometry& g, const Rgba& role, bool roleColors) {
  if (g.placeholder) return {1.0f, 0.0f, 1.0f, 0.5f};  // missing visual mesh: magenta marker
  if (roleColors || isDefaultColor(g.rgba)) return role;
  return g.rgba.cast<float>();
}
}  // namespace

SceneView::SceneView() : root_(new osg::Group) {
  root_->setName("studio");
  // A fixed key light from above, in addition to the viewer's headlight (light 0): surfaces
  // facing up stay readable from any viewpoint and vertical faces get some contrast.
  osg::ref_ptr<osg::Light> key = new osg::Light(1);
  key->setPosition(osg::Vec4(0.35f, -0.5f, 1.0f, 0.0f));
  key->setDiffuse(osg::Vec4(0.55f, 0.55f, 0.52f, 1.0f));
  key->setAmbient(osg::Vec4(0.18f, 0.18f, 0.2f, 1.0f));
  key->setSpecular(osg::Vec4(0.2f, 0.2f, 0.2f, 1.0f));
  osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
  source->setLight(key);
  source->setReferenceFrame(osg::LightSource::ABSOLUTE_RF);
  root_->addChild(source);
  osg::StateSet* ss = root_->getOrCreateStateSet();
  ss->setMode(GL_LIGHT1, osg::StateAttribute::ON);
  ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  osg::ref_ptr<osg::LightModel> model = new osg::LightModel;
  model->setTwoSided(true);  // meshes with inconsistent winding still shade
  model->setAmbientIntensity(osg::Vec4(0.25f, 0.25f, 0.27f, 1.0f));
  ss->setAttributeAndModes(model);

  for (std::size_t i = 0; i < kLayers; ++i) {
    layers_[i] = new osg::Group;
    root_->addChild(layers_[i]);
    visible_[i] = true;
  }
  roadmap_ = std::make_unique<RoadmapNode>();
  layer(Layer::Roadmap)->addChild(roadmap_->root());
  makeGhost(*layer(Layer::Goal)->getOrCreateStateSet(), options_.palette.goalGhost);
  makeGhost(*layer(Layer::Preview)->getOrCreateStateSet(), options_.palette.ghostRobot);
  rebuild();
}

SceneView::~SceneView() = default;

void SceneView::setScene(std::shared_ptr<const Scene> scene, const SceneViewOptions& options) {
  scene_ = std::move(scene);
  options_ = options;
  rebuild();
}

osg::ref_ptr<osg::Node> SceneView::obstacleNode(const Obstacle& o, const Rgba& roleColor) const {
  osg::ref_ptr<osg::MatrixTransform> xf = new osg::MatrixTransform(toOsg(o.pose));
  xf->setName(o.name);
  for (const auto& g : o.geometries)
    xf->addChild(shapeNode(g, colorFor(g, roleColor, options_.roleColors)));
  return xf;
}

void SceneView::rebuild() {
  for (auto l : {Layer::Grid, Layer::Obstacles, Layer::Robot, Layer::Object, Layer::Goal,
                 Layer::Preview, Layer::Path})
    layer(l)->removeChildren(0, layer(l)->getNumChildren());
  obstacleNodes_.clear();
  robot_.reset();
  goalRobot_.reset();
  previewRobot_.reset();
  object_ = goalObject_ = previewObject_ = nullptr;
  roadmap_->update(RoadmapSnapshot{}, RoadmapStyle{});
  previewSet_ = false;

  if (!scene_) {
    layer(Layer::Grid)->addChild(gridNode(4.0, 0.25, options_.palette.grid));
    setLayerVisible(Layer::Preview, visible_[static_cast<std::size_t>(Layer::Preview)]);
    return;
  }
  const Scene& s = *scene_;
  const Palette& pal = options_.palette;

  std::set<std::string> supports;
  for (const auto& p : s.placements) supports.insert(p.support);
  for (const auto& o : s.obstacles) {
    auto node = obstacleNode(o, supports.count(o.name) ? pal.support : pal.obstacle);
    layer(Layer::Obstacles)->addChild(node);
    obstacleNodes_.push_back(node);
  }

  // Link shapes, shared by the solid robot and its ghosts.
  std::set<int> gripper(s.gripperLinks.begin(), s.gripperLinks.end());
  std::vector<osg::ref_ptr<osg::Node>> linkShapes;
  for (std::size_t i = 0; i < s.robot.links().size(); ++i) {
    const Link& link = s.robot.links()[i];
    const bool anyPlaceholder = std::any_of(link.visual.begin(), link.visual.end(),
                                            [](const Geometry& g) { return g.placeholder; });
    // A missing visual mesh falls back to the collision shapes, which always exist.
    const auto& shapes = options_.collisionGeometry || link.visual.empty() ||
                                 (anyPlaceholder && !link.collision.empty())
                             ? link.collision
                             : link.visual;
    const Rgba role = gripper.count(static_cast<int>(i)) ? pal.gripper : pal.robot;
    osg::ref_ptr<osg::Group> group = new osg::Group;
    for (const auto& g : shapes) group->addChild(shapeNode(g, colorFor(g, role, options_.roleColors)));
    // Shapes the scene fixes to the link (robot.link_shapes, e.g. a gripper the URDF lacks).
    for (const auto& lg : s.linkGeometries)
      if (lg.link == static_cast<int>(i)) group->addChild(shapeNode(lg.geometry, colorFor(lg.geometry, role, options_.roleColors)));
    linkShapes.push_back(group->getNumChildren() ? group : nullptr);
  }
  robot_ = std::make_unique<RobotNode>(s, linkShapes);
  goalRobot_ = std::make_unique<RobotNode>(s, linkShapes);
  previewRobot_ = std::make_unique<RobotNode>(s, linkShapes);
  layer(Layer::Robot)->addChild(robot_->root());
  layer(Layer::Goal)->addChild(goalRobot_->root());
  layer(Layer::Preview)->addChild(previewRobot_->root());

  osg::ref_ptr<osg::Group> objectShapes = new osg::Group;
  for (const auto& g : s.object.geometries)
    objectShapes->addChild(shapeNode(g, colorFor(g, pal.object, options_.roleColors)));
  object_ = new osg::MatrixTransform;
  goalObject_ = new osg::MatrixTransform;
  previewObject_ = new osg::MatrixTransform;
  for (auto* xf : {object_.get(), goalObject_.get(), previewObject_.get()}) xf->addChild(objectShapes);
  layer(Layer::Object)->addChild(object_);
  layer(Layer::Goal)->addChild(goalObject_);
  // The previewed object is tinted apart from the previewed robot.
  osg::ref_ptr<osg::Group> tinted = new osg::Group;
  makeGhost(*tinted->getOrCreateStateSet(), pal.ghostObject);
  tinted->addChild(previewObject_);
  layer(Layer::Preview)->addChild(tinted);

  if (s.goal.robot.size() == s.robot.dof()) {
    goalRobot_->setConfiguration(s.goal.robot);
    goalObject_->setMatrix(toOsg(s.objectPose(s.goal, s.goal.robot)));
  }
  showStart();

  // Grid just under the lowest point of the scene, spanning its footprint generously.
  const osg::BoundingBox box = contentBounds();
  const double extent =
      box.valid() ? std::max(2.0, 1.5 * std::max(box.xMax() - box.xMin(), box.yMax() - box.yMin())) : 4.0;
  const double spacing = extent > 8 ? 1.0 : (extent > 3 ? 0.25 : 0.1);
  osg::ref_ptr<osg::MatrixTransform> grid = new osg::MatrixTransform(osg::Matrixd::translate(
      box.valid() ? box.center().x() : 0.0, box.valid() ? box.center().y() : 0.0,
      box.valid() ? box.zMin() - 0.002 : 0.0));
  grid->addChild(gridNode(extent, spacing, pal.grid));
  layer(Layer::Grid)->addChild(grid);
  setLayerVisible(Layer::Preview, visible_[static_cast<std::size_t>(Layer::Preview)]);
}

void SceneView::showState(const VectorX& q, const Pose& object) {
  if (!robot_) return;
  robot_->setConfiguration(q);
  object_->setMatrix(toOsg(object));
}

void SceneView::showStart() {
  if (!scene_ || scene_->start.robot.size() != scene_->robot.dof()) return;
  showState(scene_->start.robot, scene_->objectPose(scene_->start, scene_->start.robot));
}

void SceneView::setPreview(const VectorX& q, const Pose& object) {
  if (!previewRobot_) return;
  previewRobot_->setConfiguration(q);
  previewObject_->setMatrix(toOsg(object));
  previewSet_ = true;
  setLayerVisible(Layer::Preview, visible_[static_cast<std::size_t>(Layer::Preview)]);
}

void SceneView::clearPreview() {
  previewSet_ = false;
  setLayerVisible(Layer::Preview, visible_[static_cast<std::size_t>(Layer::Preview)]);
}

bool SceneView::previewVisible() const {
  return previewSet_ && visible_[static_cast<std::size_t>(Layer::Preview)];
}

void SceneView::setLayerVisible(Layer l, bool visible) {
  visible_[static_cast<std::size_t>(l)] = visible;
  const bool shown = visible && (l != Layer::Preview || previewSet_);
  setShown(*layer(l), shown);
}

bool SceneView::layerVisible(Layer l) const { return visible_[static_cast<std::size_t>(l)]; }

void SceneView::setObstacleVisible(int index, bool visible) {
  if (index >= 0 && index < static_cast<int>(obstacleNodes_.size()))
    setShown(*obstacleNodes_[static_cast<std::size_t>(index)], visible);
}

void SceneView::setPathTrace(const std::vector<std::vector<Vec3>>& transfer,
                             const std::vector<std::vector<Vec3>>& transit) {
  osg::Group* g = layer(Layer::Path);
  g->removeChildren(0, g->getNumChildren());
  auto lines = [&](const std::vector<std::vector<Vec3>>& polylines, const Rgba& color, float width,
                   bool dotted) {
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (const auto& line : polylines) {
      if (line.size() < 2) continue;
      const int first = static_cast<int>(v->size());
      for (const auto& p : line) v->push_back(toOsg(p));
      geom->addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, first, static_cast<int>(line.size())));
    }
    geom->setVertexArray(v);
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(toOsg(color));
    geom->setColorArray(c, osg::Array::BIND_OVERALL);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geom);
    osg::StateSet* ss = geode->getOrCreateStateSet();
    ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    ss->setAttributeAndModes(new osg::LineWidth(width));
    if (dotted) ss->setAttributeAndModes(new osg::LineStipple(2, 0x3333));
    g->addChild(geode);
  };
  const Palette& pal = options_.palette;
  lines(transfer, pal.object, 3.5f, false);
  lines(transit, Rgba(0.85f, 0.88f, 0.92f, 1.0f), 1.5f, true);
}

void SceneView::setRoadmap(const RoadmapSnapshot& snapshot, const RoadmapStyle& style,
                           const std::unordered_set<int>& highlight) {
  roadmap_->update(snapshot, style, highlight);
}

osg::BoundingBox SceneView::contentBounds() const {
  osg::ComputeBoundsVisitor v;
  for (auto l : {Layer::Obstacles, Layer::Robot, Layer::Object}) {
    osg::Node* n = layer(l);
    const auto mask = n->getNodeMask();
    n->setNodeMask(~0u);  // hidden layers still count: framing should not jump
    n->accept(v);
    n->setNodeMask(mask);
  }
  return v.getBoundingBox();
}

float SceneView::suggestedNodeRadius() const {
  const osg::BoundingBox box = contentBounds();
  if (!box.valid()) return 0.02f;
  return std::clamp(static_cast<float>(box.radius() * 0.016), 0.005f, 0.1f);
}

}  // namespace regrasp::gui
