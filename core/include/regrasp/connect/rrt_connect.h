#pragma once
// Bidirectional RRT-Connect: Kuffner & LaValle, "RRT-Connect: An Efficient Approach to
// Single-Query Path Planning", ICRA 2000. Joint space of a RobotModel, joint limits and
// continuous joints (shortest-angle interpolation) respected; any validity predicate.
#include <functional>
#include <random>
#include <vector>

#include "regrasp/robot_model.h"
#include "regrasp/stop.h"

namespace regrasp {

/// Is configuration q valid (dim model.dof())?
using StateValidity = std::function<bool(const VectorX& q)>;
/// Is the straight joint-space motion a -> b valid? Both ends are known valid when called.
using EdgeValidity = std::function<bool(const VectorX& a, const VectorX& b)>;

struct RrtConnectRequest {
  VectorX start, goal;      // dim model.dof()
  int maxIterations = 2000; // tree extensions (one random sample each) before giving up
  double range = 0.5;       // largest extension step, in the metric below (rad when unweighted)
  VectorX weights;          // optional per-variable metric weights (empty: RobotModel::distance)
};

enum class RrtConnectStatus { Solved, InvalidStart, InvalidGoal, IterationLimit, Timeout, Aborted };
const char* toString(RrtConnectStatus s);

struct RrtConnectResult {
  RrtConnectStatus status = RrtConnectStatus::IterationLimit;
  std::vector<VectorX> path;  // start ... goal, each consecutive pair passed EdgeValidity
  int iterations = 0;
  int treeNodes = 0;          // both trees together
  int startTreeNodes = 0, goalTreeNodes = 0;  // each tree's, 1 when no extension from its root was valid
  bool solved() const { return status == RrtConnectStatus::Solved; }
};

/// Grows trees from start and goal; each iteration extends one tree towards a uniform sample
/// and then greedily connects the other tree to the new node (Kuffner & LaValle's CONNECT).
/// Polls `stop` every extension: Timeout when it fired by itself, Aborted after terminate().
RrtConnectResult rrtConnect(const RobotModel& model, const RrtConnectRequest& request,
                            const StateValidity& stateValid, const EdgeValidity& edgeValid,
                            std::mt19937_64& rng, const StopCondition& stop);

/// Uniform sample inside the variable bounds (continuous variables over [-pi, pi)).
VectorX sampleUniform(const RobotModel& model, std::mt19937_64& rng);

}  // namespace regrasp
