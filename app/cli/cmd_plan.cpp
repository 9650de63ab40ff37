// regrasp plan SCENE: build the manipulation graph and solve the scene's query.
// regrasp validate SCENE FILE.json: re-check a result with the independent PathValidator.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <ostream>

#include "cli.h"
#include "planner_options.h"
#include "regrasp/manip/path_validator.h"
#include "regrasp/manip/planner.h"

namespace regrasp::cli {

namespace {

// One updating terminal line: iterations, nodes, components, elapsed.
class ProgressLine : public PlannerObserver {
public:
  explicit ProgressLine(std::ostream& out) : out_(out) {}
  void onExpansion(const ExpansionEvent& e) override {
    iteration_ = e.iteration;
    nodes_ = e.nodesAfter;
    components_ = e.componentsAfter;
    if (clock_.seconds() - last_ >= 0.1) draw();
  }
  void onStage(const std::string& stage) override {
    stage_ = stage;
    draw();
  }
  void finish() {
    if (drawn_) out_ << "\r" << std::string(78, ' ') << "\r" << std::flush;
  }

private:
  void draw() {
    last_ = clock_.seconds();
    out_ << "\r  [" << stage_ << "] iteration " << iteration_ << "  nodes " << nodes_ << "  components " << components_
         << "  " << std::fixed << std::setprecision(1) << last_ << " s      " << std::flush;
    drawn_ = true;
  }
  std::ostream& out_;
  Stopwatch clock_;
  std::string stage_ = "start";
  int iteration_ = 0, nodes_ = 0, components_ = 0;
  double last_ = -1.0;
  bool drawn_ = false;
};

}  // namespace

int cmdPlan(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  std::vector<std::string> valued = plannerFlags();
  valued.push_back("out");
  Args args(argv, valued, {"quiet", "graph"});
  if (args.positional().size() != 1) throw UsageError("expected one scene file");
  auto scene = loadScene(args.positional()[0]);
  PlannerSettings settings = scene->planner;
  applyPlannerFlags(args, settings);
  for (const auto& w : scene->warnings) err << "warning: " << w << "\n";

  ManipulationPlanner planner(scene, settings);
  ProgressLine progress(out);
  if (isTerminal(out) && !args.has("quiet")) planner.setObserver(&progress);
  const PlanResult result = planner.solve(StopCondition());
  progress.finish();

  const auto& st = result.stats;
  out << (result.solved ? "solved" : "NOT SOLVED (" + result.status + ")") << " in " << std::fixed << std::setprecision(2)
      << st.value("total_time_s", 0.0) << " s: " << st.value("segments", 0) << " segments, " << st.value("regrasps", 0)
      << " re-grasps, path length " << std::setprecision(2) << st.value("path_length", 0.0) << "\n";
  out << "  graph " << st.value("manipulation_nodes", 0) << " nodes, " << st.value("manipulation_paths", 0) << " edges, "
      << st.value("components", 0) << " components after " << st.value("iterations", 0) << " iterations; "
      << st.value("collision_checks", 0) << " collision checks, " << st.value("local_cgcp_paths", 0) << " CG∩CP paths, "
      << st.value("transit_transfer_paths", 0) << " transit/transfer paths, " << st.value("dynamic_updates", 0)
      << " dynamic updates (seed " << settings.seed << ", alpha " << settings.alpha << ")\n";
  if (result.solved)
    out << "  smoothing (re-grasp removal, shortcuts): " << st.value("smoothing_checks", 0) << " of the checks, "
        << std::setprecision(2) << st.value("smoothing_time_s", 0.0) << " s\n";
  else
    out << "  reason: " << result.reason << "\n";
  if (auto file = args.get("out")) {
    nlohmann::json j = toJson(*scene, result);
    if (args.has("graph")) {
      // The manipulation graph itself, for inspection: nodes with their classes, parameters and
      // component, edges with their type.
      const RoadmapSnapshot snap = planner.snapshot();
      nlohmann::json nodes = nlohmann::json::array(), edges = nlohmann::json::array();
      for (const auto& n : snap.nodes)
        nodes.push_back({{"id", n.id}, {"component", n.component}, {"grasp", n.grasp}, {"placement", n.placement},
                         {"object", {n.objectPosition.x(), n.objectPosition.y(), n.objectPosition.z()}},
                         {"q", std::vector<double>(n.q.data(), n.q.data() + n.q.size())}});
      for (const auto& e : snap.edges)
        edges.push_back({{"a", e.a}, {"b", e.b}, {"type", e.type == EdgeType::Type1 ? "type1" : e.type == EdgeType::Type2a ? "type2a" : "type2b"}});
      j["graph"] = {{"nodes", nodes}, {"edges", edges}};
    }
    writeFileAtomically(*file, j.dump(1) + "\n");
    out << "  result written to " << *file << "\n";
  }
  return result.solved ? kOk : kFailed;
}

int cmdValidate(const std::vector<std::string>& argv, std::ostream& out, std::ostream&) {
  Args args(argv, {});
  if (args.positional().size() != 2) throw UsageError("expected a scene file and a result file");
  auto scene = loadScene(args.positional()[0]);
  const PlanResult result = readPlanResult(*scene, args.positional()[1]);
  PathValidator validator(scene);
  const ValidationReport report = validator.validate(result);
  if (report.valid) {
    out << "valid: " << result.path.segments.size() << " segments, " << report.statesChecked
        << " states checked at " << report.resolution << " m\n";
    return kOk;
  }
  out << "invalid: " << report.first.describe() << "\n";
  return kFailed;
}

}  // namespace regrasp::cli
