#include "regrasp/gui/roadmap_history.h"

#include <algorithm>
#include <numeric>

namespace regrasp::gui {

std::unordered_map<int, int> componentKeys(const RoadmapSnapshot& snapshot) {
  std::unordered_map<int, int> smallestOfComponent;
  for (const auto& n : snapshot.nodes) {
    auto [it, inserted] = smallestOfComponent.emplace(n.component, n.id);
    if (!inserted) it->second = std::min(it->second, n.id);
  }
  std::unordered_map<int, int> keys;
  for (const auto& n : snapshot.nodes) keys[n.id] = smallestOfComponent[n.component];
  return keys;
}

void RoadmapHistory::record(const ExpansionEvent& event) {
  if (event.node >= 0) birth_.emplace(event.node, event.iteration);
  if (counts_.empty() || event.nodesAfter > counts_.back().second)
    counts_.emplace_back(event.iteration, event.nodesAfter);
}

int RoadmapHistory::birth(int node) const {
  auto it = birth_.find(node);
  if (it != birth_.end()) return it->second;
  auto c = std::upper_bound(counts_.begin(), counts_.end(), node,
                            [](int id, const std::pair<int, int>& entry) { return id < entry.second; });
  return c == counts_.end() ? -1 : c->first;
}

RoadmapSnapshot RoadmapHistory::at(const RoadmapSnapshot& latest, int iteration) const {
  RoadmapSnapshot out;
  out.iteration = std::min(iteration, latest.iteration);
  auto present = [&](int id) {
    const int b = birth(id);
    return b >= 0 ? b <= iteration : iteration >= latest.iteration;
  };
  std::unordered_map<int, int> index;  // node id -> position in out.nodes
  for (const auto& n : latest.nodes) {
    if (!present(n.id)) continue;
    index[n.id] = static_cast<int>(out.nodes.size());
    out.nodes.push_back(n);
  }
  for (const auto& e : latest.edges)
    if (index.count(e.a) && index.count(e.b)) out.edges.push_back(e);

  // Union-find over the surviving edges; a union keeps the smaller root, so every root is the
  // smallest node id of its component (the same key componentKeys() gives).
  std::vector<int> parent(out.nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& e : out.edges) {
    int ra = find(index[e.a]), rb = find(index[e.b]);
    if (ra == rb) continue;
    if (out.nodes[rb].id < out.nodes[ra].id) std::swap(ra, rb);
    parent[rb] = ra;
  }
  int components = 0;
  for (std::size_t i = 0; i < out.nodes.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (root == static_cast<int>(i)) ++components;
    out.nodes[i].component = out.nodes[root].id;
  }
  out.components = components;
  return out;
}

}  // namespace regrasp::gui
