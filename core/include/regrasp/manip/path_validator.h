#pragma once
// Independent re-check of a manipulation path against its scene: continuity, joint limits,
// manipulation constraints (paper §3.2) and collisions at a fine resolution.
#include <memory>
#include <string>

#include "regrasp/collision.h"
#include "regrasp/manip/manipulation_path.h"
#include "regrasp/stop.h"

namespace regrasp {

/// The first violation found, with where it is.
struct Violation {
  int segment = -1;   // -1: the whole result (e.g. start echo)
  int waypoint = -1;  // -1: the segment as a whole
  std::string what;
  std::string describe() const;
};

struct ValidationReport {
  bool valid = true;
  bool stopped = false;  // `stop` fired before every state was checked: not a verdict
  Violation first;
  std::uint64_t statesChecked = 0;
  double resolution = 0.0;  // m between checked states
};

/// Validates results without any planner code: its own interpolation, its own checks.
/// Resolution: half the scene's step_size, i.e. no point of the robot or carried object moves
/// more than step_size / 2 between two checked states (MotionMetric bound).
class PathValidator {
public:
  explicit PathValidator(std::shared_ptr<const Scene> scene);
  ~PathValidator();
  /// Polls `stop` at every checked state; a stopped report is neither valid nor a violation.
  ValidationReport validate(const PlanResult& result, const StopCondition& stop = StopCondition()) const;
  static constexpr double kContinuityTolerance = 1e-6;  // rad / m between joined waypoints
  static constexpr double kObjectTolerance = 1e-5;      // m / rad on object poses at events

private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<CollisionWorld> world_;
};

}  // namespace regrasp
