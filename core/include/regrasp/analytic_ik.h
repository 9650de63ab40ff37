#pragma once
// Closed-form inverse kinematics for arms of the Universal Robots type (Hawkins 2013).
#include <array>
#include <optional>

#include "regrasp/kinematics.h"

namespace regrasp {

/// Closed-form IK of a UR-type arm: six revolute joints about their frames' z axes whose origins
/// are Denavit-Hartenberg steps (a, alpha, d) with twists 90°, 0, 0, 90°, -90° and the three
/// middle axes parallel, as in the UR3/5/10 and the bundled arms. Up to eight exact solutions.
class UrArmIk {
public:
  using Solution = std::array<double, 6>;

  /// The solver for the last six moving joints of the chain to `link` (joints before them, such
  /// as a mobile base, are held where they are), or nullopt when those are not of this type.
  static std::optional<UrArmIk> detect(const RobotModel& model, int link);

  /// True when no moving joint precedes the arm: its first frame is fixed to the robot's root.
  bool fixedBase() const { return fixedBase_; }
  /// The arm's first frame (Denavit-Hartenberg frame 0) in the world, for a fixed base from the
  /// root's pose `base`; in general from kinematics computed at the current configuration.
  Pose frame0(const Pose& base) const { return base * rootToFrame0_; }
  Pose frame0(const KinematicsData& data) const { return data.jointFrames[static_cast<std::size_t>(firstJoint_)]; }

  /// The joint values (the arm's six variables in order) that put the frame `tip` of the link
  /// at the world pose `target`; returns how many (0-8) were written to `out`. On the wrist
  /// singularity (joints 4 and 6 aligned) the sixth joint takes `sixthIfSingular`.
  int solve(const Pose& frame0, const Pose& tip, const Pose& target, double sixthIfSingular,
            std::array<Solution, 8>& out) const;

  /// The solution nearest q (each angle taken at its nearest turn) within the model's bounds,
  /// written into q's six variables; false, q unchanged, when there is none.
  bool solveNearest(const RobotModel& model, const Pose& frame0, const Pose& tip, const Pose& target,
                    VectorX& q) const;

  /// Takes each angle of `s` at its turn nearest q's value, or the nearer other turn within the
  /// bounds; returns the squared distance from q's six values, infinite when the bounds exclude s.
  double placeNear(const RobotModel& model, const VectorX& q, Solution& s) const;
  /// Writes `s` into q's six variables (continuous ones wrapped into their range).
  void assign(const RobotModel& model, const Solution& s, VectorX& q) const;

  /// The arm's variables, base to tip.
  const std::array<int, 6>& variables() const { return variables_; }

private:
  UrArmIk() = default;
  /// At most `limit` solutions for the sixth link at t06 in frame 0, each joint's candidate
  /// nearer `prefer` (when given) first. With `others`, when it stops at `limit`, a lower bound
  /// on the squared distance from prefer of the solutions it did not return.
  int enumerate(const Pose& t06, const Solution* prefer, double sixthIfSingular, int limit, Solution* out,
                double* others) const;
  std::array<int, 6> variables_{};
  int firstJoint_ = -1;
  bool fixedBase_ = true;
  Pose rootToFrame0_ = Pose::Identity();   // the first joint's frame in the root link's (fixed base)
  Pose linkInFrame6_ = Pose::Identity();   // the link in the sixth joint's child's frame
  double a2_ = 0, a3_ = 0, d4_ = 0, d5_ = 0, d6_ = 0;
};

}  // namespace regrasp
