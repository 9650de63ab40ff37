// Connection-planner kernels on the Cage scene: validity checks per scope (what labelling
// saves), nearest-neighbour queries (VP-tree against a linear scan), and whole transit /
// transfer queries with the labelled roadmap and with plain RRT-Connect.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <stdexcept>

#include "regrasp/connect/connection_planner.h"
#include "regrasp/connect/nearest_neighbors.h"
#include "regrasp/connect/query_sampler.h"
#include "regrasp/connect/validity.h"
#include "regrasp/scene.h"

namespace {

using namespace regrasp;

struct ConnectCage {
  std::shared_ptr<const Scene> scene = loadScene(REGRASP_SOURCE_DIR "/scenes/cage/scene.yaml");
  CollisionWorld world{scene};
  CollisionContext ctx{world};
  std::vector<DrawnQuery> queries;
  std::unique_ptr<ConnectionPlanner> planner;
  ConnectCage() {
    ConnectionQuerySampler sampler(world, scene->planner, 1);
    for (int i = 0; queries.size() < 40 && i < 400; ++i) {
      auto d = i % 2 ? sampler.transfer(ctx) : sampler.transit(ctx);
      if (!d) continue;
      // As in `regrasp bench-connect`: RRT-Connect has no pass at the validator's resolution, so
      // the labelled planner's is off here too.
      d->query.validatorResolution = false;
      queries.push_back(std::move(*d));
    }
    if (queries.size() < 40) throw std::runtime_error("bench: too few Cage queries");
    planner = std::make_unique<ConnectionPlanner>(world, scene->planner, 1);
    planner->buildStaticRoadmap(ctx, StopCondition());
  }
};

ConnectCage& cage() {
  static ConnectCage f;  // built once for all benchmarks of this file
  return f;
}

// Arg: 0 Full, 1 RobotOnly, 2 ObjectOnly; second arg: 0 placed bar, 1 held bar.
void BM_CheckScope(benchmark::State& state) {
  ConnectCage& f = cage();
  const CheckScope scope = static_cast<CheckScope>(state.range(0));
  const DrawnQuery& d = f.queries[state.range(1) == 0 ? 0 : 1];
  std::mt19937_64 rng(5);
  // Robot-valid states, as along static-roadmap edges (random ones mostly collide early).
  std::vector<VectorX> qs;
  while (qs.size() < 1024) {
    VectorX q = sampleUniform(f.scene->robot, rng);
    if (f.ctx.robotValid(q)) qs.push_back(std::move(q));
  }
  std::size_t i = 0, valid = 0;
  for (auto _ : state) valid += stateValid(f.ctx, qs[i++ & 1023], d.query.object, scope);
  state.SetItemsProcessed(state.iterations());
  state.counters["valid%"] = 100.0 * double(valid) / double(state.iterations());
}
BENCHMARK(BM_CheckScope)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// Nearest neighbour of a random configuration among N (arg) roadmap-like points.
void BM_NearestVpTree(benchmark::State& state) {
  ConnectCage& f = cage();
  const JointMetric metric(f.scene->robot, f.planner->roadmap().metric().weights());
  NearestNeighbors nn(metric);
  std::mt19937_64 rng(9);
  for (int i = 0; i < state.range(0); ++i) nn.add(sampleUniform(f.scene->robot, rng), i);
  nn.rebuild();
  for (auto _ : state) benchmark::DoNotOptimize(nn.kNearest(sampleUniform(f.scene->robot, rng), 10));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NearestVpTree)->RangeMultiplier(8)->Range(64, 32768)->Unit(benchmark::kMicrosecond);

void BM_NearestLinearScan(benchmark::State& state) {
  ConnectCage& f = cage();
  const JointMetric metric(f.scene->robot, f.planner->roadmap().metric().weights());
  std::mt19937_64 rng(9);
  std::vector<VectorX> pts;
  for (int i = 0; i < state.range(0); ++i) pts.push_back(sampleUniform(f.scene->robot, rng));
  for (auto _ : state) {
    const VectorX q = sampleUniform(f.scene->robot, rng);
    std::vector<std::pair<double, int>> d;
    d.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) d.emplace_back(metric.distance(q, pts[i]), int(i));
    std::partial_sort(d.begin(), d.begin() + std::min<std::size_t>(10, d.size()), d.end());
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NearestLinearScan)->RangeMultiplier(8)->Range(64, 32768)->Unit(benchmark::kMicrosecond);

// One Cage query per iteration, cycling through the fixed batch.
void BM_LabelledRoadmapQuery(benchmark::State& state) {
  ConnectCage& f = cage();
  std::size_t i = 0;
  std::uint64_t checks = 0;
  const std::uint64_t distances0 = f.ctx.counters.distanceQueries;
  for (auto _ : state) {
    const ConnectionResult r = f.planner->plan(f.queries[i++ % f.queries.size()].query, f.ctx, StopCondition());
    checks += r.checks;
    benchmark::DoNotOptimize(r);
  }
  state.counters["checks/query"] = double(checks) / double(state.iterations());
  state.counters["distances/query"] = double(f.ctx.counters.distanceQueries - distances0) / double(state.iterations());
}
BENCHMARK(BM_LabelledRoadmapQuery)->Unit(benchmark::kMillisecond);

void BM_RrtConnectQuery(benchmark::State& state) {
  ConnectCage& f = cage();
  const MotionMetric metric(*f.scene);
  std::mt19937_64 rng(3);
  std::size_t i = 0;
  const std::uint64_t checks0 = f.ctx.counters.checks;
  for (auto _ : state) {
    const DrawnQuery& d = f.queries[i++ % f.queries.size()];
    RrtConnectRequest request;
    request.start = d.query.from;
    request.goal = d.query.to;
    request.maxIterations = 100000;
    request.range = f.scene->planner.rrtRange;
    const RrtConnectResult r =
        rrtConnect(f.scene->robot, request, fullStateValidity(f.ctx, d.query.object),
                   fullEdgeValidity(f.ctx, metric, d.query.object, f.scene->planner.stepSize), rng, StopCondition());
    benchmark::DoNotOptimize(r);
  }
  state.counters["checks/query"] = double(f.ctx.counters.checks - checks0) / double(state.iterations());
}
BENCHMARK(BM_RrtConnectQuery)->Unit(benchmark::kMillisecond);

}  // namespace
