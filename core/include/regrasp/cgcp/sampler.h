#pragma once
// Random closure configurations of the closed chain robot + grasped and placed object (paper
// §4.2, §5.3.1), after the Random Loop Generator of Cortés, Siméon & Laumond, "A Random Loop
// Generator for Planning the Motions of Closed Kinematic Chains using PRM Methods", ICRA 2002.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "regrasp/cgcp/closed_chain.h"
#include "regrasp/cgcp/reach.h"

namespace regrasp {

/// What became of the closure attempts of one sampler (NEW_CONFIG statistics).
struct SamplerCounters {
  std::uint64_t draws = 0;           // close() calls: one (params, active joints) draw each
  std::uint64_t activeRejected = 0;  // no active joints found that let the passive part reach
  std::uint64_t unreachable = 0;     // tool target outside the passive reach table
  std::uint64_t ikFailed = 0;        // IK converged on no branch
  std::uint64_t ikSolutions = 0;     // distinct IK branches found
  std::uint64_t colliding = 0;       // branches rejected by the collision check
  std::uint64_t accepted = 0;        // configurations returned
};

/// How the active joints are drawn for a tool target.
enum class ActiveSampling {
  None,        // no active joint moves the passive sub-chain's base (6-DoF arm)
  PlanarBase,  // a planar base (x, y, yaw): the shoulder axis is placed directly in the annulus
               // of distances from which the arm reaches the target at the target's height
  Rejection,   // other active joints (e.g. joint 1 of a 7-DoF arm): uniform draws kept only
               // when the target lies in the passive reach table
};

/// RLG-style closed-chain sampler: the active joints are drawn where the passive sub-chain can
/// still reach the tool target, then every distinct collision-free IK branch of the passive
/// joints closes the loop. Active variables off the end-effector chain (fingers) keep their
/// value from the reference configuration. One sampler per thread (it owns kinematic buffers).
class ClosedChainSampler {
public:
  /// Throws std::invalid_argument when the scene has no passive variables or no domains.
  ClosedChainSampler(const CollisionWorld& world, const PlannerSettings& settings);

  /// NEW_CONFIG (§5.3.1): a random pair (i, j), random q_grasp and q_place in their ranges,
  /// active joints RLG-style, IK for the passive ones; every distinct valid branch (may be
  /// empty: one draw, no retry).
  std::vector<CgcpConfig> sample(CollisionContext& ctx, std::mt19937_64& rng);
  /// The same for a given pair.
  std::vector<CgcpConfig> sampleFor(int grasp, int placement, CollisionContext& ctx, std::mt19937_64& rng);
  /// All valid branches for fixed parameters (active joints sampled RLG-style).
  std::vector<CgcpConfig> close(int grasp, const VectorX& qGrasp, int placement, const VectorX& qPlace,
                                CollisionContext& ctx, std::mt19937_64& rng);
  /// Continuation from a seed: the seed's active joints, passive IK started at qSeed (no
  /// restarts). Nothing when IK does not converge or the result collides.
  std::optional<CgcpConfig> closeNear(int grasp, const VectorX& qGrasp, int placement, const VectorX& qPlace,
                                      const VectorX& qSeed, CollisionContext& ctx);

  /// Draws the active joints of q (dim robot dof) for a tool target, RLG-style. False when
  /// none of `rlgAttempts` draws lets the passive part reach the target.
  bool sampleActive(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng);

  const Scene& scene() const { return world_.scene(); }
  const PassiveReach& reach() const { return reach_; }
  ActiveSampling activeSampling() const { return activeSampling_; }
  const SamplerCounters& counters() const { return counters_; }
  /// Closure tolerance an accepted configuration meets (pose error norm).
  static constexpr double kClosureTolerance = 1e-6;
  /// Active-joint draws per closure attempt before giving up.
  static constexpr int kRlgAttempts = 20;
  /// Two closures of one draw closer than this (joint distance) are the same branch.
  static constexpr double kDistinctBranches = 0.1;

private:
  IkRequest passiveRequest(const Pose& target) const;
  bool accept(CgcpConfig& c, CollisionContext& ctx);
  bool samplePlanarBase(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng);
  bool sampleRejection(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng);
  void sampleUniform(const std::vector<int>& vars, VectorX& q, std::mt19937_64& rng) const;
  /// Up to ik_branches distinct closures of the passive joints of q (the active ones set) that
  /// put the tool at `target`: by the closed-form IK when the arm allows, else by numerical IK
  /// from q's passive values and random restarts.
  std::vector<VectorX> passiveBranches(const Pose& target, const VectorX& q, std::mt19937_64& rng);

  const CollisionWorld& world_;
  PlannerSettings settings_;
  PassiveReach reach_;
  KinematicsData kin_;
  VectorX reference_;
  std::vector<int> upstreamActive_, downstreamActive_;
  ActiveSampling activeSampling_ = ActiveSampling::None;
  std::optional<PlanarBase> planar_;  // when activeSampling_ is PlanarBase
  std::optional<UrArmIk> armIk_;      // the passive joints' closed-form IK, when there is one
  SamplerCounters counters_;
};

}  // namespace regrasp
