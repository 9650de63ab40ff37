#pragma once
// The static roadmap of the connection planner (paper §5.2, Figure 8a): a k-nearest PRM of the
// robot among the static obstacles only (Kavraki, Švestka, Latombe & Overmars 1996), built once
// per scene and optionally cached in a file keyed by a hash of scene, robot and parameters.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "regrasp/connect/nearest_neighbors.h"
#include "regrasp/motion.h"
#include "regrasp/stop.h"

namespace regrasp {

/// Nodes and edges valid for the robot alone (CheckScope::RobotOnly, transit resolution).
class StaticRoadmap {
public:
  struct Edge {
    int a = -1, b = -1;
    double length = 0.0;  // JointMetric distance of its ends
  };

  explicit StaticRoadmap(JointMetric metric = {});

  int addNode(const VectorX& q);
  /// Adds the undirected edge a-b once; returns its index (the existing one if present).
  int addEdge(int a, int b);
  int findEdge(int a, int b) const;  // -1 when absent

  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }
  const VectorX& node(int i) const { return nodes_[i]; }
  const Edge& edge(int e) const { return edges_[e]; }
  /// (neighbour, edge index) pairs of node i.
  const std::vector<std::pair<int, int>>& neighbours(int i) const { return adjacency_[i]; }
  const NearestNeighbors& index() const { return index_; }
  const JointMetric& metric() const { return index_.metric(); }
  /// Connected components (union-find over the edges).
  int componentCount() const;
  int component(int node) const;

  /// Binary file: magic, format version, key, dof, nodes, edges.
  void save(const std::string& file, std::uint64_t key) const;
  /// The roadmap stored in `file` when it exists and carries `key` and this dof; else nullopt.
  static std::optional<StaticRoadmap> load(const std::string& file, std::uint64_t key,
                                           JointMetric metric);

private:
  std::vector<VectorX> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<std::pair<int, int>>> adjacency_;
  NearestNeighbors index_;
  mutable std::vector<int> parent_;  // union-find, rebuilt on demand
  mutable int componentEdges_ = -1;  // edge count parent_ was built for
  void updateComponents() const;
};

struct StaticRoadmapOptions {
  int nodes = 300;             // valid configurations sampled
  int neighbours = 10;         // k of the k-nearest connection rule
  double step = 0.02;          // m: segment check resolution
  int maxSamplesPerNode = 200; // gives up on a scene with almost no free space
};

/// Samples `nodes` uniform robot-valid configurations, then links each to its k nearest
/// (JointMetric of `metric`) by RobotOnly segment checks. Polls `stop` (a partial roadmap is
/// returned when it fires).
StaticRoadmap buildStaticRoadmap(CollisionContext& ctx, const MotionMetric& motion,
                                 const JointMetric& metric, const StaticRoadmapOptions& options,
                                 std::mt19937_64& rng, const StopCondition& stop);

/// Hash (FNV-1a 64) of what the static roadmap depends on: robot kinematics and collision
/// geometry, base pose, disabled pairs, obstacles, the options, the metric and the seed.
std::uint64_t staticRoadmapKey(const Scene& scene, const StaticRoadmapOptions& options,
                               const JointMetric& metric, std::uint64_t seed);
/// `<scene dir>/<scene stem>.roadmap-<key hex>.bin` ("" when the scene has no file path).
std::string staticRoadmapCachePath(const Scene& scene, std::uint64_t key);

}  // namespace regrasp
