// Kernel microbenchmarks on the Cage scene: validity checks, motion checks, FK and IK per second.
#include <benchmark/benchmark.h>

#include <random>

#include "regrasp/collision.h"
#include "regrasp/motion.h"
#include "regrasp/kinematics.h"

using namespace regrasp;

namespace {

std::shared_ptr<const Scene> cage() {
  static const auto scene = loadScene(std::string(REGRASP_SOURCE_DIR) + "/scenes/cage/scene.yaml");
  return scene;
}

std::vector<VectorX> randomConfigs(const RobotModel& m, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<VectorX> out;
  for (int i = 0; i < n; ++i) {
    VectorX q(m.dof());
    for (int v = 0; v < m.dof(); ++v)
      q[v] = std::uniform_real_distribution<double>(m.variables()[v].lower, m.variables()[v].upper)(rng);
    out.push_back(q);
  }
  return out;
}

void BM_ValidityCheck(benchmark::State& state) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  const auto qs = randomConfigs(scene->robot, 4096, 1);
  const ObjectState bar = ObjectState::placed(scene->placements[0].objectPose(scene->start.params));
  std::size_t i = 0, valid = 0;
  for (auto _ : state) {
    valid += ctx.valid(qs[i++ & 4095], bar);
  }
  state.counters["checks/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ValidityCheck);

// Straight motions of the Cage arm, 1 cm resolution, the bar resting at its start: every state
// checked (arg 0), or skipping those certificates prove free (arg 1, what the planners do).
void BM_MotionCheck(benchmark::State& state) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  const MotionMetric metric(*scene);
  const RobotModel& m = scene->robot;
  const ObjectState bar = ObjectState::placed(scene->placements[0].objectPose(scene->start.params));
  // Free motions 0.5 rad long in every joint from valid states (as short transit/transfer
  // motions and roadmap edges are): the case certificates are for.
  std::vector<std::pair<VectorX, VectorX>> motions;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  SegmentCheck check;
  check.step = 0.01;
  for (const VectorX& a : randomConfigs(m, 4096, 7)) {
    if (motions.size() == 256) break;
    VectorX b = a;
    for (int i = 0; i < m.dof(); ++i) b[i] += u(rng);
    m.enforceBounds(b);
    if (ctx.valid(a, bar) && ctx.valid(b, bar) && segmentValid(ctx, metric, a, b, bar, check)) motions.emplace_back(a, b);
  }
  const bool certify = state.range(0) == 1;
  std::uint64_t states = 0;
  const std::uint64_t checks0 = ctx.counters.checks;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = motions[i++ % motions.size()];
    const int n = metric.steps(a, b, check.step, false);
    states += static_cast<std::uint64_t>(n - 1);
    if (certify) {
      benchmark::DoNotOptimize(segmentValid(ctx, metric, a, b, bar, check));
    } else {
      bool ok = true;
      for (int k = 1; k < n && ok; ++k) ok = ctx.valid(m.interpolate(a, b, double(k) / n), bar);
      benchmark::DoNotOptimize(ok);
    }
  }
  state.counters["states/s"] = benchmark::Counter(static_cast<double>(states), benchmark::Counter::kIsRate);
  state.counters["checks/state"] = static_cast<double>(ctx.counters.checks - checks0) / static_cast<double>(states);
}
BENCHMARK(BM_MotionCheck)->Arg(0)->Arg(1);

void BM_ForwardKinematics(benchmark::State& state) {
  auto scene = cage();
  KinematicsData d(scene->robot);
  const auto qs = randomConfigs(scene->robot, 4096, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(scene->robot, scene->robotBase, qs[i++ & 4095], d);
    benchmark::DoNotOptimize(d.linkPoses.back());
  }
  state.counters["fk/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematics(benchmark::State& state) {
  auto scene = cage();
  const RobotModel& m = scene->robot;
  KinematicsData d(m);
  const auto truths = randomConfigs(m, 512, 3);
  const auto seeds = randomConfigs(m, 512, 4);
  std::vector<Pose> targets;
  for (const auto& q : truths) {
    forwardKinematics(m, scene->robotBase, q, d);
    targets.push_back(d.linkPoses[scene->endEffector]);
  }
  std::mt19937_64 rng(5);
  std::size_t i = 0, solved = 0;
  for (auto _ : state) {
    IkRequest r;
    r.link = scene->endEffector;
    r.target = targets[i & 511];
    solved += solveIk(m, scene->robotBase, r, seeds[i & 511], d, rng).ok();
    ++i;
  }
  state.counters["ik/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_InverseKinematics);

}  // namespace
