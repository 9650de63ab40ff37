#pragma once
// The Type1 local planner inside CG∩CP (paper §4.1, §5.1): a motion of the closed chain along
// which grasp and placement change together while the loop stays closed.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "regrasp/cgcp/closed_chain.h"

namespace regrasp {

/// Why a Type1 connection failed (or that it did not).
enum class Type1Outcome {
  Connected,
  IkFailure,    // the passive joints lost the closure (IK did not converge)
  BranchJump,   // a passive joint moved more than maxJointStep in one step, or no subdivision
                // brought a step under the displacement bound
  EndMismatch,  // the continuation reached the goal parameters on another IK branch than b's
  Collision,
  WrongPair,    // a and b have different (grasp, placement) classes
};
const char* toString(Type1Outcome outcome);

/// Straight-line interpolation of the active joints, q_grasp and q_place between two CG∩CP
/// configurations of the same (i, j), the passive joints following by IK continued from the
/// previous step (the RLG local planner: "limited to act on the active joints, while the
/// passive part of the loop follows").
///
/// A planar base (x, y, yaw) carrying the passive sub-chain, its shoulder axis normal to the
/// plane (the mobile manipulator), is interpolated relative to the moving tool target rather
/// than in a straight line in the world: the yaw by the shortest angle as before, and the
/// shoulder's distance and bearing from the target linearly, the base position following. The
/// target's height above the plane is fixed by the placement, so the shoulder stays at
/// distances between those of a and b, where the arm reaches (a straight base line cuts
/// across the reachable annulus or leaves it). Other active joints interpolate straight.
///
/// Step size: the segment is first cut into n = ceil(D / stepSize) equal parameter steps, D the
/// larger of the MotionMetric bound between a.q and b.q (robot and carried object) and the
/// displacement of the object's bounding sphere between the two placements; any step whose
/// MotionMetric bound still exceeds stepSize (the passive joints left the straight line) is
/// halved, up to kMaxRefinement times. So no point of the robot or object moves more than
/// stepSize between two checked states. A pre-pass at kCoarseFactor times that step rejects
/// most failing pairs (joint limit, other branch) at an eighth of the cost. Deterministic: no random numbers.
class Type1LocalPlanner {
public:
  Type1LocalPlanner(const CollisionWorld& world, const PlannerSettings& settings);

  /// Connects a to b; with `path`, fills it with the states from a to b (a and b included,
  /// the last one exactly b). a and b are assumed valid; the interior states are checked in
  /// bisection order (one collision check each). Counts one tested path.
  bool connect(const CgcpConfig& a, const CgcpConfig& b, CollisionContext& ctx,
               std::vector<CgcpConfig>* path = nullptr);
  /// The closure states of the interpolation without collision checks (the first step of
  /// connect); `states` gets a ... b. On failure it holds the states reached (those of the
  /// coarse pre-pass when that failed). Counts nothing.
  Type1Outcome trace(const CgcpConfig& a, const CgcpConfig& b, std::vector<CgcpConfig>& states);
  /// The state at parameter t in [0, 1] of the interpolation, passive joints by IK from `seed`.
  bool interpolate(const CgcpConfig& a, const CgcpConfig& b, double t, const VectorX& seed, CgcpConfig& out);

  std::uint64_t pathsTested() const { return pathsTested_; }
  Type1Outcome lastOutcome() const { return lastOutcome_; }
  /// How many tested paths ended with each outcome.
  std::uint64_t outcomeCount(Type1Outcome o) const { return outcomes_[static_cast<std::size_t>(o)]; }
  static constexpr std::size_t kOutcomes = 6;
  const MotionMetric& metric() const { return metric_; }

  static constexpr int kMaxRefinement = 5;       // halvings of one step
  static constexpr int kCoarseFactor = 8;        // pre-pass step, in checking steps
  static constexpr double kEndTolerance = 1e-3;  // joint distance to b that counts as b's branch

private:
  Type1Outcome follow(const CgcpConfig& a, const CgcpConfig& b, int n, double step, std::vector<CgcpConfig>& states);
  Type1Outcome advance(const CgcpConfig& a, const CgcpConfig& b, double t0, double t1, double step, int depth,
                       std::vector<CgcpConfig>& states);
  /// Sets the planar base variables of out (at parameter t) from the shoulder's polar
  /// coordinates about the tool targets of a, b and out.
  void placePlanarBase(const CgcpConfig& a, const CgcpConfig& b, double t, CgcpConfig& out) const;
  Eigen::Vector2d shoulderInPlane(const VectorX& q) const;

  const CollisionWorld& world_;
  PlannerSettings settings_;
  MotionMetric metric_;
  std::optional<PlanarBase> planar_;  // a planar base, interpolated about the target
  std::optional<UrArmIk> armIk_;      // the passive joints' closed-form IK, when there is one
  KinematicsData kin_;
  std::vector<bool> passive_;  // per variable
  double lastDt_ = 0.0;  // parameter step of the last accepted state (for the predictor)
  std::uint64_t pathsTested_ = 0;
  std::array<std::uint64_t, kOutcomes> outcomes_{};
  Type1Outcome lastOutcome_ = Type1Outcome::Connected;
};

}  // namespace regrasp
