#include "regrasp/gui/path_playback.h"

#include <algorithm>

#include "regrasp/kinematics.h"

namespace regrasp::gui {

PathPlayback::PathPlayback(const Scene& scene, const ManipulationPath& path, Options options)
    : scene_(&scene), path_(path) {
  double t = 0.0;
  for (std::size_t i = 0; i < path_.segments.size(); ++i) {
    const Segment& s = path_.segments[i];
    if (s.waypoints.empty()) continue;
    if (!segments_.empty()) t += options.eventPause;
    Timed timed;
    timed.segment = static_cast<int>(i);
    timed.start = t;
    double length = 0.0;
    timed.cumulative.push_back(0.0);
    for (std::size_t w = 1; w < s.waypoints.size(); ++w) {
      length += scene.robot.distance(s.waypoints[w - 1], s.waypoints[w]);
      timed.cumulative.push_back(length);
    }
    for (double& c : timed.cumulative) c = length > 0 ? c / length : 0.0;
    t += std::max(options.minSegment, length / std::max(1e-9, options.jointSpeed));
    timed.end = t;
    segments_.push_back(std::move(timed));
  }
  duration_ = t;
}

double PathPlayback::segmentStart(int i) const {
  for (const Timed& t : segments_)
    if (t.segment >= i) return t.start;
  return duration_;
}

Pose PathPlayback::objectPose(const Segment& s, const VectorX& q) const {
  ManipulationState state;
  state.robot = q;
  state.mode = s.kind == Segment::Kind::Transfer ? ManipulationState::Mode::Grasped
                                                 : ManipulationState::Mode::Placed;
  state.domain = s.domain;
  state.params = s.params;
  return scene_->objectPose(state, q);
}

PathPlayback::Frame PathPlayback::at(double t) const {
  Frame f;
  if (segments_.empty()) return f;
  t = std::clamp(t, 0.0, duration_);
  // During the pause before a segment, the previous one holds its last state.
  std::size_t i = 0;
  while (i + 1 < segments_.size() && t >= segments_[i + 1].start) ++i;
  const Timed& seg = segments_[i];
  const Segment& segment = path_.segments[static_cast<std::size_t>(seg.segment)];
  const auto& wp = segment.waypoints;
  const double span = seg.end - seg.start;
  const double u = span > 0 ? std::clamp((t - seg.start) / span, 0.0, 1.0) : 1.0;
  auto it = std::upper_bound(seg.cumulative.begin(), seg.cumulative.end(), u);
  std::size_t k = static_cast<std::size_t>(std::distance(seg.cumulative.begin(), it));
  if (k == 0) k = 1;
  if (k >= wp.size()) {
    f.q = wp.back();
  } else {
    const double a = seg.cumulative[k - 1], b = seg.cumulative[k];
    const double local = b > a ? (u - a) / (b - a) : 1.0;
    f.q = scene_->robot.interpolate(wp[k - 1], wp[k], local);
  }
  f.segment = seg.segment;
  f.kind = segment.kind;
  f.object = objectPose(segment, f.q);
  return f;
}

}  // namespace regrasp::gui

namespace regrasp::gui {

PathPlayback::Traces PathPlayback::traces(int samples) const {
  Traces out;
  if (segments_.empty()) return out;
  samples = std::max(2, samples);
  KinematicsData kin(scene_->robot);
  for (const Timed& seg : segments_) {
    std::vector<Vec3> line;
    const bool transfer = path_.segments[static_cast<std::size_t>(seg.segment)].kind == Segment::Kind::Transfer;
    for (int k = 0; k < samples; ++k) {
      const double t = seg.start + (seg.end - seg.start) * k / (samples - 1);
      const Frame f = at(std::min(t, seg.end - 1e-9 * (seg.end - seg.start)));
      if (transfer) {
        line.push_back(f.object.translation());
      } else {
        forwardKinematics(scene_->robot, scene_->robotBase, f.q, kin);
        line.push_back((kin.linkPoses[static_cast<std::size_t>(scene_->endEffector)] * scene_->tool).translation());
      }
    }
    (transfer ? out.transfer : out.transit).push_back(std::move(line));
  }
  return out;
}

}  // namespace regrasp::gui
