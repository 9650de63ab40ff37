#include "regrasp/connect/shortcut.h"

#include <algorithm>

namespace regrasp {

namespace {

/// Arc length at each waypoint.
std::vector<double> arcLengths(const RobotModel& model, const std::vector<VectorX>& path) {
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + model.distance(path[i - 1], path[i]);
  return s;
}

/// Segment index i with s[i] <= at <= s[i + 1], and the fraction along it.
std::pair<int, double> locate(const std::vector<double>& s, double at) {
  auto it = std::upper_bound(s.begin(), s.end(), at);
  int i = std::max(0, static_cast<int>(it - s.begin()) - 1);
  i = std::min(i, static_cast<int>(s.size()) - 2);
  const double len = s[i + 1] - s[i];
  double t = len > 0.0 ? (at - s[i]) / len : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  if (t < 1e-9) t = 0.0;
  if (t > 1.0 - 1e-9) t = 1.0;
  return {i, t};
}

}  // namespace

std::vector<VectorX> shortcutPath(const RobotModel& model, std::vector<VectorX> path,
                                  const StateValidity& stateValid, const EdgeValidity& edgeValid,
                                  std::mt19937_64& rng, const StopCondition& stop,
                                  const ShortcutOptions& options) {
  for (int attempt = 0; attempt < options.attempts && path.size() >= 3; ++attempt) {
    if (stop()) break;
    const std::vector<double> s = arcLengths(model, path);
    const double total = s.back();
    if (total <= 0.0) break;
    std::uniform_real_distribution<double> along(0.0, total);
    double s1 = along(rng), s2 = along(rng);
    if (s1 > s2) std::swap(s1, s2);
    auto [i, t1] = locate(s, s1);
    auto [j, t2] = locate(s, s2);
    // The cut must skip at least one waypoint, otherwise it follows the same straight line.
    if (t1 == 1.0) { ++i; t1 = 0.0; }
    if (t2 == 0.0 && j > 0) { --j; t2 = 1.0; }
    if (j <= i) continue;
    const VectorX p1 = t1 == 0.0 ? path[i] : model.interpolate(path[i], path[i + 1], t1);
    const VectorX p2 = t2 == 1.0 ? path[j + 1] : model.interpolate(path[j], path[j + 1], t2);
    const double direct = model.distance(p1, p2);
    const double followed = (s[j] + t2 * (s[j + 1] - s[j])) - (s[i] + t1 * (s[i + 1] - s[i]));
    if (followed - direct <= options.minGain) continue;
    // The new straight motion first (most likely to fail), then the new waypoints and the two
    // cut pieces: their interpolated states differ from the ones checked on the old segments.
    if (!edgeValid(p1, p2)) continue;
    if (t1 > 0.0 && (!stateValid(p1) || !edgeValid(path[i], p1))) continue;
    if (t2 < 1.0 && (!stateValid(p2) || !edgeValid(p2, path[j + 1]))) continue;
    std::vector<VectorX> out(path.begin(), path.begin() + i + 1);
    if (t1 > 0.0) out.push_back(p1);
    if (t2 < 1.0) out.push_back(p2);
    out.insert(out.end(), path.begin() + j + 1, path.end());
    path = std::move(out);
  }
  return path;
}

}  // namespace regrasp
