#pragma once
// Connection planner for Type2 motions (transit and transfer paths) of Siméon, Laumond, Cortés
// & Sahbani, IJRR 2004, §4.3 and §5.2 (Figure 8): a static roadmap of the robot among the
// obstacles, labelled lazily against the movable object before each query, searched with A*,
// its blocked stretches repaired locally with RRT-Connect (Kuffner & LaValle 2000).
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "regrasp/connect/rrt_connect.h"
#include "regrasp/connect/shortcut.h"
#include "regrasp/connect/static_roadmap.h"
#include "regrasp/motion.h"
#include "regrasp/scene.h"
#include "regrasp/stop.h"

namespace regrasp {

enum class ConnectionStatus { Solved, NoPath, Timeout, InvalidStart, InvalidGoal, Aborted };
const char* toString(ConnectionStatus s);

/// One transit (object Placed: resting at a placement) or transfer (object Grasped: held in
/// the tool frame) query. Absent = the robot alone.
struct ConnectionQuery {
  VectorX from, to;            // robot configurations (dim dof)
  ObjectState object;
  double budgetSeconds = 10.0; // wall-clock budget of the whole query
  int rrtIterations = 0;       // per RRT-Connect call; <= 0: settings.rrtMaxIterations
  /// Failed repairs that rooted a tree at one query end which never grew, after which the query
  /// gives up (0: no limit). Such an end has no free extension at RRT-Connect's range, and every
  /// further route from it needs one more repair from it.
  int trappedEndRepairs = 0;
  /// A blocked stretch whose ends both lie within this distance (joint space, as rrt_range) of
  /// the ends of a stretch that this query failed to repair is not repaired but presumed to fail
  /// alike (0: every stretch is tried). The search then routes round the whole neighbourhood.
  double failedStretchRadius = 0.0;
  /// Failed repairs of any kind after which the query gives up (0: no limit).
  int failedRepairs = 0;
  /// Escape configurations tried at both ends (m; 0 = none): the tool backed out along its -z
  /// axis (transit: the ends grasp the resting object) or lifted along world +z (transfer).
  double escapeDistance = 0.08;
  /// Return a path valid at the validator's resolution (half the step): the query's own motions
  /// are labelled there, roadmap edges and repairs re-checked there, and what fails repaired.
  /// Off, the path is valid at the step only: cheaper where most results are never used (the
  /// manipulation planner's expansion, which certifies its final route instead).
  bool validatorResolution = true;
};

struct ConnectionResult {
  ConnectionStatus status = ConnectionStatus::NoPath;
  std::vector<VectorX> path;   // from ... to; valid at the validator's resolution (Full scope; at
                               // the step when the query's validatorResolution is off)
  int repairs = 0;             // blocked stretches replaced by an RRT-Connect path
  int blockedEdges = 0;        // roadmap or query edges found blocked during this query
  int edgesLabelled = 0;       // edges whose status against the object this query settled
  int edgesCulled = 0;         // of those, settled free by swept bounds alone (no check)
  int searches = 0;            // A* searches over the labelled roadmap
  bool fallback = false;       // solved (or tried) by RRT-Connect from -> to directly
  // A failed RRT-Connect call of this query rooted a tree at that end that never grew: no
  // extension from it was valid (the manipulation planner's trapped_end_failures counts these).
  bool fromTrapped = false, toTrapped = false;
  std::uint64_t checks = 0;    // collision checks of this query
  double seconds = 0.0;
  bool solved() const { return status == ConnectionStatus::Solved; }
};

/// Cumulative counters (paper Table 1: "dynamic updates" = queries whose labelled roadmap path
/// needed blocked edges and was repaired).
struct ConnectionStats {
  std::uint64_t queries = 0, dynamicUpdates = 0, edgesLabelled = 0, rrtCalls = 0, repairs = 0;
  std::uint64_t fallbacks = 0;  // queries handed to RRT-Connect because the roadmap had no path
  // A lazy static roadmap's edges whose robot states queries checked, and those checks.
  std::uint64_t lazyEdges = 0, lazyEdgeChecks = 0;
  double seconds = 0.0;         // in plan()
};

/// What buildStaticRoadmap did.
struct StaticRoadmapInfo {
  int nodes = 0, edges = 0, components = 0;
  std::uint64_t checks = 0;
  double seconds = 0.0;
  bool fromCache = false;
  std::string cacheFile;   // "" when no cache is used
  std::string cacheError;  // why the roadmap could not be saved, if it could not
};

/// Plans transit and transfer paths on one scene. One instance per thread; the collision
/// context passed to each call must belong to the same CollisionWorld.
class ConnectionPlanner {
public:
  ConnectionPlanner(const CollisionWorld& world, const PlannerSettings& settings, std::uint64_t seed);
  ~ConnectionPlanner();
  ConnectionPlanner(const ConnectionPlanner&) = delete;
  ConnectionPlanner& operator=(const ConnectionPlanner&) = delete;

  /// Cache file for buildStaticRoadmap: "" (default) = none; "auto" = next to the scene file,
  /// named after the roadmap key (staticRoadmapCachePath); anything else = that file.
  void setCacheFile(const std::string& file);

  /// Builds (or reloads from the cache) the static roadmap; once per scene. Polls `stop`.
  void buildStaticRoadmap(CollisionContext& ctx, const StopCondition& stop);
  /// Plans one query within its budget and `stop`. Without a static roadmap, every query is
  /// solved by RRT-Connect alone.
  ConnectionResult plan(const ConnectionQuery& query, CollisionContext& ctx, const StopCondition& stop);

  const ConnectionStats& stats() const;
  const StaticRoadmapInfo& roadmapInfo() const;
  const StaticRoadmap& roadmap() const;
  const MotionMetric& motionMetric() const;
  const PlannerSettings& settings() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace regrasp
