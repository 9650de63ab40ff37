#include "regrasp/cgcp/visibility_prm.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace regrasp {

const char* toString(CgcpExploreStatus status) {
  switch (status) {
    case CgcpExploreStatus::Covered: return "covered";
    case CgcpExploreStatus::Stopped: return "stopped";
    case CgcpExploreStatus::Exhausted: return "exhausted";
  }
  return "unknown";
}

CgcpVisibilityPrm::CgcpVisibilityPrm(const CollisionWorld& world, const PlannerSettings& settings)
    : world_(world), settings_(settings), ctx_(world), sampler_(world, settings), type1_(world, settings),
      rng_(settings.seed) {}

int CgcpVisibilityPrm::find(int node) const {
  int r = node;
  while (parent_[static_cast<std::size_t>(r)] != r) r = parent_[static_cast<std::size_t>(r)];
  while (parent_[static_cast<std::size_t>(node)] != r) {
    const int next = parent_[static_cast<std::size_t>(node)];
    parent_[static_cast<std::size_t>(node)] = r;
    node = next;
  }
  return r;
}

int CgcpVisibilityPrm::componentOf(int node) const { return find(node); }

void CgcpVisibilityPrm::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (b < a) std::swap(a, b);  // the smaller id stays the component's id
  parent_[static_cast<std::size_t>(b)] = a;
  auto& into = guardsOf_[static_cast<std::size_t>(a)];
  auto& from = guardsOf_[static_cast<std::size_t>(b)];
  into.insert(into.end(), from.begin(), from.end());
  from.clear();
}

int CgcpVisibilityPrm::test(const CgcpConfig& candidate, std::vector<std::pair<int, int>>& seenBy) {
  const Scene& s = world_.scene();
  seenBy.clear();
  std::vector<std::pair<double, int>> order;
  for (std::size_t root = 0; root < guardsOf_.size(); ++root) {
    if (guardsOf_[root].empty()) continue;
    // Type1 paths exist only within one (grasp, placement) pair; try the nearest guards first.
    order.clear();
    for (int g : guardsOf_[root]) {
      const CgcpConfig& c = nodes_[static_cast<std::size_t>(g)].config;
      if (c.grasp == candidate.grasp && c.placement == candidate.placement)
        order.emplace_back(cgcpDistance(s, c, candidate), g);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [d, g] : order) {
      (void)d;
      if (type1_.connect(nodes_[static_cast<std::size_t>(g)].config, candidate, ctx_)) {
        seenBy.emplace_back(static_cast<int>(root), g);
        break;
      }
    }
  }
  return static_cast<int>(seenBy.size());
}

CgcpExpansion CgcpVisibilityPrm::expand() {
  const Stopwatch watch;
  ++draws_;
  const std::vector<CgcpConfig> branches = sampler_.sample(ctx_, rng_);
  consecutiveEmpty_ = branches.empty() ? consecutiveEmpty_ + 1 : 0;
  CgcpExpansion e = insert(branches);
  time_ += watch.seconds();
  return e;
}

CgcpExpansion CgcpVisibilityPrm::expandAt(int placement, const VectorX& qPlace) {
  const Stopwatch watch;
  const Scene& s = world_.scene();
  std::uniform_int_distribution<int> gi(0, static_cast<int>(s.grasps.size()) - 1);
  const int grasp = gi(rng_);
  const VirtualChain& chain = s.grasps[static_cast<std::size_t>(grasp)].chain;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  VectorX qGrasp(chain.dimension());
  for (int k = 0; k < chain.dimension(); ++k) {
    const VirtualJoint& j = chain.joints[static_cast<std::size_t>(k)];
    qGrasp[k] = j.lower + unit(rng_) * (j.upper - j.lower);
  }
  ++draws_;
  CgcpExpansion e = insert(sampler_.close(grasp, qGrasp, placement, qPlace, ctx_, rng_));
  time_ += watch.seconds();
  return e;
}

CgcpExpansion CgcpVisibilityPrm::insert(const std::vector<CgcpConfig>& candidates) {
  CgcpExpansion e;
  e.candidates = static_cast<int>(candidates.size());
  std::vector<std::pair<int, int>> seenBy;
  for (const CgcpConfig& c : candidates) {
    ++candidates_;
    const int seen = test(c, seenBy);
    if (seen == 1) {
      ++e.discarded;
      ++consecutiveDiscards_;
      continue;
    }
    consecutiveDiscards_ = 0;
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({c, seen == 0 ? CgcpNode::Kind::Guard : CgcpNode::Kind::Connector,
                      static_cast<int>(draws_) - 1});
    parent_.push_back(id);
    guardsOf_.emplace_back();
    e.added.push_back(id);
    if (seen == 0) {
      guardsOf_.back().push_back(id);
      ++e.guards;
    } else {
      ++e.connectors;
      for (const auto& [root, guard] : seenBy) {
        (void)root;
        edges_.push_back({guard, id});
        unite(guard, id);
      }
    }
  }
  return e;
}

CgcpExploreStatus CgcpVisibilityPrm::run(const StopCondition& stop) {
  while (!stop()) {
    expand();
    if (consecutiveDiscards_ >= settings_.ntry) return CgcpExploreStatus::Covered;
    if (consecutiveEmpty_ >= kMaxEmptyDraws) return CgcpExploreStatus::Exhausted;
  }
  return CgcpExploreStatus::Stopped;
}

std::vector<CgcpComponent> CgcpVisibilityPrm::components() const {
  std::map<int, CgcpComponent> byRoot;
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const int root = find(static_cast<int>(n));
    CgcpComponent& c = byRoot[root];
    c.id = root;
    ++c.nodes;
    const CgcpNode& node = nodes_[n];
    ++(node.kind == CgcpNode::Kind::Guard ? c.guards : c.connectors);
    const std::pair<int, int> pair{node.config.grasp, node.config.placement};
    if (std::find(c.pairs.begin(), c.pairs.end(), pair) == c.pairs.end()) c.pairs.push_back(pair);
  }
  std::vector<CgcpComponent> out;
  for (auto& [root, c] : byRoot) {
    (void)root;
    std::sort(c.pairs.begin(), c.pairs.end());
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const CgcpComponent& a, const CgcpComponent& b) { return a.nodes > b.nodes; });
  return out;
}

int CgcpVisibilityPrm::guardCount() const {
  return static_cast<int>(std::count_if(nodes_.begin(), nodes_.end(),
                                        [](const CgcpNode& n) { return n.kind == CgcpNode::Kind::Guard; }));
}

int CgcpVisibilityPrm::connectorCount() const { return static_cast<int>(nodes_.size()) - guardCount(); }

CgcpExploreStats CgcpVisibilityPrm::stats() const {
  CgcpExploreStats s;
  s.draws = draws_;
  s.candidates = candidates_;
  s.localPaths = type1_.pathsTested();
  s.collisionChecks = ctx_.counters.checks;
  s.time = time_;
  return s;
}

}  // namespace regrasp
