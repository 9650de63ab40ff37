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

std::optional<DrawnQuery> ConnectionQuerySampler::pair(CollisionContext& ctx, DrawnQuery::Kind kind, int attempts) {
  const Scene& s = world_.scene();
  const bool transit = kind == DrawnQuery::Kind::Transit;
  for (int a = 0; a < attempts; ++a) {
    // What the two ends share (a transit's placement, a transfer's grasp) is drawn once; the
    // other domain anew for each end.
    const int shared = randomIndex(transit ? s.placements.size() : s.grasps.size());
    const VectorX params = randomParams(transit ? s.placements[shared].chain : s.grasps[shared].chain);
    auto end = [&](int tries) {
      return transit ? draw(ctx, randomIndex(s.grasps.size()), VectorX(), shared, params, true, tries)
                     : draw(ctx, shared, params, randomIndex(s.placements.size()), VectorX(), false, tries);
    };
    auto first = end(5);
    if (!first) continue;
    auto second = end(attempts);
    if (!second) continue;
    DrawnQuery d;
    d.kind = kind;
    d.from = std::move(*first);
    d.to = std::move(*second);
    d.query.from = d.from.q;
    d.query.to = d.to.q;
    d.query.object = transit ? placedState(s, d.from) : graspedState(s, d.from);
    return d;
  }
  return std::nullopt;
}

std::optional<DrawnQuery> ConnectionQuerySampler::transit(CollisionContext& ctx, int attempts) {
  return pair(ctx, DrawnQuery::Kind::Transit, attempts);
}

std::optional<DrawnQuery> ConnectionQuerySampler::transfer(CollisionContext& ctx, int attempts) {
  return pair(ctx, DrawnQuery::Kind::Transfer, attempts);
}

}  // namespace regrasp
