// CG∩CP kernels on the Cage scene: closed-chain samples per second (NEW_CONFIG draws, and the
// valid configurations they yield) and Type1 local paths per second (short and long pairs).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <stdexcept>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/cgcp/type1.h"
#include "regrasp/collision.h"
#include "regrasp/scene.h"

namespace {

using namespace regrasp;

struct CageFixture {
  std::shared_ptr<const Scene> scene = loadScene(REGRASP_SOURCE_DIR "/scenes/cage/scene.yaml");
  CollisionWorld world{scene};
};

CageFixture& cage() {
  static CageFixture f;  // loaded once for all benchmarks of this file
  return f;
}

/// Valid CG∩CP configurations of the Cage, drawn with a fixed seed.
std::vector<CgcpConfig> cageConfigs(std::size_t n) {
  CageFixture& f = cage();
  CollisionContext ctx(f.world);
  ClosedChainSampler sampler(f.world, f.scene->planner);
  std::mt19937_64 rng(42);
  std::vector<CgcpConfig> out;
  for (int draw = 0; out.size() < n && draw < 100000; ++draw)
    for (const auto& c : sampler.sample(ctx, rng))
      if (out.size() < n) out.push_back(c);
  if (out.size() < n) throw std::runtime_error("bench: too few CG∩CP configurations on the Cage");
  return out;
}

void BM_CgcpSample(benchmark::State& state) {
  CageFixture& f = cage();
  CollisionContext ctx(f.world);
  ClosedChainSampler sampler(f.world, f.scene->planner);
  std::mt19937_64 rng(1);
  std::uint64_t configs = 0;
  for (auto _ : state) {
    auto out = sampler.sample(ctx, rng);
    configs += out.size();
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["configs/s"] = benchmark::Counter(double(configs), benchmark::Counter::kIsRate);
  state.counters["checks/draw"] = double(ctx.counters.checks) / double(state.iterations());
  const SamplerCounters& c = sampler.counters();
  state.counters["unreachable%"] = 100.0 * double(c.unreachable + c.activeRejected) / double(c.draws);
  state.counters["ik_failed%"] = 100.0 * double(c.ikFailed) / double(c.draws);
}
BENCHMARK(BM_CgcpSample)->Unit(benchmark::kMicrosecond);

/// Type1 paths between a configuration and a neighbour: parameters moved by `range(0)` mm
/// (placement) and the same along the grasp, the passive joints continued by closeNear.
void BM_Type1Short(benchmark::State& state) {
  CageFixture& f = cage();
  CollisionContext ctx(f.world);
  ClosedChainSampler sampler(f.world, f.scene->planner);
  Type1LocalPlanner type1(f.world, f.scene->planner);
  const double d = state.range(0) * 1e-3;
  std::vector<std::pair<CgcpConfig, CgcpConfig>> pairs;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const CgcpConfig& a : cageConfigs(200)) {
    VectorX qg = a.qGrasp, qp = a.qPlace;
    for (Eigen::Index k = 0; k < qg.size(); ++k) qg[k] += d * g(rng);
    for (Eigen::Index k = 0; k < qp.size(); ++k) qp[k] += d * g(rng);
    qg = f.scene->grasps[a.grasp].chain.clamp(qg);
    qp = f.scene->placements[a.placement].chain.clamp(qp);
    if (auto b = sampler.closeNear(a.grasp, qg, a.placement, qp, a.q, ctx)) pairs.emplace_back(a, *b);
  }
  if (pairs.empty()) throw std::runtime_error("bench: no Type1 pairs");
  std::size_t k = 0, connected = 0;
  const std::uint64_t checks0 = ctx.counters.checks;
  for (auto _ : state) {
    const auto& [a, b] = pairs[k++ % pairs.size()];
    connected += type1.connect(a, b, ctx) ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["connected%"] = 100.0 * double(connected) / double(state.iterations());
  state.counters["checks/path"] = double(ctx.counters.checks - checks0) / double(state.iterations());
}
BENCHMARK(BM_Type1Short)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

/// Type1 paths between random configurations of the same (i, j) (what visibility tests try).
void BM_Type1Random(benchmark::State& state) {
  CageFixture& f = cage();
  CollisionContext ctx(f.world);
  Type1LocalPlanner type1(f.world, f.scene->planner);
  const std::vector<CgcpConfig> configs = cageConfigs(200);
  std::vector<std::pair<CgcpConfig, CgcpConfig>> pairs;
  for (std::size_t i = 0; i + 1 < configs.size(); ++i)
    for (std::size_t j = i + 1; j < configs.size() && pairs.size() < 400; j += 37)
      if (configs[i].grasp == configs[j].grasp && configs[i].placement == configs[j].placement)
        pairs.emplace_back(configs[i], configs[j]);
  std::size_t k = 0, connected = 0;
  const std::uint64_t checks0 = ctx.counters.checks;
  for (auto _ : state) {
    const auto& [a, b] = pairs[k++ % pairs.size()];
    connected += type1.connect(a, b, ctx) ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["connected%"] = 100.0 * double(connected) / double(state.iterations());
  state.counters["checks/path"] = double(ctx.counters.checks - checks0) / double(state.iterations());
}
BENCHMARK(BM_Type1Random)->Unit(benchmark::kMicrosecond);

}  // namespace
