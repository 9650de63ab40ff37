#include "regrasp/parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace regrasp {

const std::vector<ParameterDecl>& plannerParameters() {
  using K = ParameterDecl::Kind;
  static const std::vector<ParameterDecl> table = {
      {"alpha", K::Real, 0.0, 1.0, "weight of CG∩CP (Type1) expansion: Prob(Type1) = alpha (1 - cov)",
       [](const PlannerSettings& s) { return s.alpha; }, [](PlannerSettings& s, double v) { s.alpha = v; }},
      {"ntry", K::Integer, 1, 1e6, "consecutive failed expansions before the roadmap is deemed complete",
       [](const PlannerSettings& s) { return double(s.ntry); }, [](PlannerSettings& s, double v) { s.ntry = int(v); }},
      {"seed", K::Integer, 0, 9007199254740992.0, "random seed (same seed, same roadmap and path)",
       [](const PlannerSettings& s) { return double(s.seed); },
       [](PlannerSettings& s, double v) { s.seed = static_cast<std::uint64_t>(v); }},
      {"time_limit", K::Real, 0.0, 1e6, "seconds before the planner gives up",
       [](const PlannerSettings& s) { return s.timeLimit; }, [](PlannerSettings& s, double v) { s.timeLimit = v; }},
      {"step_size", K::Real, 1e-4, 1.0, "largest displacement (m) of any body point between two collision checks",
       [](const PlannerSettings& s) { return s.stepSize; }, [](PlannerSettings& s, double v) { s.stepSize = v; }},
      {"max_joint_step", K::Real, 1e-3, 3.2, "largest joint change (rad) between Type1 steps; above it is an IK branch jump",
       [](const PlannerSettings& s) { return s.maxJointStep; }, [](PlannerSettings& s, double v) { s.maxJointStep = v; }},
      {"static_roadmap_nodes", K::Integer, 0, 1e6, "nodes of the static roadmap of the robot among the obstacles",
       [](const PlannerSettings& s) { return double(s.staticRoadmapNodes); },
       [](PlannerSettings& s, double v) { s.staticRoadmapNodes = int(v); }},
      {"rrt_max_iterations", K::Integer, 1, 1e7, "RRT-Connect iterations allowed per repair or fallback query",
       [](const PlannerSettings& s) { return double(s.rrtMaxIterations); },
       [](PlannerSettings& s, double v) { s.rrtMaxIterations = int(v); }},
      {"static_roadmap_neighbors", K::Integer, 1, 1000, "k nearest nodes linked to each static-roadmap node and query end",
       [](const PlannerSettings& s) { return double(s.staticRoadmapNeighbors); },
       [](PlannerSettings& s, double v) { s.staticRoadmapNeighbors = int(v); }},
      {"static_roadmap_connect", K::Integer, 0, 1e7,
       "RRT-Connect iterations per attempt to join a static-roadmap component to the largest one (0 = none)",
       [](const PlannerSettings& s) { return double(s.staticRoadmapConnect); },
       [](PlannerSettings& s, double v) { s.staticRoadmapConnect = int(v); }},
      {"static_roadmap_lazy", K::Switch, 0, 1,
       "check the static roadmap's edges for the robot when a query first needs them, not when the roadmap is "
       "built (Lazy PRM; its components are then unknown, so static_roadmap_connect does not apply; off = all "
       "checked at build)",
       [](const PlannerSettings& s) { return double(s.staticRoadmapLazy); },
       [](PlannerSettings& s, double v) { s.staticRoadmapLazy = v != 0.0; }},
      {"rrt_range", K::Real, 1e-3, 10.0, "RRT-Connect extension step (rad, joint space)",
       [](const PlannerSettings& s) { return s.rrtRange; }, [](PlannerSettings& s, double v) { s.rrtRange = v; }},
      {"ik_restarts", K::Integer, 0, 1e5, "random IK restarts per closed-chain (CG∩CP) sample",
       [](const PlannerSettings& s) { return double(s.ikRestarts); },
       [](PlannerSettings& s, double v) { s.ikRestarts = int(v); }},
      {"ik_branches", K::Integer, 1, 1000, "distinct IK branches kept per closed-chain (CG∩CP) sample",
       [](const PlannerSettings& s) { return double(s.ikBranches); },
       [](PlannerSettings& s, double v) { s.ikBranches = int(v); }},
      {"analytic_ik", K::Switch, 0, 1,
       "closed-form IK for an arm of the UR type (the sampler's closures, Type1 continuation, escapes; a mobile "
       "base held where it is); off = the numerical IK (Levenberg-Marquardt with ik_restarts) everywhere",
       [](const PlannerSettings& s) { return double(s.analyticIk); },
       [](PlannerSettings& s, double v) { s.analyticIk = v != 0.0; }},
      {"local_sampling", K::Real, 0.0, 1.0,
       "share of NEW_CONFIG draws taken near a random graph node instead of uniformly (0 = the paper's uniform draws)",
       [](const PlannerSettings& s) { return s.localSampling; }, [](PlannerSettings& s, double v) { s.localSampling = v; }},
      {"local_sampling_scale", K::Real, 0.0, 1.0, "spread of those draws, as a fraction of each parameter's range",
       [](const PlannerSettings& s) { return s.localSamplingScale; },
       [](PlannerSettings& s, double v) { s.localSamplingScale = v; }},
      {"extension", K::Real, 0.0, 1.0,
       "share of expansions that extend a random component along a Type1 path (one grasp or placement parameter "
       "toward a random value) and test the reached configuration with Type2 links (0 = the paper's expansions only)",
       [](const PlannerSettings& s) { return s.extension; }, [](PlannerSettings& s, double v) { s.extension = v; }},
      {"query_checks", K::Integer, 100, 1e9,
       "motion states a transit/transfer query may cover while the graph expands, checked or proven free by a "
       "certificate (most Type2 tests fail: this bounds what each failure costs)",
       [](const PlannerSettings& s) { return double(s.queryChecks); },
       [](PlannerSettings& s, double v) { s.queryChecks = int(v); }},
      {"trapped_end_failures", K::Integer, 0, 1e6,
       "failed transit/transfer queries trapped at one end (RRT-Connect's tree rooted there never grew) after "
       "which, while no query from that end has succeeded, no query from it is planned again but the "
       "route's re-planning (0 = no limit, as in the paper)",
       [](const PlannerSettings& s) { return double(s.trappedEndFailures); },
       [](PlannerSettings& s, double v) { s.trappedEndFailures = int(v); }},
      {"query_trapped_repairs", K::Integer, 0, 1e6,
       "failed RRT-Connect repairs of one transit/transfer query whose tree rooted at the same end of it never "
       "grew, after which that query gives up while the graph expands (0 = no limit: it routes round each "
       "unrepaired stretch until its budget is spent)",
       [](const PlannerSettings& s) { return double(s.queryTrappedRepairs); },
       [](PlannerSettings& s, double v) { s.queryTrappedRepairs = int(v); }},
      {"query_repair_radius", K::Real, 0.0, 10.0,
       "distance (rad, joint space, as rrt_range) within which, end to end, a blocked stretch of a transit/transfer "
       "query lies from one that query failed to repair, so that it is not repaired but presumed to fail alike, "
       "while the graph expands (0 = every stretch is tried)",
       [](const PlannerSettings& s) { return s.queryRepairRadius; },
       [](PlannerSettings& s, double v) { s.queryRepairRadius = v; }},
      {"transfer_failed_repairs", K::Integer, 0, 1e6,
       "failed RRT-Connect repairs of one transfer query after which it gives up while the graph expands: a "
       "held object leaves repairs little room, and transits keep routing round theirs (0 = no limit)",
       [](const PlannerSettings& s) { return double(s.transferFailedRepairs); },
       [](PlannerSettings& s, double v) { s.transferFailedRepairs = int(v); }},
  };
  return table;
}

const ParameterDecl* findParameter(const std::string& name) {
  for (const auto& d : plannerParameters())
    if (d.name == name) return &d;
  return nullptr;
}

std::optional<double> parseSwitch(const std::string& text) {
  if (text == "true" || text == "1") return 1.0;
  if (text == "false" || text == "0") return 0.0;
  return std::nullopt;
}

void setParameter(PlannerSettings& settings, const ParameterDecl& decl, double value) {
  std::ostringstream os;
  if (!std::isfinite(value)) {
    os << decl.name << " must be a finite number";
    throw std::invalid_argument(os.str());
  }
  if (decl.kind == ParameterDecl::Kind::Switch && value != 0.0 && value != 1.0) {
    os << decl.name << " must be 0 or 1 (off or on), got " << value;
    throw std::invalid_argument(os.str());
  }
  if (decl.kind == ParameterDecl::Kind::Integer && value != std::floor(value)) {
    os << decl.name << " must be an integer, got " << value;
    throw std::invalid_argument(os.str());
  }
  if (value < decl.min || value > decl.max) {
    os << decl.name << " = " << value << " is outside [" << decl.min << ", " << decl.max << "]";
    throw std::invalid_argument(os.str());
  }
  decl.set(settings, value);
}

}  // namespace regrasp
