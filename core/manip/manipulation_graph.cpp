#include "regrasp/manip/manipulation_graph.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace regrasp {

int ManipulationGraph::addNode(const MgNode& node) {
  nodes_.push_back(node);
  adjacency_.emplace_back();
  parent_.push_back(static_cast<int>(parent_.size()));
  ++components_;
  return static_cast<int>(nodes_.size()) - 1;
}

int ManipulationGraph::find(int x) const {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

int ManipulationGraph::addEdge(MgEdge edge) {
  const int id = static_cast<int>(edges_.size());
  adjacency_[edge.a].push_back(id);
  adjacency_[edge.b].push_back(id);
  int ra = find(edge.a), rb = find(edge.b);
  if (ra != rb) {
    // The smaller id stays representative, so component ids are stable until merged.
    if (rb < ra) std::swap(ra, rb);
    parent_[rb] = ra;
    --components_;
  }
  edges_.push_back(std::move(edge));
  return id;
}

void ManipulationGraph::removeEdge(int id) {
  if (id < 0 || id >= static_cast<int>(edges_.size()))
    throw std::out_of_range("ManipulationGraph::removeEdge: no edge " + std::to_string(id));
  edges_.erase(edges_.begin() + id);
  // Union-find cannot split: components and adjacency are rebuilt from the edges left, in the
  // order they were added, so representatives stay the smallest node ids.
  std::vector<MgEdge> edges = std::move(edges_);
  edges_.clear();
  for (auto& a : adjacency_) a.clear();
  for (std::size_t n = 0; n < parent_.size(); ++n) parent_[n] = static_cast<int>(n);
  components_ = static_cast<int>(nodes_.size());
  for (auto& e : edges) addEdge(std::move(e));
}

int ManipulationGraph::component(int node) const { return find(node); }

std::vector<std::vector<int>> ManipulationGraph::componentMembers() const {
  std::vector<std::vector<int>> members(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) members[find(static_cast<int>(i))].push_back(static_cast<int>(i));
  return members;
}

std::optional<ManipulationGraph::Route> ManipulationGraph::shortestRoute(const std::vector<int>& from,
                                                                         const std::vector<int>& to) const {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(nodes_.size(), inf);
  std::vector<std::pair<int, bool>> via(nodes_.size(), {-1, true});
  std::vector<int> origin(nodes_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int f : from) {
    dist[f] = 0.0;
    origin[f] = f;
    open.push({0.0, f});
  }
  std::vector<bool> isGoal(nodes_.size(), false);
  for (int t : to) isGoal[t] = true;
  while (!open.empty()) {
    auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    if (isGoal[n]) {
      Route r;
      r.last = n;
      for (int cur = n; via[cur].first >= 0;) {
        const MgEdge& e = edges_[via[cur].first];
        r.edges.push_back(via[cur]);
        cur = via[cur].second ? e.a : e.b;
      }
      std::reverse(r.edges.begin(), r.edges.end());
      r.first = origin[n];
      return r;
    }
    for (int eid : adjacency_[n]) {
      const MgEdge& e = edges_[eid];
      const bool forward = e.a == n;
      const int m = forward ? e.b : e.a;
      const double nd = d + e.cost;
      if (nd < dist[m]) {
        dist[m] = nd;
        via[m] = {eid, forward};
        origin[m] = origin[n];
        open.push({nd, m});
      }
    }
  }
  return std::nullopt;
}

void ManipulationGraph::clear() { *this = ManipulationGraph(); }

}  // namespace regrasp
