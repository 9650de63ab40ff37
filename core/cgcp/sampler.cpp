#include "regrasp/cgcp/sampler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace regrasp {

namespace {

VectorX uniformParams(const VirtualChain& chain, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  VectorX p(chain.dimension());
  for (int k = 0; k < chain.dimension(); ++k) {
    const VirtualJoint& j = chain.joints[static_cast<std::size_t>(k)];
    p[k] = j.lower + unit(rng) * (j.upper - j.lower);
  }
  return p;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

ClosedChainSampler::ClosedChainSampler(const CollisionWorld& world, const PlannerSettings& settings)
    : world_(world), settings_(settings), reach_(world.scene()), kin_(world.scene().robot),
      reference_(cgcpReferenceConfiguration(world.scene())) {
  const Scene& s = world.scene();
  const RobotModel& model = s.robot;
  if (s.grasps.empty() || s.placements.empty())
    throw std::invalid_argument("closed chain: the scene needs at least one grasp and one placement domain");
  armIk_ = passiveArmIk(s, settings);
  const std::vector<int> chain = model.chainVariables(s.endEffector);
  const int shoulderParent = model.joints()[static_cast<std::size_t>(reach_.joint())].parentLink;
  for (int v : s.activeVariables) {
    if (!contains(chain, v)) continue;  // off the loop: keeps its reference value
    if (model.linkMovesWith(shoulderParent, v))
      upstreamActive_.push_back(v);
    else
      downstreamActive_.push_back(v);
  }
  if (upstreamActive_.empty()) {
    activeSampling_ = ActiveSampling::None;
    return;
  }
  activeSampling_ = ActiveSampling::Rejection;
  // A planar base carrying a shoulder whose axis is the plane normal: sample it directly (else,
  // e.g. a tilted shoulder, rejection).
  planar_ = findPlanarBase(s, kin_);
  if (planar_) activeSampling_ = ActiveSampling::PlanarBase;
}

IkRequest ClosedChainSampler::passiveRequest(const Pose& target) const {
  const Scene& s = scene();
  IkRequest r;
  r.link = s.endEffector;
  r.tip = s.tool;
  r.target = target;
  r.variables = s.passiveVariables;
  r.restarts = settings_.ikRestarts;
  r.maxSolutions = settings_.ikBranches;
  r.tolerance = 1e-9;
  return r;
}

void ClosedChainSampler::sampleUniform(const std::vector<int>& vars, VectorX& q, std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int v : vars) {
    const Variable& var = scene().robot.variables()[static_cast<std::size_t>(v)];
    q[v] = var.lower + unit(rng) * (var.upper - var.lower);
  }
}

bool ClosedChainSampler::samplePlanarBase(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng) {
  const RobotModel& model = scene().robot;
  const int vx = planar_->x, vy = vx + 1, vyaw = vx + 2;
  const Variable& X = model.variables()[static_cast<std::size_t>(vx)];
  const Variable& Y = model.variables()[static_cast<std::size_t>(vy)];
  const Variable& Yaw = model.variables()[static_cast<std::size_t>(vyaw)];
  const Vec3 t = planar_->plane.inverse() * toolTarget.translation();
  // The base moves in the plane, so the target's height along the shoulder axis is fixed.
  const double h = planar_->axisSign * (t.z() - planar_->shoulder.z());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < kRlgAttempts; ++attempt) {
    double rho = 0.0;
    if (!reach_.sampleRadius(h, rng, rho)) return false;
    const double phi = 2.0 * kPi * unit(rng);
    const double yaw = Yaw.lower + unit(rng) * (Yaw.upper - Yaw.lower);
    const Eigen::Vector2d shoulder = t.head<2>() - rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d offset = Eigen::Rotation2Dd(yaw) * planar_->shoulder.head<2>();
    const Eigen::Vector2d xy = shoulder - offset;
    if (xy.x() < X.lower || xy.x() > X.upper || xy.y() < Y.lower || xy.y() > Y.upper) continue;
    q[vx] = xy.x();
    q[vy] = xy.y();
    q[vyaw] = yaw;
    return true;
  }
  return false;
}

bool ClosedChainSampler::sampleRejection(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng) {
  const Scene& s = scene();
  for (int attempt = 0; attempt < kRlgAttempts; ++attempt) {
    sampleUniform(upstreamActive_, q, rng);
    forwardKinematics(s.robot, s.robotBase, q, kin_);
    if (reach_.contains(reach_.axis(s.robot, kin_), toolTarget.translation())) return true;
  }
  return false;
}

bool ClosedChainSampler::sampleActive(const Pose& toolTarget, VectorX& q, std::mt19937_64& rng) {
  if (q.size() != scene().robot.dof())
    throw std::invalid_argument("sampleActive: q has " + std::to_string(q.size()) + " values, the robot " +
                                std::to_string(scene().robot.dof()));
  sampleUniform(downstreamActive_, q, rng);
  switch (activeSampling_) {
    case ActiveSampling::None: break;
    case ActiveSampling::PlanarBase:
      if (!samplePlanarBase(toolTarget, q, rng)) return false;
      break;
    case ActiveSampling::Rejection:
      if (!sampleRejection(toolTarget, q, rng)) return false;
      break;
  }
  // The reach table must contain the target for the chosen active joints in every case.
  forwardKinematics(scene().robot, scene().robotBase, q, kin_);
  return reach_.contains(reach_.axis(scene().robot, kin_), toolTarget.translation());
}

bool ClosedChainSampler::accept(CgcpConfig& c, CollisionContext& ctx) {
  const Scene& s = scene();
  if (!s.robot.withinBounds(c.q, 1e-9)) return false;
  if (cgcpResidual(s, c, kin_) > kClosureTolerance) return false;
  if (!ctx.valid(c.q, graspedState(s, c))) {
    ++counters_.colliding;
    return false;
  }
  return true;
}

std::vector<CgcpConfig> ClosedChainSampler::sample(CollisionContext& ctx, std::mt19937_64& rng) {
  const Scene& s = scene();
  std::uniform_int_distribution<int> gi(0, static_cast<int>(s.grasps.size()) - 1);
  std::uniform_int_distribution<int> pj(0, static_cast<int>(s.placements.size()) - 1);
  const int i = gi(rng);
  const int j = pj(rng);
  return sampleFor(i, j, ctx, rng);
}

std::vector<CgcpConfig> ClosedChainSampler::sampleFor(int grasp, int placement, CollisionContext& ctx,
                                                      std::mt19937_64& rng) {
  const Scene& s = scene();
  if (grasp < 0 || grasp >= static_cast<int>(s.grasps.size()) || placement < 0 ||
      placement >= static_cast<int>(s.placements.size()))
    throw std::invalid_argument("sampleFor: grasp " + std::to_string(grasp) + " or placement " +
                                std::to_string(placement) + " out of range");
  const VectorX qGrasp = uniformParams(s.grasps[static_cast<std::size_t>(grasp)].chain, rng);
  const VectorX qPlace = uniformParams(s.placements[static_cast<std::size_t>(placement)].chain, rng);
  return close(grasp, qGrasp, placement, qPlace, ctx, rng);
}

std::vector<CgcpConfig> ClosedChainSampler::close(int grasp, const VectorX& qGrasp, int placement,
                                                  const VectorX& qPlace, CollisionContext& ctx,
                                                  std::mt19937_64& rng) {
  const Scene& s = scene();
  ++counters_.draws;
  CgcpConfig c;
  c.grasp = grasp;
  c.qGrasp = qGrasp;
  c.placement = placement;
  c.qPlace = qPlace;
  const Pose target = cgcpToolTarget(s, c);  // checks indices and sizes
  std::vector<CgcpConfig> out;
  VectorX q = reference_;
  if (!sampleActive(target, q, rng)) {
    ++(activeSampling_ == ActiveSampling::None ? counters_.unreachable : counters_.activeRejected);
    return out;
  }
  // The first IK try starts from a random passive configuration, the restarts from others (the
  // closed form takes each angle at its turn nearest that configuration).
  sampleUniform(s.passiveVariables, q, rng);
  const std::vector<VectorX> solutions = passiveBranches(target, q, rng);
  if (solutions.empty()) {
    ++counters_.ikFailed;
    return out;
  }
  counters_.ikSolutions += solutions.size();
  for (const VectorX& sol : solutions) {
    c.q = sol;
    if (!accept(c, ctx)) continue;
    bool distinct = true;
    for (const CgcpConfig& o : out)
      if (s.robot.distance(o.q, c.q) < kDistinctBranches) distinct = false;
    if (distinct) out.push_back(c);
  }
  counters_.accepted += out.size();
  return out;
}

std::vector<VectorX> ClosedChainSampler::passiveBranches(const Pose& target, const VectorX& q, std::mt19937_64& rng) {
  const Scene& s = scene();
  const IkRequest request = passiveRequest(target);
  if (!armIk_) return solveIk(s.robot, s.robotBase, request, q, kin_, rng).solutions;
  std::array<UrArmIk::Solution, 8> all;
  const int n = armIk_->solve(passiveArmFrame0(s, *armIk_, q, kin_), s.tool, target, q[s.passiveVariables.back()], all);
  // Up to ik_branches of the (up to eight) branches, found as restarts would find them: the one
  // nearest q, then the one nearest each random configuration drawn for a restart.
  std::vector<VectorX> out;
  std::array<bool, 8> taken{};
  VectorX start = q;
  for (int attempt = 0; attempt <= request.restarts && static_cast<int>(out.size()) < request.maxSolutions; ++attempt) {
    if (attempt > 0) sampleUniform(s.passiveVariables, start, rng);
    int best = -1;
    double bestD2 = std::numeric_limits<double>::infinity();
    UrArmIk::Solution chosen{};
    for (int k = 0; k < n; ++k) {
      if (taken[static_cast<std::size_t>(k)]) continue;
      UrArmIk::Solution v = all[static_cast<std::size_t>(k)];
      const double d2 = armIk_->placeNear(s.robot, start, v);
      if (d2 < bestD2) {
        bestD2 = d2;
        best = k;
        chosen = v;
      }
    }
    if (best < 0) break;  // every branch taken, or outside the joint limits
    taken[static_cast<std::size_t>(best)] = true;
    VectorX x = q;
    armIk_->assign(s.robot, chosen, x);
    const bool distinct = std::none_of(out.begin(), out.end(), [&](const VectorX& o) {
      return s.robot.distance(o, x) < request.distinctThreshold;
    });
    if (distinct) out.push_back(std::move(x));
  }
  return out;
}

std::optional<CgcpConfig> ClosedChainSampler::closeNear(int grasp, const VectorX& qGrasp, int placement,
                                                        const VectorX& qPlace, const VectorX& qSeed,
                                                        CollisionContext& ctx) {
  const Scene& s = scene();
  if (qSeed.size() != s.robot.dof())
    throw std::invalid_argument("closeNear: the seed has " + std::to_string(qSeed.size()) + " values, the robot " +
                                std::to_string(s.robot.dof()));
  CgcpConfig c;
  c.grasp = grasp;
  c.qGrasp = qGrasp;
  c.placement = placement;
  c.qPlace = qPlace;
  c.q = qSeed;
  const Pose target = cgcpToolTarget(s, c);
  if (armIk_ ? !closeNearest(s, *armIk_, target, c.q, kin_)
             : !solveIkLocal(s.robot, s.robotBase, passiveRequest(target), c.q, kin_))
    return std::nullopt;
  if (!accept(c, ctx)) return std::nullopt;
  return c;
}

}  // namespace regrasp
