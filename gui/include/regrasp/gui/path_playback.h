#pragma once
// Time parametrisation of a manipulation path for the path player.
#include <vector>

#include "regrasp/manip/manipulation_path.h"

namespace regrasp::gui {

/// Plays a manipulation path at a constant joint speed: the robot configuration, the object
/// pose (resting at its placement in transit, carried by the gripper in transfer) and the
/// active segment at any time. Each grasp / release event holds for `eventPause` seconds so the
/// change of mode can be seen.
class PathPlayback {
public:
  struct Options {
    double jointSpeed = 1.0;   // rad/s (or m/s) along the robot's joint-space distance
    double minSegment = 0.25;  // s: a segment never plays shorter than this
    double eventPause = 0.4;   // s at each grasp or release
  };
  struct Frame {
    VectorX q;                 // robot configuration
    Pose object = Pose::Identity();
    int segment = -1;
    Segment::Kind kind = Segment::Kind::Transit;
  };

  PathPlayback() = default;
  PathPlayback(const Scene& scene, const ManipulationPath& path) : PathPlayback(scene, path, Options{}) {}
  PathPlayback(const Scene& scene, const ManipulationPath& path, Options options);

  const ManipulationPath& path() const { return path_; }
  bool empty() const { return segments_.empty(); }
  double duration() const { return duration_; }
  /// Start time of path segment i (after the event pause that precedes it); segments without
  /// waypoints take no time.
  double segmentStart(int i) const;
  /// The state at time t (clamped to [0, duration]).
  Frame at(double t) const;

  /// Polylines of the whole path, one per segment: the object's origin in each transfer, the
  /// tool's origin in each transit. `samples` points per segment (at least 2).
  struct Traces {
    std::vector<std::vector<Vec3>> transfer, transit;
  };
  Traces traces(int samples = 120) const;

private:
  struct Timed {
    int segment = -1;                // index into path_.segments
    double start = 0.0, end = 0.0;
    std::vector<double> cumulative;  // normalised arc length at each waypoint, 0..1
  };
  Pose objectPose(const Segment& s, const VectorX& q) const;
  const Scene* scene_ = nullptr;  // outlives the playback (the studio keeps the scene alive)
  ManipulationPath path_;
  std::vector<Timed> segments_;
  double duration_ = 0.0;
};

}  // namespace regrasp::gui
