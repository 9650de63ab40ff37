// Kernel microbenchmarks on the Cage scene: validity checks, FK and IK per second.
#include <benchmark/benchmark.h>

#include <random>

#include "regrasp/collision.h"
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
