#pragma once
// The path player dock: animates a manipulation path, with its segments and grasp events.
#include <QElapsedTimer>
#include <QWidget>
#include <vector>

#include "regrasp/gui/path_playback.h"

class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSlider;
class QTimer;

namespace regrasp::gui {

/// Play / pause, speed, a scrub slider and the segment list (transit, transfer, and the grasp and
/// release events between them). Emits the frame to draw; the robot carries the object in transfer.
class PathPlayer : public QWidget {
  Q_OBJECT
public:
  explicit PathPlayer(QWidget* parent = nullptr);
  /// A new path to play (stops playback, shows its first frame); `status` describes the result.
  void setPath(const Scene& scene, const ManipulationPath& path, const QString& status);
  void clear(const QString& status = {});
  bool hasPath() const { return !playback_.empty(); }
  void play();
  void pause();
  bool playing() const;
  /// Jumps to a fraction (0..1) of the whole path.
  void seekFraction(double f);
  void seek(double t);
  double time() const { return t_; }
  const PathPlayback& playback() const { return playback_; }

signals:
  void frameChanged(const regrasp::gui::PathPlayback::Frame& frame);
  void exportRequested();

private:
  void tick();
  void showTime();
  void fillSegments(const Scene& scene, const ManipulationPath& path);
  PathPlayback playback_;
  std::vector<double> rowTimes_;  // start time of each row of the segment list
  double t_ = 0.0;
  QTimer* timer_;
  QElapsedTimer clock_;
  QPushButton *play_, *restart_, *export_;
  QComboBox* speed_;
  QSlider* scrub_;
  QLabel *timeLabel_, *status_;
  QListWidget* segments_;
  bool scrubbing_ = false;
};

}  // namespace regrasp::gui
