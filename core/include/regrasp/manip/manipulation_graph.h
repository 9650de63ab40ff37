#pragma once
// The manipulation graph MG (paper §3.5, §4.1, Figure 4): CG∩CP nodes joined by Type1 edges
// (paths inside CG∩CP) and Type2a / Type2b edges (a transfer and a transit through an
// intermediate CG∩CP node), with connected components tracked by union-find.
#include <optional>
#include <vector>

#include "regrasp/cgcp/closed_chain.h"
#include "regrasp/manip/manipulation_path.h"

namespace regrasp {

/// The adjacency kinds of Figure 4.
enum class EdgeType { Type1, Type2a, Type2b };

/// One MG node: a CG∩CP configuration. Anchors are the query's own nodes (start or goal
/// placement or grasp), kept whatever the visibility rule says.
struct MgNode {
  CgcpConfig config;
  enum class Role { Guard, Connector, Anchor } role = Role::Guard;
  int iteration = 0;  // expansion that added it
};

/// One MG edge a -> b. Type1 keeps nothing but its ends (the Type1 local planner recomputes it
/// exactly); Type2 keeps its two motions: Type2a = transfer a -> mid (grasp of a) then transit
/// mid -> b (placement of b); Type2b = transit a -> mid (placement of a) then transfer mid -> b.
struct MgEdge {
  int a = -1, b = -1;
  EdgeType type = EdgeType::Type1;
  CgcpConfig mid;                      // Type2: the intermediate node (g1,p2) or (g2,p1)
  std::vector<Segment> segments;       // Type2: the two motions, a -> b
  double cost = 0.0;                   // joint-space length, for the graph search
  std::vector<Vec3> objectTrace, toolTrace;  // for display
};

/// Nodes, edges and incremental components; no planning logic.
class ManipulationGraph {
public:
  int addNode(const MgNode& node);
  int addEdge(MgEdge edge);  // merges the two components
  /// Drops edge `id` (later edges' ids shift down by one) and splits the components it joined.
  void removeEdge(int id);
  const std::vector<MgNode>& nodes() const { return nodes_; }
  const std::vector<MgEdge>& edges() const { return edges_; }
  int component(int node) const;  // representative: smallest node id of the component
  int componentCount() const { return components_; }
  bool connected(int a, int b) const { return component(a) == component(b); }
  /// Nodes of each component, indexed by representative (empty vectors for non-representatives).
  std::vector<std::vector<int>> componentMembers() const;
  /// Cheapest route (edge ids, in order, and the direction each is walked: true = a -> b) from
  /// any of `from` to any of `to`; nullopt when they are not connected.
  struct Route {
    int first = -1, last = -1;  // the nodes where it starts and ends
    std::vector<std::pair<int, bool>> edges;
  };
  std::optional<Route> shortestRoute(const std::vector<int>& from, const std::vector<int>& to) const;
  void clear();

private:
  int find(int x) const;
  std::vector<MgNode> nodes_;
  std::vector<MgEdge> edges_;
  std::vector<std::vector<int>> adjacency_;  // node -> edge ids
  mutable std::vector<int> parent_;
  int components_ = 0;
};

}  // namespace regrasp
