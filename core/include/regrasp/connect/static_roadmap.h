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

#include <Eigen/Geometry>

#include "regrasp/connect/nearest_neighbors.h"
#include "regrasp/motion.h"
#include "regrasp/stop.h"

namespace regrasp {

/// Nodes and edges valid for the robot alone (CheckScope::RobotOnly) at the transit resolution.
/// A held object moves farther than the robot, so a transfer visits more states of an edge:
/// whether those are robot-valid too (`carry`) is left Unknown at build time (they were 65 % of
/// the build's checks on the Cage) and settled by the first transfer query that checks the edge
/// (ConnectionPlanner, setCarry). A lazy roadmap leaves the transit states Unknown as well
/// (`transit`, settled by settleTransit when a transit query first needs the edge). Each node and
/// edge also keeps, per link body, the world AABB swept over its checked states: a placed object
/// whose AABB misses all of them cannot collide with that edge, so labelling it needs no collision
/// check (after Leven & Hutchinson's workspace-to-roadmap maps, which the paper's §4.3 cites
/// through Han & Amato 2001). An edge whose transit states are Unknown has no sweep yet.
class StaticRoadmap {
public:
  /// Robot validity of an edge's states at one resolution.
  enum class Label : std::uint8_t { Invalid = 0, Valid = 1, Unknown = 2 };
  struct Edge {
    int a = -1, b = -1;
    double length = 0.0;             // JointMetric distance of its ends
    Label transit = Label::Valid;    // robot-valid at the transit resolution? (Unknown: lazy)
    Label carry = Label::Unknown;    // robot-valid at the carrying resolution as well?
  };

  /// bodies: link bodies of the collision world (AABBs kept per body); 0 = no AABBs.
  explicit StaticRoadmap(JointMetric metric = {}, int bodies = 0);

  /// boxes: `bodies()` world AABBs of the link bodies at q (empty when bodies() == 0).
  int addNode(const VectorX& q, const std::vector<Eigen::AlignedBox3d>& boxes = {});
  /// Adds the undirected edge a-b once; returns its index (the existing one if present).
  /// sweep: `bodies()` AABBs swept by the link bodies along it (empty boxes when transit is Unknown).
  int addEdge(int a, int b, const std::vector<Eigen::AlignedBox3d>& sweep = {}, Label transit = Label::Valid,
              Label carry = Label::Unknown);
  /// Records what a carrying-resolution check of edge e found.
  void setCarry(int e, Label carry) { edges_[e].carry = carry; }
  /// Records what a transit-resolution check of edge e found, with the boxes swept by its states.
  void setTransit(int e, Label transit, const std::vector<Eigen::AlignedBox3d>& sweep);
  int findEdge(int a, int b) const;  // -1 when absent

  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }
  int bodies() const { return bodies_; }
  const VectorX& node(int i) const { return nodes_[i]; }
  const Edge& edge(int e) const { return edges_[e]; }
  /// World AABBs of the link bodies at node i / swept along edge e (bodies() of them).
  const Eigen::AlignedBox3d* nodeBoxes(int i) const { return nodeBoxes_.data() + std::size_t(i) * bodies_; }
  const Eigen::AlignedBox3d* edgeSweep(int e) const { return edgeSweeps_.data() + std::size_t(e) * bodies_; }
  /// (neighbour, edge index) pairs of node i.
  const std::vector<std::pair<int, int>>& neighbours(int i) const { return adjacency_[i]; }
  const NearestNeighbors& index() const { return index_; }
  const JointMetric& metric() const { return index_.metric(); }
  /// Connected components (union-find over the edges).
  int componentCount() const;
  int component(int node) const;

  /// Binary file: magic, format version, key, sizes, nodes, edges, AABBs.
  void save(const std::string& file, std::uint64_t key) const;
  /// The roadmap stored in `file` when it exists, carries `key` and matches dof and bodies;
  /// else nullopt.
  static std::optional<StaticRoadmap> load(const std::string& file, std::uint64_t key, JointMetric metric,
                                           int bodies);

private:
  std::vector<VectorX> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<std::pair<int, int>>> adjacency_;
  int bodies_ = 0;
  std::vector<Eigen::AlignedBox3d> nodeBoxes_, edgeSweeps_;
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
  /// Edges are not checked at build time (their transit label and sweep stay Unknown until
  /// settleTransit): Bohlin & Kavraki's Lazy PRM, for runs whose queries use few edges. Its
  /// components are not known, so connectIterations does not apply.
  bool lazy = false;
  /// RRT-Connect iterations per attempt to join a component to the largest one (0: none).
  int connectIterations = 0;
  double connectRange = 0.5;   // their extension step (rad, joint space)
  /// (variable, value) of a travel posture (Scene::stow): every other node holds it, so that
  /// those nodes, nearest each other in joint space, link into a layer of motions of the rest
  /// of the robot (a mobile base driving with its arm tucked). Empty: uniform nodes only.
  std::vector<std::pair<int, double>> stow;
};

/// Samples `nodes` uniform robot-valid configurations, then links each to its k nearest
/// (JointMetric of `metric`) by RobotOnly checks of the states segmentValid visits at the
/// transit resolution (carrying: Unknown), recording the swept AABBs; a lazy roadmap links them
/// unchecked (transit: Unknown), so its components are only what the edges would join. Then, with
/// connectIterations > 0 and an eager roadmap, joins the other components of two or more nodes to the largest one by
/// RRT-Connect between their nearest nodes (the paths' states become nodes and edges), so that
/// the roadmap captures the connectivity of the robot's free space through narrow passages
/// uniform samples miss: a roadmap search that fails then means what §5.2 says it means.
/// Polls `stop` (a partial roadmap is returned when it fires).
StaticRoadmap buildStaticRoadmap(CollisionContext& ctx, const MotionMetric& motion,
                                 const JointMetric& metric, const StaticRoadmapOptions& options,
                                 std::mt19937_64& rng, const StopCondition& stop);

/// Settles the transit label of roadmap edge e when it is Unknown: RobotOnly checks of its states
/// at `step`, as buildStaticRoadmap checks an edge, recording its sweep. Returns whether it is valid.
bool settleTransit(StaticRoadmap& roadmap, int e, CollisionContext& ctx, const MotionMetric& motion, double step);

/// World AABB of a box `local` (in a body frame) under pose t, as the collision world computes
/// it, grown by `margin` metres.
Eigen::AlignedBox3d worldAabb(const Pose& t, const Eigen::AlignedBox3d& local, double margin = 0.0);
/// World AABBs of every link body of `world` for the link poses in `kin` (appended to out).
void linkBodyBoxes(const CollisionWorld& world, const KinematicsData& kin, std::vector<Eigen::AlignedBox3d>& out,
                   double margin = 0.0);
/// World AABB of all the object's bodies with its frame at `objectWorld`.
Eigen::AlignedBox3d objectAabb(const CollisionWorld& world, const Pose& objectWorld);

/// Hash (FNV-1a 64) of what the static roadmap depends on: robot kinematics and collision
/// geometry, base pose, disabled pairs, obstacles, the options, the metric and the seed.
std::uint64_t staticRoadmapKey(const Scene& scene, const StaticRoadmapOptions& options,
                               const JointMetric& metric, std::uint64_t seed);
/// `<scene dir>/<scene stem>.roadmap-<key hex>.bin` ("" when the scene has no file path).
std::string staticRoadmapCachePath(const Scene& scene, std::uint64_t key);

}  // namespace regrasp
