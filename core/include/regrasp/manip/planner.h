#pragma once
// The manipulation planner of Siméon, Laumond, Cortés & Sahbani, "Manipulation Planning with
// Probabilistic Roadmaps", IJRR 23(7-8), 2004, doi:10.1177/0278364904045471 (§5.3).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "regrasp/cgcp/closed_chain.h"
#include "regrasp/manip/manipulation_graph.h"
#include "regrasp/manip/manipulation_path.h"
#include "regrasp/stop.h"

namespace regrasp {

enum class Adjacency { Type1, Type2 };

/// What one EXPAND_MANIP_GRAPH iteration did (for the studio's event log and stepping).
struct ExpansionEvent {
  enum class Outcome { NoSample, Guard, Connector, Rejected };
  int iteration = 0;
  Adjacency adjacency = Adjacency::Type1;
  Outcome outcome = Outcome::NoSample;
  CgcpConfig sample;              // valid when outcome != NoSample
  int node = -1;                  // node id when added
  int linkedComponents = 0;
  std::vector<int> mergedComponents;  // component ids (before the merge) joined by a connector
  int componentsAfter = 0;
  int nodesAfter = 0;
  double elapsed = 0.0;           // s since the planner started
};

/// Immutable picture of the manipulation graph for display.
struct RoadmapSnapshot {
  struct Node {
    int id = -1;
    int component = -1;            // representative id, stable until merged
    int grasp = -1, placement = -1;
    Vec3 objectPosition = Vec3::Zero();
    Vec3 toolPosition = Vec3::Zero();
    VectorX q;
  };
  struct Edge {
    int a = -1, b = -1;
    EdgeType type = EdgeType::Type1;
    std::vector<Vec3> objectTrace;  // object origin along the edge
    std::vector<Vec3> toolTrace;    // tool origin along the edge
  };
  int iteration = 0;
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  int components = 0;
};

/// Table-1 statistics (paper §7) plus counters the studio shows live.
struct PlannerStats {
  double totalTime = 0, cgcpTime = 0, connectionTime = 0, smoothingTime = 0;
  std::uint64_t collisionChecks = 0, certifiedStates = 0, localCgcpPaths = 0, transitTransferPaths = 0,
                dynamicUpdates = 0, smoothingChecks = 0;
  int manipulationNodes = 0, manipulationPaths = 0, components = 0, iterations = 0;
  int consecutiveFailures = 0;
};

/// Receives progress on the planner's thread; implementations must be cheap and thread-aware.
class PlannerObserver {
public:
  virtual ~PlannerObserver() = default;
  virtual void onExpansion(const ExpansionEvent&) {}
  virtual void onStage(const std::string& /*stage*/) {}
};

enum class PlannerStatus { Solved, Timeout, Aborted, InvalidStart, InvalidGoal, NotConnected, TransformFailed, Exhausted };
const char* toString(PlannerStatus s);

class ManipulationPlanner {
public:
  ManipulationPlanner(std::shared_ptr<const Scene> scene, const PlannerSettings& settings);
  ~ManipulationPlanner();

  void setObserver(PlannerObserver* observer);
  /// One EXPAND_MANIP_GRAPH iteration, polling `stop` inside it (the studio's Stop during a Step);
  /// a stopped iteration adds nothing and reports Rejected or NoSample.
  ExpansionEvent expand(const StopCondition& stop = StopCondition());
  /// Expands until ntry consecutive failures, `stop`, or (with `untilSolvable`) start and goal
  /// connect through the graph.
  PlannerStatus buildGraph(const StopCondition& stop, bool untilSolvable = true);
  /// Full query (§5.3.4): connect start/goal, search, dichotomic transform, smoothing, validation.
  PlanResult solve(const StopCondition& stop);
  /// The dichotomic transform (§5.3.4) of the Type1 path a -> b (same grasp and placement
  /// classes) into transit and transfer segments; nullopt when it does not converge.
  std::optional<std::vector<Segment>> transformType1(const CgcpConfig& a, const CgcpConfig& b);
  /// Drops start/goal links and the last solution; keeps the graph.
  void clearQuery();
  RoadmapSnapshot snapshot() const;
  PlannerStats stats() const;
  const Scene& scene() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace regrasp
