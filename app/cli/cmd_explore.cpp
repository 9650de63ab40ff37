// regrasp explore SCENE: builds only the CG∩CP visibility roadmap (paper §4.2, §5.1) and
// reports its components as JSON.
#include <ostream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "planner_options.h"
#include "regrasp/cgcp/visibility_prm.h"
#include "regrasp/scene.h"

namespace regrasp::cli {

namespace {

nlohmann::json vectorJson(const VectorX& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

nlohmann::json exploreJson(const Scene& s, const PlannerSettings& settings, long long queryDraws,
                           CgcpVisibilityPrm& prm, CgcpExploreStatus status, bool withNodes) {
  const CgcpExploreStats st = prm.stats();
  const SamplerCounters& sc = prm.sampler().counters();
  const std::vector<CgcpComponent> comps = prm.components();
  nlohmann::json j;
  j["scene"] = s.path;
  j["status"] = toString(status);
  j["seed"] = settings.seed;
  j["ntry"] = settings.ntry;
  j["query_draws"] = queryDraws;
  j["components"] = comps.size();
  j["nodes"] = prm.nodes().size();
  j["guards"] = prm.guardCount();
  j["connectors"] = prm.connectorCount();
  j["edges"] = prm.edges().size();
  j["local_paths"] = st.localPaths;
  j["collision_checks"] = st.collisionChecks;
  j["time_s"] = st.time;
  j["draws"] = st.draws;
  j["candidates"] = st.candidates;
  j["coverage"] = prm.coverage();
  j["sampler"] = {{"draws", sc.draws},
                  {"unreachable", sc.unreachable},
                  {"active_rejected", sc.activeRejected},
                  {"ik_failed", sc.ikFailed},
                  {"ik_solutions", sc.ikSolutions},
                  {"colliding", sc.colliding},
                  {"accepted", sc.accepted}};
  nlohmann::json outcomes = nlohmann::json::object();
  for (std::size_t k = 0; k < Type1LocalPlanner::kOutcomes; ++k) {
    const auto o = static_cast<Type1Outcome>(k);
    outcomes[toString(o)] = prm.localPlanner().outcomeCount(o);
  }
  j["type1_outcomes"] = outcomes;
  nlohmann::json list = nlohmann::json::array();
  for (const CgcpComponent& c : comps) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& [i, jj] : c.pairs)
      pairs.push_back({{"grasp", i},
                       {"placement", jj},
                       {"grasp_name", s.grasps[static_cast<std::size_t>(i)].name},
                       {"placement_name", s.placements[static_cast<std::size_t>(jj)].name}});
    list.push_back({{"id", c.id},
                    {"nodes", c.nodes},
                    {"guards", c.guards},
                    {"connectors", c.connectors},
                    {"pairs", pairs}});
  }
  j["component_list"] = list;
  if (withNodes) {
    nlohmann::json nodes = nlohmann::json::array();
    for (std::size_t n = 0; n < prm.nodes().size(); ++n) {
      const CgcpNode& node = prm.nodes()[n];
      nodes.push_back({{"id", n},
                       {"kind", node.kind == CgcpNode::Kind::Guard ? "guard" : "connector"},
                       {"component", prm.componentOf(static_cast<int>(n))},
                       {"grasp", node.config.grasp},
                       {"q_grasp", vectorJson(node.config.qGrasp)},
                       {"placement", node.config.placement},
                       {"q_place", vectorJson(node.config.qPlace)},
                       {"q", vectorJson(node.config.q)}});
    }
    j["node_list"] = nodes;
    nlohmann::json edges = nlohmann::json::array();
    for (const CgcpEdge& e : prm.edges()) edges.push_back({e.a, e.b});
    j["edge_list"] = edges;
  }
  return j;
}

}  // namespace

int cmdExplore(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  // Every declared planner parameter is a flag (--seed, --ntry, --time-limit, ...).
  std::vector<std::string> valued = plannerFlags();
  valued.push_back("out");
  valued.push_back("query-draws");
  Args args(argv, valued, {"nodes"});
  if (args.positional().size() != 1) throw UsageError("expected one scene file");
  auto scene = loadScene(args.positional()[0]);
  PlannerSettings settings = scene->planner;
  applyPlannerFlags(args, settings);
  const long long queryDraws = args.getInt("query-draws").value_or(0);
  if (queryDraws < 0 || queryDraws > 1000000) throw UsageError("option --query-draws: expected 0 to 1000000");
  const CollisionWorld world(scene);
  CgcpVisibilityPrm prm(world, settings);
  const StopCondition stop = StopCondition::timeout(settings.timeLimit);
  // Draws at the query's placements first: uniform draws may never land there (a bar inside
  // the Cage), and the visibility rule keeps only what the roadmap does not already cover.
  for (const ManipulationState* state : {&scene->start, &scene->goal})
    if (state->mode == ManipulationState::Mode::Placed)
      for (long long k = 0; k < queryDraws && !stop(); ++k) prm.expandAt(state->domain, state->params);
  const CgcpExploreStatus status = prm.run(stop);
  const nlohmann::json j = exploreJson(*scene, settings, queryDraws, prm, status, args.has("nodes"));
  if (const auto file = args.get("out")) writeFileAtomically(*file, j.dump(2) + "\n");
  out << j.dump(2) << std::endl;
  if (status == CgcpExploreStatus::Exhausted) {
    err << "explore: no CG∩CP configuration found in " << CgcpVisibilityPrm::kMaxEmptyDraws
        << " consecutive draws\n";
    return kFailed;
  }
  return kOk;
}

}  // namespace regrasp::cli
