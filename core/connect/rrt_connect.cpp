#include "regrasp/connect/rrt_connect.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "regrasp/connect/nearest_neighbors.h"

namespace regrasp {

const char* toString(RrtConnectStatus s) {
  switch (s) {
    case RrtConnectStatus::Solved: return "solved";
    case RrtConnectStatus::InvalidStart: return "invalid_start";
    case RrtConnectStatus::InvalidGoal: return "invalid_goal";
    case RrtConnectStatus::IterationLimit: return "iteration_limit";
    case RrtConnectStatus::Timeout: return "timeout";
    case RrtConnectStatus::Aborted: return "aborted";
  }
  return "unknown";
}

VectorX sampleUniform(const RobotModel& model, std::mt19937_64& rng) {
  VectorX q(model.dof());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < model.dof(); ++i) {
    const Variable& v = model.variables()[i];
    const double lo = v.continuous ? -kPi : v.lower, hi = v.continuous ? kPi : v.upper;
    q[i] = lo + unit(rng) * (hi - lo);
  }
  return q;
}

namespace {

/// One of the two trees: nodes, parents and its nearest-neighbour index.
struct Tree {
  explicit Tree(const JointMetric& metric) : index(metric) {}
  std::vector<VectorX> nodes;
  std::vector<int> parent;
  NearestNeighbors index;
  int add(const VectorX& q, int from) {
    const int id = static_cast<int>(nodes.size());
    nodes.push_back(q);
    parent.push_back(from);
    index.add(q, id);
    return id;
  }
};

enum class Extend { Trapped, Advanced, Reached };

class Solver {
public:
  Solver(const RobotModel& model, const RrtConnectRequest& request, const StateValidity& stateValid,
         const EdgeValidity& edgeValid)
      : model_(model), request_(request), stateValid_(stateValid), edgeValid_(edgeValid),
        metric_(request.weights.size() == 0 ? JointMetric(model) : JointMetric(model, request.weights)) {}

  const JointMetric& metric() const { return metric_; }

  // EXTEND: steps at most `range` from the nearest node towards `target`. `hint` (when >= 0)
  // is a node that is the nearest if it lies closer than `bound`, a distance no other node is
  // closer than: CONNECT's last node, which stepped towards the same target from the nearest.
  // The tree is then not searched again for the target it was just searched for.
  Extend extend(Tree& tree, const VectorX& target, int& added, int hint = -1,
                double bound = 0.0, double* nearDistance = nullptr) {
    double d = hint >= 0 ? metric_.distance(tree.nodes[hint], target) : 0.0;
    const int near = hint >= 0 && d < bound ? hint : tree.index.nearest(target, &d);
    if (nearDistance) *nearDistance = d;
    const VectorX& from = tree.nodes[near];
    const bool reach = d <= request_.range;
    VectorX q = reach ? target : model_.interpolate(from, target, request_.range / d);
    if (!reach) model_.enforceBounds(q);
    if (!stateValid_(q) || !edgeValid_(from, q)) return Extend::Trapped;
    added = tree.add(q, near);
    return reach ? Extend::Reached : Extend::Advanced;
  }

private:
  const RobotModel& model_;
  const RrtConnectRequest& request_;
  const StateValidity& stateValid_;
  const EdgeValidity& edgeValid_;
  JointMetric metric_;
};

std::vector<VectorX> branch(const Tree& tree, int node) {
  std::vector<VectorX> out;
  for (int n = node; n >= 0; n = tree.parent[n]) out.push_back(tree.nodes[n]);
  return out;  // node ... root
}

}  // namespace

RrtConnectResult rrtConnect(const RobotModel& model, const RrtConnectRequest& request,
                            const StateValidity& stateValid, const EdgeValidity& edgeValid,
                            std::mt19937_64& rng, const StopCondition& stop) {
  if (request.start.size() != model.dof() || request.goal.size() != model.dof())
    throw std::invalid_argument("rrtConnect: start and goal need " + std::to_string(model.dof()) + " values");
  if (!(request.range > 0.0)) throw std::invalid_argument("rrtConnect: range must be positive");
  RrtConnectResult result;
  if (!model.withinBounds(request.start) || !stateValid(request.start)) {
    result.status = RrtConnectStatus::InvalidStart;
    return result;
  }
  if (!model.withinBounds(request.goal) || !stateValid(request.goal)) {
    result.status = RrtConnectStatus::InvalidGoal;
    return result;
  }
  Solver solver(model, request, stateValid, edgeValid);
  if (solver.metric().distance(request.start, request.goal) < 1e-12) {
    result.status = RrtConnectStatus::Solved;
    result.path = {request.start, request.goal};
    return result;
  }
  Tree startTree(solver.metric()), goalTree(solver.metric());
  startTree.add(request.start, -1);
  goalTree.add(request.goal, -1);
  Tree* a = &startTree;
  Tree* b = &goalTree;
  auto end = [&](RrtConnectStatus status) {
    result.status = status;
    result.startTreeNodes = static_cast<int>(startTree.nodes.size());
    result.goalTreeNodes = static_cast<int>(goalTree.nodes.size());
    result.treeNodes = result.startTreeNodes + result.goalTreeNodes;
    return result;
  };
  auto stopped = [&] { return end(stop.terminated() ? RrtConnectStatus::Aborted : RrtConnectStatus::Timeout); };
  for (int it = 0; it < request.maxIterations; ++it) {
    if (stop()) return stopped();
    result.iterations = it + 1;
    const VectorX target = sampleUniform(model, rng);
    int newA = -1;
    if (solver.extend(*a, target, newA) != Extend::Trapped) {
      // CONNECT: extend b towards the new node until it is reached or b is trapped.
      const VectorX& q = a->nodes[newA];
      Extend e = Extend::Advanced;
      int newB = -1;
      double bound = 0.0;  // the distance from q of the nearest node before newB was added
      while (e == Extend::Advanced) {
        if (stop()) return stopped();
        e = solver.extend(*b, q, newB, newB, bound, &bound);
      }
      if (e == Extend::Reached) {
        // newB duplicates newA's configuration: join the two branches without repeating it.
        std::vector<VectorX> fromA = branch(*a, newA), fromB = branch(*b, b->parent[newB]);
        std::reverse(fromA.begin(), fromA.end());  // root(a) ... q
        fromA.insert(fromA.end(), fromB.begin(), fromB.end());  // ... root(b)
        if (a != &startTree) std::reverse(fromA.begin(), fromA.end());
        result.path = std::move(fromA);
        return end(RrtConnectStatus::Solved);
      }
    }
    std::swap(a, b);
  }
  return end(RrtConnectStatus::IterationLimit);
}

}  // namespace regrasp
