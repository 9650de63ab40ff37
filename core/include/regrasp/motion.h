#pragma once
// Straight-line motions in the robot's joint space, checked at a bounded workspace resolution.
#include <vector>

#include "regrasp/collision.h"

namespace regrasp {

/// Bounds how far any point of the robot (and of a carried object) can move for a joint-space
/// step, from configuration-independent lever arms (triangle inequality along the tree).
class MotionMetric {
public:
  explicit MotionMetric(const Scene& scene);
  /// Upper bound (m) of the displacement of any robot point between a and b; with
  /// `carrying`, points of the grasped object too.
  double displacementBound(const VectorX& a, const VectorX& b, bool carrying) const;
  /// Number of equal sub-steps so no point moves more than `step` metres per sub-step (>= 1).
  int steps(const VectorX& a, const VectorX& b, double step, bool carrying) const;
  /// Lever arm (m per rad, or 1 per m) of each variable.
  const VectorX& leverArms(bool carrying) const { return carrying ? armsCarrying_ : arms_; }

private:
  const RobotModel& model_;
  VectorX arms_, armsCarrying_;
};

/// Which collision pairs a motion check considers.
enum class CheckScope {
  Full,         // robot self + obstacles + object
  RobotOnly,    // robot among obstacles (static roadmap)
  ObjectOnly,   // pairs involving the object (labelling static-roadmap edges)
};

/// The path validator's resolution, as a fraction of step_size: planners check what they return
/// at this step so the validator accepts it.
constexpr double kValidationResolution = 0.5;

struct SegmentCheck {
  double step = 0.02;           // m: max point displacement between two checked states
  CheckScope scope = CheckScope::Full;
  bool checkEnds = false;       // the end states are usually known to be valid already
};

/// Checks the straight joint-space segment a -> b (interpolated with RobotModel::interpolate)
/// in bisection order (rejects colliding segments early). Counts one check per state.
bool segmentValid(CollisionContext& ctx, const MotionMetric& metric, const VectorX& a,
                  const VectorX& b, const ObjectState& object, const SegmentCheck& check);

/// The motion a -> b checked as the path validator checks it (Full scope, kValidationResolution
/// of `stepSize`): what planners return must pass this.
inline bool segmentValidForValidator(CollisionContext& ctx, const MotionMetric& metric, const VectorX& a,
                                     const VectorX& b, const ObjectState& object, double stepSize) {
  SegmentCheck check;
  check.step = kValidationResolution * stepSize;
  check.scope = CheckScope::Full;
  return segmentValid(ctx, metric, a, b, object, check);
}

/// Validity of one state under a scope. Counts one check.
bool stateValid(CollisionContext& ctx, const VectorX& q, const ObjectState& object, CheckScope scope);

/// Sum of joint-space distances along a waypoint list.
double pathLength(const RobotModel& model, const std::vector<VectorX>& path);

}  // namespace regrasp
