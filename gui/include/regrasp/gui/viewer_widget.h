#pragma once
// OpenSceneGraph viewer inside a QOpenGLWidget (no osgQt on Debian 12): an embedded graphics
// window driven single-threaded from paintGL, orbit / pan / zoom with the mouse.
#include <QOpenGLWidget>
#include <osg/BoundingBox>
#include <osg/ref_ptr>
#include <osgGA/OrbitManipulator>
#include <osgViewer/GraphicsWindow>
#include <osgViewer/Viewer>

#include "regrasp/gui/colors.h"

class QLabel;

namespace regrasp::gui {

/// Camera directions the View menu offers. Z is up, as in the scene files.
enum class ViewPreset { Iso, Front, Back, Left, Right, Top };

/// The 3D view. Left drag orbits about a fixed vertical axis, middle drag (or shift + left) pans,
/// right drag and the wheel zoom.
class ViewerWidget : public QOpenGLWidget {
  Q_OBJECT
public:
  explicit ViewerWidget(QWidget* parent = nullptr);
  ~ViewerWidget() override;

  void setSceneData(osg::Node* node);
  void setBackground(const Rgba& color);
  /// Bounds to frame for presets and fit.
  void setContentBounds(const osg::BoundingBox& box) { bounds_ = box; }
  /// Looks at the content bounds from `preset`, the whole box in view.
  void setView(ViewPreset preset);
  /// Keeps the viewing direction, frames the content bounds.
  void fitToScene();
  /// Moves the camera towards its centre by `factor` (> 1 closer).
  void zoom(double factor);
  /// A text centred over the view (empty hides it): e.g. how to open a scene.
  void setHint(const QString& text);
  /// Renders one frame now and returns it (what --screenshot saves).
  QImage renderImage();
  int framesRendered() const { return frames_; }
  osgGA::OrbitManipulator* manipulator() const { return manipulator_.get(); }
  osg::Camera* camera() const { return viewer_->getCamera(); }

signals:
  void frameRendered();

protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

private:
  int button(const QMouseEvent* e) const;
  void updateProjection(int w, int h);
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osgGA::OrbitManipulator> manipulator_;
  osg::BoundingBox bounds_;
  ViewPreset preset_ = ViewPreset::Iso;
  QLabel* hint_ = nullptr;
  int frames_ = 0;
  double fovy_ = 35.0;
};

}  // namespace regrasp::gui
