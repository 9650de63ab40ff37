#include "regrasp/connect/query_sampler.h"

namespace regrasp {

ConnectionQuerySampler::ConnectionQuerySampler(const CollisionWorld& world, const PlannerSettings& settings,
                                               std::uint64_t seed)
    : world_(world), sampler_(world, settings), rng_(seed) {}

VectorX ConnectionQuerySampler::randomParams(const VirtualChain& chain) {
  VectorX p(chain.dimension());
  for (int i = 0; i < chain.dimension(); ++i) {
    const VirtualJoint& j = chain.joints[i];
    p[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng_);
  }
  return p;
}

int ConnectionQuerySampler::randomIndex(std::size_t count) {
  return std::uniform_int_distribution<int>(0, static_cast<int>(count) - 1)(rng_);
}

std::optional<CgcpConfig> ConnectionQuerySampler::draw(CollisionContext& ctx, int grasp, const VectorX& qGrasp,
                                                       int placement, const VectorX& qPlace, bool placed,
                                                       int attempts) {
  const Scene& s = world_.scene();
  for (int a = 0; a < attempts; ++a) {
    const VectorX g = qGrasp.size() > 0 || s.grasps[grasp].chain.dimension() == 0 ? qGrasp
                                                                                    : randomParams(s.grasps[grasp].chain);
    const VectorX p = qPlace.size() > 0 || s.placements[placement].chain.dimension() == 0
                          ? qPlace
                          : randomParams(s.placements[placement].chain);
    std::vector<CgcpConfig> branches = sampler_.close(grasp, g, placement, p, ctx, rng_);
    // The sampler checks the held object; a transit end must also clear the resting one.
    std::vector<CgcpConfig> valid;
    for (CgcpConfig& c : branches)
      if (!placed || ctx.valid(c.q, placedState(s, c))) valid.push_back(std::move(c));
    if (!valid.empty()) return valid[randomIndex(valid.size())];
  }
  return std::nullopt;
}

std::optional<DrawnQuery> ConnectionQuerySampler::transit(CollisionContext& ctx, int attempts) {
  const Scene& s = world_.scene();
  for (int a = 0; a < attempts; ++a) {
    const int j = randomIndex(s.placements.size());
    const VectorX qPlace = randomParams(s.placements[j].chain);
    auto first = draw(ctx, randomIndex(s.grasps.size()), VectorX(), j, qPlace, true, 5);
    if (!first) continue;
    auto second = draw(ctx, randomIndex(s.grasps.size()), VectorX(), j, qPlace, true, attempts);
    if (!second) continue;
    DrawnQuery d;
    d.kind = DrawnQuery::Kind::Transit;
    d.from = std::move(*first);
    d.to = std::move(*second);
    d.query.from = d.from.q;
    d.query.to = d.to.q;
    d.query.object = placedState(s, d.from);
    return d;
  }
  return std::nullopt;
}

std::optional<DrawnQuery> ConnectionQuerySampler::transfer(CollisionContext& ctx, int attempts) {
  const Scene& s = world_.scene();
  for (int a = 0; a < attempts; ++a) {
    const int i = randomIndex(s.grasps.size());
    const VectorX qGrasp = randomParams(s.grasps[i].chain);
    auto first = draw(ctx, i, qGrasp, randomIndex(s.placements.size()), VectorX(), false, 5);
    if (!first) continue;
    auto second = draw(ctx, i, qGrasp, randomIndex(s.placements.size()), VectorX(), false, attempts);
    if (!second) continue;
    DrawnQuery d;
    d.kind = DrawnQuery::Kind::Transfer;
    d.from = std::move(*first);
    d.to = std::move(*second);
    d.query.from = d.from.q;
    d.query.to = d.to.q;
    d.query.object = graspedState(s, d.from);
    return d;
  }
  return std::nullopt;
}

}  // namespace regrasp
