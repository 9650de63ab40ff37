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
  /// Lever arm (m per rad, or 1 per m) of each variable; `carrying`: with any grasp of any
  /// grasp domain (the farthest of a 3^d grid of each domain's parameters).
  const VectorX& leverArms(bool carrying) const { return carrying ? armsCarrying_ : arms_; }
  /// Lever arms of a motion with `object`: the robot's alone unless it is held, then with that
  /// grasp's own reach (its frame's distance from the end effector's plus the object's radius),
  /// often much shorter than the farthest grasp's: a bar held at its middle, not at an end.
  VectorX leverArms(const ObjectState& object) const;
  /// The bound and the sub-steps for given lever arms, and the sub-steps of a motion with `object`.
  double displacementBound(const VectorX& a, const VectorX& b, const VectorX& arms) const;
  int steps(const VectorX& a, const VectorX& b, double step, const VectorX& arms) const;
  int steps(const VectorX& a, const VectorX& b, double step, const ObjectState& object) const;

private:
  const RobotModel& model_;
  VectorX arms_, armsCarrying_;
  /// The joints above the end effector, lowest first: a carried reach c adds to each the arm
  /// max(reach, c + offset) - reach, times the weight of each variable it drives.
  struct CarryJoint {
    double reach = 0.0;   // of the joint's child subtree without a carried object
    double origin = 0.0;  // length of the joint's origin, added to the offset of the next one up
    std::vector<std::pair<int, double>> weights;  // (variable, weight)
  };
  std::vector<CarryJoint> carryChain_;
  Pose tool_;
  double objectRadius_ = 0.0;
};

/// The path validator's resolution, as a fraction of step_size: planners check what they return
/// at this step so the validator accepts it.
constexpr double kValidationResolution = 0.5;

struct SegmentCheck {
  double step = 0.02;           // m: max point displacement between two checked states
  CheckScope scope = CheckScope::Full;
  bool checkEnds = false;       // the end states are usually known to be valid already
};

/// The interior states of the n-step straight motion a -> b in bisection order (the midpoint,
/// then the middles of what its certificate leaves unknown on either side, ...: a colliding
/// motion is rejected ~20x sooner than walking it), each checked with a certificate
/// (CollisionContext::certifiedValid) and skipped when an earlier one's certificate proves it
/// free.
class BisectionWalk {
public:
  BisectionWalk(const RobotModel& model, const VectorX& a, const VectorX& b, int n);
  /// Starts over on the motion a -> b, keeping the buffers: a planner reuses its walks from one
  /// query to the next.
  void reset(const RobotModel& model, const VectorX& a, const VectorX& b, int n);
  /// Checks the next state under `scope` and marks the states its certificate proves free
  /// (counted in ctx.counters.certifiedStates); false when none is left. `free` is its verdict.
  bool checkNext(CollisionContext& ctx, const ObjectState& object, CheckScope scope, bool& free);
  /// Checks end a (atB false) or end b of the motion under `scope`, one check whose certificate
  /// along the motion proves free the interior states next to it: a caller that must check an
  /// end anyway (a query's start, an escape configuration) spares the walk those states.
  bool checkEnd(CollisionContext& ctx, const ObjectState& object, CheckScope scope, bool atB);
  /// Interior state `index` (1 .. steps() - 1); the last one checked is state(lastChecked()).
  VectorX state(int index) const;
  int lastChecked() const { return last_; }
  /// States neither checked nor proven free yet.
  int unknown() const { return unknown_; }
  /// Whether interior state `index` was proven free without a check.
  bool certified(int index) const { return state_[static_cast<std::size_t>(index)] == kCertified; }
  int steps() const { return n_; }

private:
  static constexpr char kUnknown = 0, kChecked = 1, kCertified = 2;
  // The most steps a check's certificate is asked to reach each way: the farther it is asked to
  // reach, the more pairs it must model and refine, and past this a check costs more than the
  // checks it spares (Cage queries: 0.049 ms at 32, 0.060 ms uncapped, for 18.0 and 17.4 checks).
  static constexpr int kCap = 32;
  static int reach(double steps);                         // states a certificate of `steps` covers
  void certify(CollisionContext& ctx, int first, int last);  // marks first..last proven free
  const RobotModel* model_ = nullptr;
  VectorX a_, b_;
  VectorX step_;  // (b - a) / n, the short way round for continuous variables
  int n_ = 1;
  int unknown_ = 0;
  int last_ = -1;
  std::vector<char> state_;
  struct Interval {
    int lo, hi;     // unknown states lie strictly between
    int reach = 0;  // states the certificate beside it covered that way (0: none known)
    bool nearHi = false;  // that certificate lies at hi, not lo
  };
  std::vector<Interval> intervals_;
  std::size_t head_ = 0;
};

/// Checks the straight joint-space segment a -> b (interpolated with RobotModel::interpolate)
/// along a BisectionWalk: every state a step apart is checked or proven free by a certificate, so
/// the verdict is that of checking them all. Counts one check per checked state.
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
