#pragma once
// Random transit and transfer queries between valid CG∩CP configurations, for benchmarks and
// tests of the connection planner (configurations from the closed-chain sampler).
#include <optional>
#include <random>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/connect/connection_planner.h"

namespace regrasp {

/// A query and the two CG∩CP configurations it joins.
struct DrawnQuery {
  enum class Kind { Transit, Transfer };
  Kind kind = Kind::Transit;
  CgcpConfig from, to;      // transit: same placement; transfer: same grasp
  ConnectionQuery query;    // from.q -> to.q with the shared object state
};

/// Draws query ends with ClosedChainSampler::close (RLG active joints, IK branches) and keeps
/// those valid for the query's object state: resting at the placement (transit: the open
/// gripper around a placed object is checked against it) or held (transfer).
class ConnectionQuerySampler {
public:
  ConnectionQuerySampler(const CollisionWorld& world, const PlannerSettings& settings, std::uint64_t seed);

  /// Transit: object at one placement, robot between two grasps of it. nullopt after
  /// `attempts` draws of each end without a valid configuration.
  std::optional<DrawnQuery> transit(CollisionContext& ctx, int attempts = 50);
  /// Transfer: one grasp, two placements.
  std::optional<DrawnQuery> transfer(CollisionContext& ctx, int attempts = 50);

private:
  /// A closure of (grasp, qGrasp, placement, qPlace) whose robot configuration is valid with
  /// `object` (the query's state); empty parameter vectors are drawn anew at each attempt.
  std::optional<CgcpConfig> draw(CollisionContext& ctx, int grasp, const VectorX& qGrasp, int placement,
                                 const VectorX& qPlace, bool placed, int attempts);
  /// Both kinds: two ends sharing a placement (transit) or a grasp (transfer).
  std::optional<DrawnQuery> pair(CollisionContext& ctx, DrawnQuery::Kind kind, int attempts);
  VectorX randomParams(const VirtualChain& chain);
  int randomIndex(std::size_t count);

  const CollisionWorld& world_;
  ClosedChainSampler sampler_;
  std::mt19937_64 rng_;
};

}  // namespace regrasp
