#pragma once
// Path shortcutting for transit and transfer paths (random shortcuts between points
// interpolated anywhere along the path), for any validity predicate.
#include <random>
#include <vector>

#include "regrasp/connect/rrt_connect.h"

namespace regrasp {

struct ShortcutOptions {
  int attempts = 100;          // random shortcut trials
  double minGain = 1e-6;       // a shortcut must shorten the path by more than this
};

/// Tries `attempts` random shortcuts: two points at random arc lengths (interpolated on their
/// segments) are joined by a straight motion when it and the two cut segment pieces pass
/// `edgeValid` and the new points pass `stateValid`. Path length never grows; endpoints are
/// kept. Length is measured with RobotModel::distance.
std::vector<VectorX> shortcutPath(const RobotModel& model, std::vector<VectorX> path,
                                  const StateValidity& stateValid, const EdgeValidity& edgeValid,
                                  std::mt19937_64& rng, const StopCondition& stop,
                                  const ShortcutOptions& options = {});

}  // namespace regrasp
