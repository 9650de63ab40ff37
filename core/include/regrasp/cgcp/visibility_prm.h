#pragma once
// Visibility-PRM in CG∩CP (paper §5.1): Siméon, Laumond & Nissoux, "Visibility-based
// probabilistic roadmaps for motion planning", Advanced Robotics 14(6), 2000.
#include <cstdint>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/cgcp/type1.h"
#include "regrasp/stop.h"

namespace regrasp {

/// A roadmap node: a guard (seen by no component when added) or a connector (seen by two or
/// more components, which it merged).
struct CgcpNode {
  enum class Kind { Guard, Connector };
  CgcpConfig config;
  Kind kind = Kind::Guard;
  int sample = 0;  // index of the draw that produced it (insertion time); -1 when inserted
};

/// A Type1 edge between two nodes (a guard and a connector).
struct CgcpEdge {
  int a = -1, b = -1;
};

/// One connected component of the roadmap.
struct CgcpComponent {
  int id = -1;  // smallest node id in it
  int nodes = 0, guards = 0, connectors = 0;
  std::vector<std::pair<int, int>> pairs;  // (grasp, placement) classes it covers, sorted
};

/// What one expansion step did.
struct CgcpExpansion {
  int candidates = 0;  // valid IK branches of the draw (0: the draw gave no CG∩CP configuration)
  int guards = 0, connectors = 0, discarded = 0;
  std::vector<int> added;  // node ids
};

enum class CgcpExploreStatus {
  Covered,    // ntry consecutive candidates were discarded: coverage ~ 1 - 1/ntry
  Stopped,    // the stop condition fired first
  Exhausted,  // kMaxEmptyDraws consecutive draws gave no CG∩CP configuration
};
const char* toString(CgcpExploreStatus status);

struct CgcpExploreStats {
  std::uint64_t draws = 0;          // NEW_CONFIG draws
  std::uint64_t candidates = 0;     // valid CG∩CP configurations tested for visibility
  std::uint64_t localPaths = 0;     // Type1 local paths tested
  std::uint64_t collisionChecks = 0;
  double time = 0.0;                // s spent in expand()
};

/// Builds the visibility roadmap of CG∩CP with Type1 edges only. A candidate is tested against
/// the guards of each component (same (i, j) only, nearest first, until one sees it); seen by
/// none, it becomes a guard; by two or more, a connector merging them; by exactly one, it is
/// discarded. Every IK branch of a draw is a candidate. Same scene, settings and seed ⇒ same
/// roadmap.
class CgcpVisibilityPrm {
public:
  CgcpVisibilityPrm(const CollisionWorld& world, const PlannerSettings& settings);

  /// One NEW_CONFIG draw and the visibility test of each of its branches.
  CgcpExpansion expand();
  /// One draw at a given placement (a random grasp class and parameters, active joints
  /// RLG-style), e.g. the placement of a query's start or goal, where uniform draws may
  /// almost never land (the bar inside the Cage). The visibility rule applies as for expand().
  CgcpExpansion expandAt(int placement, const VectorX& qPlace);
  /// The visibility test of given CG∩CP configurations, in order.
  CgcpExpansion insert(const std::vector<CgcpConfig>& candidates);
  /// Expands until settings.ntry consecutive candidates are discarded, `stop` fires, or
  /// kMaxEmptyDraws consecutive draws fail.
  CgcpExploreStatus run(const StopCondition& stop);

  const std::vector<CgcpNode>& nodes() const { return nodes_; }
  const std::vector<CgcpEdge>& edges() const { return edges_; }
  /// Component id (smallest node id) of a node.
  int componentOf(int node) const;
  /// Components, largest first (ties: smaller id first).
  std::vector<CgcpComponent> components() const;
  int guardCount() const;
  int connectorCount() const;
  /// Consecutive discarded candidates, and the coverage estimate 1 - 1/that.
  int consecutiveDiscards() const { return consecutiveDiscards_; }
  double coverage() const { return consecutiveDiscards_ > 0 ? 1.0 - 1.0 / consecutiveDiscards_ : 0.0; }
  CgcpExploreStats stats() const;

  ClosedChainSampler& sampler() { return sampler_; }
  Type1LocalPlanner& localPlanner() { return type1_; }
  CollisionContext& context() { return ctx_; }

  static constexpr int kMaxEmptyDraws = 5000;

private:
  int find(int node) const;
  void unite(int a, int b);
  int test(const CgcpConfig& candidate, std::vector<std::pair<int, int>>& seenBy);

  const CollisionWorld& world_;
  PlannerSettings settings_;
  CollisionContext ctx_;
  ClosedChainSampler sampler_;
  Type1LocalPlanner type1_;
  std::mt19937_64 rng_;
  std::vector<CgcpNode> nodes_;
  std::vector<CgcpEdge> edges_;
  mutable std::vector<int> parent_;           // union-find over nodes
  std::vector<std::vector<int>> guardsOf_;    // per root: its guards
  int consecutiveDiscards_ = 0;
  int consecutiveEmpty_ = 0;
  std::uint64_t draws_ = 0, candidates_ = 0;
  double time_ = 0.0;
};

}  // namespace regrasp
