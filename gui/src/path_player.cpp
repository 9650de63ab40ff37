#include "regrasp/gui/path_player.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSlider>
#include <QStringList>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

namespace regrasp::gui {

namespace {
constexpr int kScrubSteps = 1000;

QString params(const VectorX& p) {
  QStringList parts;
  for (int i = 0; i < p.size(); ++i) parts << QString::number(p[i], 'f', 2);
  return parts.join(QStringLiteral(", "));
}

QString domainName(const Scene& s, const Segment& seg) {
  const bool transfer = seg.kind == Segment::Kind::Transfer;
  const auto i = static_cast<std::size_t>(seg.domain);
  if (transfer && seg.domain >= 0 && i < s.grasps.size()) return QString::fromStdString(s.grasps[i].name);
  if (!transfer && seg.domain >= 0 && i < s.placements.size())
    return QString::fromStdString(s.placements[i].name);
  return QStringLiteral("?");
}
}  // namespace

PathPlayer::PathPlayer(QWidget* parent) : QWidget(parent) {
  timer_ = new QTimer(this);
  timer_->setInterval(30);
  connect(timer_, &QTimer::timeout, this, &PathPlayer::tick);

  play_ = new QPushButton(tr("Play"), this);
  play_->setObjectName(QStringLiteral("playButton"));
  play_->setIcon(QIcon(QStringLiteral(":/icons/play.svg")));
  restart_ = new QPushButton(this);
  restart_->setIcon(QIcon(QStringLiteral(":/icons/restart.svg")));
  restart_->setToolTip(tr("Back to the start"));
  speed_ = new QComboBox(this);
  for (double s : {0.25, 0.5, 1.0, 2.0, 4.0}) speed_->addItem(QStringLiteral("%1×").arg(s), s);
  speed_->setCurrentIndex(2);
  speed_->setToolTip(tr("Playback speed"));
  export_ = new QPushButton(tr("Export JSON…"), this);
  export_->setIcon(QIcon(QStringLiteral(":/icons/export.svg")));
  scrub_ = new QSlider(Qt::Horizontal, this);
  scrub_->setObjectName(QStringLiteral("scrub"));
  scrub_->setRange(0, kScrubSteps);
  timeLabel_ = new QLabel(this);
  timeLabel_->setMinimumWidth(90);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  segments_ = new QListWidget(this);
  segments_->setObjectName(QStringLiteral("segments"));

  auto* controls = new QHBoxLayout;
  controls->addWidget(restart_);
  controls->addWidget(play_);
  controls->addWidget(speed_);
  controls->addStretch(1);
  controls->addWidget(export_);
  auto* scrubRow = new QHBoxLayout;
  scrubRow->addWidget(scrub_, 1);
  scrubRow->addWidget(timeLabel_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(status_);
  layout->addLayout(controls);
  layout->addLayout(scrubRow);
  layout->addWidget(segments_, 1);

  connect(play_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
  connect(restart_, &QPushButton::clicked, this, [this] { seek(0.0); });
  connect(export_, &QPushButton::clicked, this, &PathPlayer::exportRequested);
  connect(scrub_, &QSlider::valueChanged, this, [this](int v) {
    if (scrubbing_ || playback_.empty()) return;
    seek(playback_.duration() * v / kScrubSteps);
  });
  connect(segments_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row < static_cast<int>(rowTimes_.size()) && !scrubbing_) seek(rowTimes_[static_cast<std::size_t>(row)]);
  });
  clear(tr("No solution yet: grow a roadmap (Run, Step) and Solve (F6)."));
}

void PathPlayer::fillSegments(const Scene& scene, const ManipulationPath& path) {
  segments_->clear();
  rowTimes_.clear();
  for (std::size_t i = 0; i < path.segments.size(); ++i) {
    const Segment& seg = path.segments[i];
    const double start = playback_.segmentStart(static_cast<int>(i));
    const bool transfer = seg.kind == Segment::Kind::Transfer;
    if (i > 0 && path.segments[i - 1].kind != seg.kind) {
      // The event between two segments: grasp before a transfer, release after it.
      auto* ev = new QListWidgetItem(
          transfer ? tr("    ↑ grasp: %1 (%2)").arg(domainName(scene, seg), params(seg.params))
                   : tr("    ↓ release on %1 (%2)").arg(domainName(scene, seg), params(seg.params)),
          segments_);
      ev->setForeground(QColor(200, 140, 40));
      rowTimes_.push_back(start);
    }
    auto* item = new QListWidgetItem(
        tr("%1. %2 %3 %4 (%5) · %6 wp")
            .arg(i + 1)
            .arg(transfer ? tr("Transfer") : tr("Transit"))
            .arg(transfer ? tr("holding") : tr("on"))
            .arg(domainName(scene, seg), params(seg.params))
            .arg(seg.waypoints.size()),
        segments_);
    item->setToolTip(tr("%1 segment: the %2 %3, parameters (%4); %5 robot waypoints")
                         .arg(transfer ? tr("transfer") : tr("transit"))
                         .arg(transfer ? tr("robot holds the object with grasp") : tr("object rests on placement"))
                         .arg(domainName(scene, seg), params(seg.params))
                         .arg(seg.waypoints.size()));
    item->setForeground(transfer ? QColor(220, 90, 40) : QColor(60, 130, 210));
    rowTimes_.push_back(start);
  }
}

void PathPlayer::setPath(const Scene& scene, const ManipulationPath& path, const QString& status) {
  pause();
  playback_ = PathPlayback(scene, path);
  status_->setText(status);
  scrubbing_ = true;
  fillSegments(scene, path);
  scrubbing_ = false;
  const bool ok = !playback_.empty();
  for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(restart_),
                     static_cast<QWidget*>(scrub_), static_cast<QWidget*>(speed_)})
    w->setEnabled(ok);
  export_->setEnabled(true);
  seek(0.0);
}

void PathPlayer::clear(const QString& status) {
  pause();
  playback_ = PathPlayback();
  segments_->clear();
  rowTimes_.clear();
  status_->setText(status);
  for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(restart_),
                     static_cast<QWidget*>(scrub_), static_cast<QWidget*>(speed_),
                     static_cast<QWidget*>(export_)})
    w->setEnabled(false);
  t_ = 0.0;
  showTime();
}

bool PathPlayer::playing() const { return timer_->isActive(); }

void PathPlayer::play() {
  if (playback_.empty()) return;
  if (t_ >= playback_.duration()) t_ = 0.0;
  clock_.start();
  timer_->start();
  play_->setText(tr("Pause"));
  play_->setIcon(QIcon(QStringLiteral(":/icons/pause.svg")));
}

void PathPlayer::pause() {
  timer_->stop();
  play_->setText(tr("Play"));
  play_->setIcon(QIcon(QStringLiteral(":/icons/play.svg")));
}

void PathPlayer::tick() {
  const double dt = static_cast<double>(clock_.restart()) / 1000.0;
  const double speed = speed_->currentData().toDouble();
  double t = t_ + dt * speed;
  if (t >= playback_.duration()) {
    t = playback_.duration();
    pause();
  }
  seek(t);
}

void PathPlayer::seekFraction(double f) {
  if (!playback_.empty()) seek(playback_.duration() * std::clamp(f, 0.0, 1.0));
}

void PathPlayer::seek(double t) {
  if (playback_.empty()) return;
  t_ = std::clamp(t, 0.0, playback_.duration());
  const PathPlayback::Frame frame = playback_.at(t_);
  showTime();
  // Highlight the row of the active segment without seeking again.
  scrubbing_ = true;
  int row = 0;
  for (std::size_t r = 0; r < rowTimes_.size(); ++r)
    if (rowTimes_[r] <= t_ + 1e-9) row = static_cast<int>(r);
  segments_->setCurrentRow(row);
  scrubbing_ = false;
  emit frameChanged(frame);
}

void PathPlayer::showTime() {
  const double d = playback_.duration();
  timeLabel_->setText(QStringLiteral("%1 / %2 s").arg(t_, 0, 'f', 2).arg(d, 0, 'f', 2));
  scrubbing_ = true;
  scrub_->setValue(d > 0 ? static_cast<int>(std::lround(t_ / d * kScrubSteps)) : 0);
  scrubbing_ = false;
}

}  // namespace regrasp::gui
