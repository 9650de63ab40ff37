#pragma once
// The roadmap as it was after any expansion step, for the timeline replay.
#include <unordered_map>
#include <vector>

#include "regrasp/manip/planner.h"

namespace regrasp::gui {

/// Maps each node id to a component key that survives merges: the smallest node id of its
/// component. Colours are chosen from this key, so the live view and the replay agree and the
/// older component keeps its colour when two merge.
std::unordered_map<int, int> componentKeys(const RoadmapSnapshot& snapshot);

/// Rebuilds the roadmap after step k from the latest snapshot and the step at which each node
/// appeared. Visibility-PRM only ever adds nodes, and an edge is created together with the
/// later of its two nodes, so the graph after step k is the sub-graph of nodes born at or
/// before k; its components are recomputed from those edges. A node's step is the event that
/// names it, else the first event whose node count exceeds its id (a step may add several IK
/// branches; ids are given in insertion order).
class RoadmapHistory {
public:
  void clear() {
    birth_.clear();
    counts_.clear();
  }
  /// Records the node an expansion step added (guards and connectors).
  void record(const ExpansionEvent& event);
  /// Step at which `node` appeared, or -1 when it was added outside expansion (query nodes).
  int birth(int node) const;
  /// The roadmap after `iteration`. Node component ids are the keys of componentKeys();
  /// nodes of unknown birth appear only from latest.iteration on.
  RoadmapSnapshot at(const RoadmapSnapshot& latest, int iteration) const;

private:
  std::unordered_map<int, int> birth_;
  std::vector<std::pair<int, int>> counts_;  // (iteration, nodesAfter), in order
};

}  // namespace regrasp::gui
