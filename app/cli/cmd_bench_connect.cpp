// regrasp bench-connect SCENE: the connection planner (paper §5.2) against plain RRT-Connect
// and OMPL's RRTConnect on one fixed batch of transit and transfer queries between CG∩CP
// configurations, all driven through the same collision checker.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <ostream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "planner_options.h"
#include "regrasp/connect/connection_planner.h"
#include "regrasp/connect/query_sampler.h"
#include "regrasp/connect/validity.h"
#include "regrasp/parameters.h"
#include "regrasp/scene.h"

#ifdef REGRASP_HAVE_OMPL
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

namespace regrasp::cli {

namespace {

/// One planner's outcome on one query.
struct Run {
  bool solved = false;
  bool valid = false;     // re-checked independently (Full scope, settings.stepSize)
  double seconds = 0.0;   // wall clock
  double cpuSeconds = 0.0;  // this thread's CPU time: unaffected by other processes
  std::uint64_t checks = 0;
  std::string status;
  int pathStates = 0;     // states a validator visits along the path (its checking cost)
};

struct Summary {
  std::string name;
  std::vector<Run> runs;
  int solved() const {
    return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.solved; }));
  }
  int valid() const {
    return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.valid; }));
  }
  double meanTime() const {
    double s = 0;
    for (const Run& r : runs) s += r.seconds;
    return runs.empty() ? 0.0 : s / runs.size();
  }
  double medianTime() const {
    std::vector<double> t;
    for (const Run& r : runs) t.push_back(r.seconds);
    if (t.empty()) return 0.0;
    std::sort(t.begin(), t.end());
    const std::size_t n = t.size();
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  }
  double medianCpuTime() const {
    std::vector<double> t;
    for (const Run& r : runs) t.push_back(r.cpuSeconds);
    if (t.empty()) return 0.0;
    std::sort(t.begin(), t.end());
    const std::size_t n = t.size();
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  }
  double meanCpuTime() const {
    double s = 0;
    for (const Run& r : runs) s += r.cpuSeconds;
    return runs.empty() ? 0.0 : s / runs.size();
  }
  double meanChecks() const {
    double s = 0;
    for (const Run& r : runs) s += static_cast<double>(r.checks);
    return runs.empty() ? 0.0 : s / runs.size();
  }
  nlohmann::json json() const {
    return {{"success", runs.empty() ? 0.0 : double(solved()) / runs.size()},
            {"solved", solved()},
            {"valid", valid()},
            {"queries", runs.size()},
            {"mean_time_s", meanTime()},
            {"median_time_s", medianTime()},
            {"mean_cpu_time_s", meanCpuTime()},
            {"median_cpu_time_s", medianCpuTime()},
            {"mean_collision_checks", meanChecks()}};
  }
};

/// CPU time of the calling thread (s).
double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

#ifdef REGRASP_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

VectorX fromOmpl(const ob::State* s, int dof) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  VectorX q(dof);
  for (int i = 0; i < dof; ++i) q[i] = v->values[i];
  return q;
}

/// R^n with the robot's own joint semantics: continuous variables wrap (distance and
/// interpolation along the shortest angle, as RobotModel does), so OMPL's RRTConnect moves
/// through the same joint space as ours.
class JointStateSpace : public ob::RealVectorStateSpace {
public:
  explicit JointStateSpace(const RobotModel& robot) : ob::RealVectorStateSpace(robot.dof()) {
    ob::RealVectorBounds bounds(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) {
      const Variable& v = robot.variables()[i];
      bounds.setLow(i, v.continuous ? -kPi : v.lower);
      bounds.setHigh(i, v.continuous ? kPi : v.upper);
      continuous_.push_back(v.continuous);
    }
    setBounds(bounds);
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    const double* x = a->as<StateType>()->values;
    const double* y = b->as<StateType>()->values;
    double sum = 0.0;
    for (std::size_t i = 0; i < continuous_.size(); ++i) {
      const double d = continuous_[i] ? wrapAngle(y[i] - x[i]) : y[i] - x[i];
      sum += d * d;
    }
    return std::sqrt(sum);
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    const double* x = from->as<StateType>()->values;
    const double* y = to->as<StateType>()->values;
    double* out = state->as<StateType>()->values;
    for (std::size_t i = 0; i < continuous_.size(); ++i)
      out[i] = continuous_[i] ? wrapAngle(x[i] + t * wrapAngle(y[i] - x[i])) : x[i] + t * (y[i] - x[i]);
  }
  void enforceBounds(ob::State* state) const override {
    double* v = state->as<StateType>()->values;
    for (std::size_t i = 0; i < continuous_.size(); ++i)
      v[i] = continuous_[i] ? wrapAngle(v[i]) : std::clamp(v[i], getBounds().low[i], getBounds().high[i]);
  }
  bool satisfiesBounds(const ob::State* state) const override {
    const double* v = state->as<StateType>()->values;
    for (std::size_t i = 0; i < continuous_.size(); ++i)
      if (!continuous_[i] && (v[i] < getBounds().low[i] - 1e-12 || v[i] > getBounds().high[i] + 1e-12)) return false;
    return true;
  }

private:
  std::vector<bool> continuous_;
};

/// OMPL's motion check through regrasp's segmentValid. Like OMPL's DiscreteMotionValidator it
/// also checks the motion's end state, which RRTConnect relies on for its start tree.
class SegmentMotionValidator : public ob::MotionValidator {
public:
  SegmentMotionValidator(const ob::SpaceInformationPtr& si, CollisionContext& ctx, const MotionMetric& metric,
                         const ObjectState& object, double step)
      : ob::MotionValidator(si), ctx_(ctx), edge_(fullEdgeValidity(ctx, metric, object, step)), object_(object),
        dof_(ctx.scene().robot.dof()) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const VectorX b = fromOmpl(s2, dof_);
    const bool ok = ctx_.valid(b, object_) && edge_(fromOmpl(s1, dof_), b);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& lastValid) const override {
    // Not used by RRTConnect; answers conservatively with the motion's start as last valid.
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (lastValid.first) si_->copyState(lastValid.first, s1);
      lastValid.second = 0.0;
    }
    return ok;
  }

private:
  CollisionContext& ctx_;
  EdgeValidity edge_;
  ObjectState object_;
  int dof_;
};

Run solveOmpl(const Scene& scene, const ConnectionQuery& q, CollisionContext& ctx, const MotionMetric& metric,
              const PlannerSettings& settings, std::vector<VectorX>& path) {
  const RobotModel& robot = scene.robot;
  const int dof = robot.dof();
  auto space = std::make_shared<JointStateSpace>(robot);
  og::SimpleSetup ss(space);
  const ObjectState object = q.object;
  ss.setStateValidityChecker([&ctx, object, dof](const ob::State* s) { return ctx.valid(fromOmpl(s, dof), object); });
  ss.getSpaceInformation()->setMotionValidator(std::make_shared<SegmentMotionValidator>(
      ss.getSpaceInformation(), ctx, metric, object, settings.stepSize));
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < dof; ++i) {
    start[i] = q.from[i];
    goal[i] = q.to[i];
  }
  ss.setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(ss.getSpaceInformation());
  planner->setRange(settings.rrtRange);
  ss.setPlanner(planner);
  Run run;
  const std::uint64_t checks0 = ctx.counters.checks;
  const double cpu0 = threadSeconds();  // outside the wall-clock span, as in (b) below
  const Stopwatch clock;
  ss.setup();
  const StopCondition stop = StopCondition::timeout(q.budgetSeconds);
  const ob::PlannerStatus status = ss.solve(ob::PlannerTerminationCondition([&stop] { return stop(); }));
  run.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (run.solved)
    for (const ob::State* s : ss.getSolutionPath().getStates()) path.push_back(fromOmpl(s, dof));
  run.seconds = clock.seconds();
  run.cpuSeconds = threadSeconds() - cpu0;
  run.checks = ctx.counters.checks - checks0;
  run.status = status.asString();
  return run;
}
#endif

void printRow(std::ostream& out, const Summary& s) {
  char line[160];
  // Milliseconds with three decimals: a median query takes tens of microseconds.
  std::snprintf(line, sizeof(line), "%-18s %4d/%-4zu %9.3f %10.3f %13.3f %12.1f\n", s.name.c_str(), s.solved(),
                s.runs.size(), 1e3 * s.meanTime(), 1e3 * s.medianTime(), 1e3 * s.medianCpuTime(), s.meanChecks());
  out << line;
}

}  // namespace

int cmdBenchConnect(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  std::vector<std::string> valued = plannerFlags();
  valued.insert(valued.end(), {"queries", "out", "budget", "cache"});
  Args args(argv, valued, {"no-ompl", "per-query"});
  if (args.positional().size() != 1) throw UsageError("expected one scene file");
  const long long nQueries = args.getInt("queries").value_or(50);
  if (nQueries < 1 || nQueries > 100000) throw UsageError("option --queries must be in [1, 100000]");
  const double budget = args.getDouble("budget").value_or(10.0);
  if (!(budget > 0.0)) throw UsageError("option --budget must be positive (seconds per query and planner)");
  auto scene = loadScene(args.positional()[0]);
  PlannerSettings settings = scene->planner;
  applyPlannerFlags(args, settings);
  const std::uint64_t seed = settings.seed;
  const CollisionWorld world(scene);
  CollisionContext ctx(world), checker(world);  // `checker` re-validates, outside the counts
  const MotionMetric metric(*scene);

  // The fixed batch: transit and transfer queries alternate.
  ConnectionQuerySampler sampler(world, settings, seed);
  std::vector<DrawnQuery> queries;
  for (long long i = 0, misses = 0; static_cast<long long>(queries.size()) < nQueries; ++i) {
    auto d = i % 2 == 0 ? sampler.transit(checker) : sampler.transfer(checker);
    if (!d) {
      if (++misses > 10 * nQueries) return reportError(err, "could not draw CG∩CP query ends on this scene");
      continue;
    }
    d->query.budgetSeconds = budget;
    d->query.rrtIterations = settings.rrtMaxIterations;
    // All three planners check at step_size and are validated there below: the labelled planner's
    // extra pass at the validator's resolution would be work the other two do not do.
    d->query.validatorResolution = false;
    queries.push_back(std::move(*d));
  }
  // A planner's run on query d, its path re-checked independently (outside the timings).
  auto record = [&](Summary& summary, Run run, const std::vector<VectorX>& path, const DrawnQuery& d) {
    run.valid = run.solved && !path.empty() && path.front() == d.query.from && path.back() == d.query.to &&
                pathValid(checker, metric, path, d.query.object, settings.stepSize);
    run.pathStates = 0;
    for (std::size_t k = 1; k < path.size(); ++k)
      run.pathStates += segmentSteps(metric, path[k - 1], path[k], d.query.object, settings.stepSize);
    summary.runs.push_back(run);
  };

  // (a) Labelled static roadmap with RRT-Connect repairs; its roadmap is built once, first.
  ConnectionPlanner planner(world, settings, seed);
  if (const auto cache = args.get("cache")) planner.setCacheFile(*cache);
  planner.buildStaticRoadmap(ctx, StopCondition());
  const StaticRoadmapInfo& info = planner.roadmapInfo();
  Summary labelled{"labelled_roadmap", {}}, plain{"rrt_connect", {}}, ompl{"ompl_rrt_connect", {}};
  std::vector<ConnectionResult> connection;
  bool withOmpl = false;
#ifdef REGRASP_HAVE_OMPL
  withOmpl = !args.has("no-ompl");
  if (withOmpl) {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  }
#endif
  // The planners take turns on each query, so a change in machine load (other processes) falls
  // on all of them alike. Which one goes first rotates: a planner that follows another on the
  // same query finds the caches warm (the same meshes, near the same states); on the Cage,
  // RRT-Connect first instead of the labelled planner raised the median ratio by 13-15 %.
  std::vector<std::function<void(std::size_t)>> solvers;
  solvers.push_back([&](std::size_t i) {
    const DrawnQuery& d = queries[i];
    const double cpu0 = threadSeconds();
    ConnectionResult r = planner.plan(d.query, ctx, StopCondition());
    Run run;
    run.cpuSeconds = threadSeconds() - cpu0;
    run.solved = r.solved();
    run.seconds = r.seconds;
    run.checks = r.checks;
    run.status = toString(r.status);
    record(labelled, run, r.path, d);
    connection.push_back(std::move(r));
  });
  solvers.push_back([&](std::size_t i) {
    const DrawnQuery& d = queries[i];
    // (b) Plain RRT-Connect: same validity, range and budget, no iteration cap.
    RrtConnectRequest request;
    request.start = d.query.from;
    request.goal = d.query.to;
    request.maxIterations = std::numeric_limits<int>::max();
    request.range = settings.rrtRange;
    std::mt19937_64 rng(seed * 1000003ULL + i);
    const std::uint64_t checks0 = ctx.counters.checks;
    // The CPU clock is read outside the wall-clock span: reading it is a system call (1.7 us on
    // the benchmark VM, 1.4 % of a median query here), and (a)'s span, inside plan(), has none.
    const double cpu0 = threadSeconds();
    const Stopwatch clock;
    const RrtConnectResult r = rrtConnect(scene->robot, request, fullStateValidity(ctx, d.query.object),
                                          fullEdgeValidity(ctx, metric, d.query.object, settings.stepSize), rng,
                                          StopCondition::timeout(budget));
    Run run;
    run.seconds = clock.seconds();
    run.cpuSeconds = threadSeconds() - cpu0;
    run.checks = ctx.counters.checks - checks0;
    run.solved = r.solved();
    run.status = toString(r.status);
    record(plain, run, r.path, d);
  });
#ifdef REGRASP_HAVE_OMPL
  if (withOmpl)
    solvers.push_back([&](std::size_t i) {
      const DrawnQuery& d = queries[i];
      // (c) OMPL's RRTConnect through the same checker.
      std::vector<VectorX> path;
      const Run run = solveOmpl(*scene, d.query, ctx, metric, settings, path);
      record(ompl, run, path, d);
    });
#endif
  for (std::size_t i = 0; i < queries.size(); ++i)
    for (std::size_t k = 0; k < solvers.size(); ++k) solvers[(i + k) % solvers.size()](i);

  const ConnectionStats& cs = planner.stats();
  int transit = 0;
  for (const DrawnQuery& d : queries) transit += d.kind == DrawnQuery::Kind::Transit;
  nlohmann::json j;
  j["scene"] = scene->path;
  j["seed"] = seed;
  j["queries"] = queries.size();
  j["transit_queries"] = transit;
  j["transfer_queries"] = static_cast<int>(queries.size()) - transit;
  j["budget_s"] = budget;
  j["step_size"] = settings.stepSize;
  j["rrt_range"] = settings.rrtRange;
  j["roadmap_build_time_s"] = info.seconds;
  j["roadmap"] = {{"nodes", info.nodes},       {"edges", info.edges},         {"components", info.components},
                  {"checks", info.checks},     {"from_cache", info.fromCache}, {"cache_file", info.cacheFile}};
  j["labelled_roadmap"] = labelled.json();
  j["labelled_roadmap"]["dynamic_updates"] = cs.dynamicUpdates;
  j["labelled_roadmap"]["repairs"] = cs.repairs;
  j["labelled_roadmap"]["rrt_calls"] = cs.rrtCalls;
  j["labelled_roadmap"]["fallbacks"] = cs.fallbacks;
  j["labelled_roadmap"]["edges_labelled"] = cs.edgesLabelled;
  j["rrt_connect"] = plain.json();
  if (withOmpl) j["ompl_rrt_connect"] = ompl.json();
  else j["ompl_rrt_connect"] = nullptr;
  if (args.has("per-query")) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < queries.size(); ++i) {
      nlohmann::json row = {{"kind", queries[i].kind == DrawnQuery::Kind::Transit ? "transit" : "transfer"},
                            {"labelled_roadmap", {{"status", labelled.runs[i].status},
                                                  {"time_s", labelled.runs[i].seconds},
                                                  {"cpu_time_s", labelled.runs[i].cpuSeconds},
                                                  {"checks", labelled.runs[i].checks},
                                                  {"path_states", labelled.runs[i].pathStates},
                                                  {"repairs", connection[i].repairs},
                                                  {"blocked_edges", connection[i].blockedEdges},
                                                  {"edges_labelled", connection[i].edgesLabelled},
                                                  {"edges_culled", connection[i].edgesCulled},
                                                  {"searches", connection[i].searches},
                                                  {"fallback", connection[i].fallback}}},
                            {"rrt_connect", {{"status", plain.runs[i].status},
                                             {"time_s", plain.runs[i].seconds},
                                             {"cpu_time_s", plain.runs[i].cpuSeconds},
                                             {"checks", plain.runs[i].checks},
                                             {"path_states", plain.runs[i].pathStates}}}};
      if (withOmpl)
        row["ompl_rrt_connect"] = {{"status", ompl.runs[i].status},
                                   {"time_s", ompl.runs[i].seconds},
                                   {"cpu_time_s", ompl.runs[i].cpuSeconds},
                                   {"checks", ompl.runs[i].checks},
                                   {"path_states", ompl.runs[i].pathStates}};
      rows.push_back(row);
    }
    j["per_query"] = rows;
  }

  char head[200];
  std::snprintf(head, sizeof(head), "%zu queries (%d transit, %zu transfer), budget %.1f s, seed %llu\n",
                queries.size(), transit, queries.size() - transit, budget, static_cast<unsigned long long>(seed));
  out << "bench-connect " << scene->name << ": " << head;
  std::snprintf(head, sizeof(head), "static roadmap: %d nodes, %d edges, %d components, %.3f s%s\n", info.nodes,
                info.edges, info.components, info.seconds, info.fromCache ? " (from cache)" : "");
  out << head;
  out << "planner            solved    mean_ms  median_ms median_cpu_ms  mean_checks\n";
  printRow(out, labelled);
  printRow(out, plain);
  if (withOmpl) printRow(out, ompl);
  else out << "ompl_rrt_connect   (not built with OMPL, or --no-ompl)\n";
  std::snprintf(head, sizeof(head),
                "labelled roadmap: %llu dynamic updates, %llu repairs, %llu RRT calls, %llu fallbacks, "
                "%llu edges labelled\n",
                static_cast<unsigned long long>(cs.dynamicUpdates), static_cast<unsigned long long>(cs.repairs),
                static_cast<unsigned long long>(cs.rrtCalls), static_cast<unsigned long long>(cs.fallbacks),
                static_cast<unsigned long long>(cs.edgesLabelled));
  out << head;
  const double speedupPlain = labelled.medianTime() > 0 ? plain.medianTime() / labelled.medianTime() : 0.0;
  std::snprintf(head, sizeof(head), "median speed-up of the labelled roadmap: %.1fx over rrt_connect", speedupPlain);
  out << head;
  if (withOmpl && labelled.medianTime() > 0) {
    std::snprintf(head, sizeof(head), ", %.1fx over ompl_rrt_connect", ompl.medianTime() / labelled.medianTime());
    out << head;
  }
  out << "\n";
  int invalid = (labelled.solved() - labelled.valid()) + (plain.solved() - plain.valid()) + (ompl.solved() - ompl.valid());
  if (invalid > 0) err << "bench-connect: " << invalid << " solved paths failed the independent re-check\n";

  if (const auto file = args.get("out")) {
    std::ofstream f(*file);
    if (!f) return reportError(err, "cannot write '" + *file + "'");
    f << j.dump(2) << "\n";
    if (!f) return reportError(err, "failed writing '" + *file + "'");
  }
  return invalid > 0 ? kFailed : kOk;
}

}  // namespace regrasp::cli
