#pragma once
// A manipulation path: alternating transit and transfer segments (paper §3.2), and the
// result file that carries it (docs/path-format.md).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "regrasp/scene.h"

namespace regrasp {

/// One transit (object resting at one placement) or transfer (object held with one grasp)
/// motion: robot waypoints joined by straight joint-space lines.
struct Segment {
  enum class Kind { Transit, Transfer };
  Kind kind = Kind::Transit;
  int domain = -1;                 // placement domain (transit) or grasp domain (transfer)
  VectorX params;                  // its parameters, constant along the segment
  std::vector<VectorX> waypoints;  // robot configurations in URDF variable order
};

/// Segments in order; a grasp event separates transit -> transfer, a release the reverse.
struct ManipulationPath {
  std::vector<Segment> segments;
  int regrasps() const;     // number of grasp events after the first
  double length(const RobotModel& model) const;
  int waypointCount() const;
};

/// Result of `regrasp plan`, written to and read from JSON.
struct PlanResult {
  bool solved = false;
  std::string status;            // "solved", "timeout", "invalid_start", ...
  std::string reason;            // which stage failed and why, when not solved
  nlohmann::json stats = nlohmann::json::object();
  ManipulationPath path;
  ManipulationState start, goal;
};

nlohmann::json toJson(const Scene& scene, const PlanResult& result);
/// Reads a result file against a scene; throws LoadError(file, 0, reason) on malformed input
/// (unknown domain, wrong vector size, non-finite numbers, ...).
PlanResult planResultFromJson(const Scene& scene, const nlohmann::json& j, const std::string& file);
PlanResult readPlanResult(const Scene& scene, const std::string& file);

}  // namespace regrasp
