#include "regrasp/gui/viewer_widget.h"

#include <QLabel>
#include <QMouseEvent>
#include <QWheelEvent>
#include <osg/Camera>
#include <osgViewer/ViewerEventHandlers>

#include <algorithm>
#include <cmath>

namespace regrasp::gui {

ViewerWidget::ViewerWidget(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setMinimumSize(200, 150);
  viewer_ = new osgViewer::Viewer;
  viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  // Render only when asked (paintGL); the viewer must not spin its own loop.
  viewer_->setRunFrameScheme(osgViewer::ViewerBase::ON_DEMAND);
  viewer_->setKeyEventSetsDone(0);
  viewer_->setQuitEventSetsDone(false);
  window_ = viewer_->setUpViewerAsEmbeddedInWindow(0, 0, std::max(1, width()), std::max(1, height()));
  osg::Camera* cam = viewer_->getCamera();
  cam->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  manipulator_ = new osgGA::OrbitManipulator;
  manipulator_->setAllowThrow(false);
  manipulator_->setVerticalAxisFixed(true);
  manipulator_->setWheelZoomFactor(-0.1);  // wheel forward zooms in
  manipulator_->setAutoComputeHomePosition(false);
  viewer_->setCameraManipulator(manipulator_, false);
  setBackground(Palette{}.background);

  hint_ = new QLabel(this);
  hint_->setAlignment(Qt::AlignCenter);
  hint_->setWordWrap(true);
  hint_->setStyleSheet(QStringLiteral(
      "QLabel { color: #d8dde6; background: rgba(20,22,26,170); border-radius: 8px;"
      " padding: 18px; font-size: 15px; }"));
  hint_->hide();
}

ViewerWidget::~ViewerWidget() {
  // The GL objects belong to this widget's context; make it current while OSG releases them.
  makeCurrent();
  viewer_->setSceneData(nullptr);
  doneCurrent();
}

void ViewerWidget::setSceneData(osg::Node* node) {
  viewer_->setSceneData(node);
  update();
}

void ViewerWidget::setBackground(const Rgba& c) {
  viewer_->getCamera()->setClearColor(osg::Vec4(c[0], c[1], c[2], c[3]));
  update();
}

void ViewerWidget::setHint(const QString& text) {
  hint_->setText(text);
  hint_->setVisible(!text.isEmpty());
  if (!text.isEmpty()) {
    const int w = std::min(width() - 40, 520);
    hint_->setFixedWidth(std::max(100, w));
    hint_->adjustSize();
    hint_->move((width() - hint_->width()) / 2, (height() - hint_->height()) / 2);
  }
}

void ViewerWidget::resizeEvent(QResizeEvent* e) {
  QOpenGLWidget::resizeEvent(e);
  if (!hint_->isHidden()) setHint(hint_->text());
}

void ViewerWidget::setView(ViewPreset preset) {
  preset_ = preset;
  osg::Vec3d dir, up(0, 0, 1);
  switch (preset) {
    case ViewPreset::Iso: dir = osg::Vec3d(0.75, -1.3, 0.85); break;
    case ViewPreset::Front: dir = osg::Vec3d(0, -1, 0.08); break;
    case ViewPreset::Back: dir = osg::Vec3d(0, 1, 0.08); break;
    case ViewPreset::Left: dir = osg::Vec3d(-1, 0, 0.08); break;
    case ViewPreset::Right: dir = osg::Vec3d(1, 0, 0.08); break;
    case ViewPreset::Top: dir = osg::Vec3d(0, -0.001, 1); up = osg::Vec3d(0, 1, 0); break;
  }
  dir.normalize();
  osg::BoundingBox box = bounds_;
  if (!box.valid()) box = osg::BoundingBox(-1.5, -1.5, 0, 1.5, 1.5, 0.5);  // the empty grid
  // The smallest distance from which every corner of the box is inside the view frustum, then
  // the look-at point shifted so the box's picture is centred (a tall thin robot over a wide floor
  // otherwise leaves an empty band at the top).
  const double aspect = height() > 0 ? static_cast<double>(width()) / height() : 1.0;
  const double tanY = std::tan(osg::DegreesToRadians(fovy_ / 2.0));
  const double tanX = tanY * aspect;
  osg::Vec3d right = up ^ dir;  // dir points from the centre to the eye
  right.normalize();
  osg::Vec3d trueUp = dir ^ right;
  trueUp.normalize();
  osg::Vec3d centre = box.center();
  double distance = 0.1;
  for (int pass = 0; pass < 3; ++pass) {
    distance = 0.1;
    for (unsigned i = 0; i < 8; ++i) {
      const osg::Vec3d p = osg::Vec3d(box.corner(i)) - centre;
      const double depthOffset = p * dir;  // towards the eye
      distance = std::max(distance, std::abs(p * right) / tanX + depthOffset);
      distance = std::max(distance, std::abs(p * trueUp) / tanY + depthOffset);
    }
    // Projected extent of the corners at that distance, in normalised screen units.
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (unsigned i = 0; i < 8; ++i) {
      const osg::Vec3d p = osg::Vec3d(box.corner(i)) - centre;
      const double depth = distance - p * dir;
      const double x = (p * right) / (depth * tanX), y = (p * trueUp) / (depth * tanY);
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
    const double dx = (xmin + xmax) / 2 * distance * tanX, dy = (ymin + ymax) / 2 * distance * tanY;
    centre += right * dx + trueUp * dy;
  }
  distance *= 1.04;  // a small margin
  const osg::Vec3d eye = centre + dir * distance;
  manipulator_->setHomePosition(eye, centre, up);
  manipulator_->setTransformation(eye, centre, up);
  update();
}

void ViewerWidget::zoom(double factor) {
  if (factor <= 0) return;
  manipulator_->setDistance(manipulator_->getDistance() / factor);
  update();
}

void ViewerWidget::fitToScene() { setView(preset_); }

QImage ViewerWidget::renderImage() { return grabFramebuffer(); }

void ViewerWidget::initializeGL() {}

void ViewerWidget::paintGL() {
  // Qt renders into its own FBO, which OSG must bind instead of the window's framebuffer.
  window_->setDefaultFboId(defaultFramebufferObject());
  viewer_->frame();
  ++frames_;
  emit frameRendered();
}

void ViewerWidget::updateProjection(int w, int h) {
  osg::Camera* cam = viewer_->getCamera();
  cam->setViewport(0, 0, w, h);
  cam->setProjectionMatrixAsPerspective(fovy_, h > 0 ? static_cast<double>(w) / h : 1.0, 0.01, 100.0);
}

void ViewerWidget::resizeGL(int w, int h) {
  const double r = devicePixelRatioF();
  const int pw = static_cast<int>(w * r), ph = static_cast<int>(h * r);
  window_->getEventQueue()->windowResize(0, 0, pw, ph);
  window_->resized(0, 0, pw, ph);
  updateProjection(pw, ph);
}

int ViewerWidget::button(const QMouseEvent* e) const {
  // OSG: 1 left (orbit), 2 middle (pan), 3 right (zoom). Shift + left pans, for trackpads.
  switch (e->button() != Qt::NoButton ? e->button() : Qt::NoButton) {
    case Qt::LeftButton: return (e->modifiers() & Qt::ShiftModifier) ? 2 : 1;
    case Qt::MiddleButton: return 2;
    case Qt::RightButton: return 3;
    default: return 0;
  }
}

void ViewerWidget::mousePressEvent(QMouseEvent* e) {
  const double r = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonPress(static_cast<float>(e->x() * r),
                                             static_cast<float>(e->y() * r),
                                             static_cast<unsigned>(button(e)));
  update();
}

void ViewerWidget::mouseReleaseEvent(QMouseEvent* e) {
  const double r = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonRelease(static_cast<float>(e->x() * r),
                                               static_cast<float>(e->y() * r),
                                               static_cast<unsigned>(button(e)));
  update();
}

void ViewerWidget::mouseMoveEvent(QMouseEvent* e) {
  const double r = devicePixelRatioF();
  window_->getEventQueue()->mouseMotion(static_cast<float>(e->x() * r),
                                        static_cast<float>(e->y() * r));
  update();
}

void ViewerWidget::mouseDoubleClickEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) fitToScene();
}

void ViewerWidget::wheelEvent(QWheelEvent* e) {
  const auto motion = e->angleDelta().y() > 0 ? osgGA::GUIEventAdapter::SCROLL_UP
                                              : osgGA::GUIEventAdapter::SCROLL_DOWN;
  window_->getEventQueue()->mouseScroll(motion);
  update();
}

}  // namespace regrasp::gui
