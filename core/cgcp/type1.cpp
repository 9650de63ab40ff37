#include "regrasp/cgcp/type1.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace regrasp {

const char* toString(Type1Outcome outcome) {
  switch (outcome) {
    case Type1Outcome::Connected: return "connected";
    case Type1Outcome::IkFailure: return "ik_failure";
    case Type1Outcome::BranchJump: return "branch_jump";
    case Type1Outcome::EndMismatch: return "end_mismatch";
    case Type1Outcome::Collision: return "collision";
    case Type1Outcome::WrongPair: return "wrong_pair";
  }
  return "unknown";
}

namespace {

/// Interior indices 1..n-1 in bisection (van der Corput) order: the midpoint first, then the
/// quarter points, ... so a colliding stretch is usually found after few checks.
std::vector<int> bisectionOrder(int n) {
  std::vector<int> order;
  if (n < 2) return order;
  std::vector<std::pair<int, int>> queue{{0, n}};
  order.reserve(static_cast<std::size_t>(n - 1));
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const auto [lo, hi] = queue[k];
    if (hi - lo < 2) continue;
    const int mid = lo + (hi - lo) / 2;
    order.push_back(mid);
    queue.emplace_back(lo, mid);
    queue.emplace_back(mid, hi);
  }
  return order;
}

}  // namespace

Type1LocalPlanner::Type1LocalPlanner(const CollisionWorld& world, const PlannerSettings& settings)
    : world_(world), settings_(settings), metric_(world.scene()), kin_(world.scene().robot),
      passive_(static_cast<std::size_t>(world.scene().robot.dof()), false) {
  if (!(settings.stepSize > 0.0) || !(settings.maxJointStep > 0.0))
    throw std::invalid_argument("Type1 local planner: step_size and max_joint_step must be positive");
  for (int v : world.scene().passiveVariables) passive_[static_cast<std::size_t>(v)] = true;
  armIk_ = passiveArmIk(world.scene(), settings);
  // A planar base right upstream of the passive sub-chain is interpolated about the target.
  planar_ = findPlanarBase(world.scene(), kin_);
}

Eigen::Vector2d Type1LocalPlanner::shoulderInPlane(const VectorX& q) const {
  const int x = planar_->x;
  return Eigen::Vector2d(q[x], q[x + 1]) + Eigen::Rotation2Dd(q[x + 2]) * planar_->shoulder.head<2>();
}

void Type1LocalPlanner::placePlanarBase(const CgcpConfig& a, const CgcpConfig& b, double t, CgcpConfig& out) const {
  const Scene& s = world_.scene();
  const Pose toPlane = planar_->plane.inverse();
  const auto target = [&](const CgcpConfig& c) -> Eigen::Vector2d {
    return (toPlane * cgcpToolTarget(s, c).translation()).head<2>();
  };
  const Eigen::Vector2d da = shoulderInPlane(a.q) - target(a), db = shoulderInPlane(b.q) - target(b);
  const double ra = da.norm(), rb = db.norm();
  const double pa = std::atan2(da.y(), da.x()), pb = std::atan2(db.y(), db.x());
  const double r = ra + t * (rb - ra);
  const double phi = pa + t * wrapAngle(pb - pa);
  // out's yaw is already interpolated (shortest angle); the base position puts the shoulder
  // at (r, phi) about out's target.
  const Eigen::Vector2d shoulder = target(out) + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const int x = planar_->x;
  const Eigen::Vector2d xy = shoulder - Eigen::Rotation2Dd(out.q[x + 2]) * planar_->shoulder.head<2>();
  // The path is no longer straight, so it may leave the base's box: clamp (continuously).
  for (int k = 0; k < 2; ++k) {
    const Variable& v = s.robot.variables()[static_cast<std::size_t>(x + k)];
    out.q[x + k] = std::min(v.upper, std::max(v.lower, xy[k]));
  }
}

bool Type1LocalPlanner::interpolate(const CgcpConfig& a, const CgcpConfig& b, double t, const VectorX& seed,
                                    CgcpConfig& out) {
  const Scene& s = world_.scene();
  out.grasp = a.grasp;
  out.placement = a.placement;
  out.qGrasp = s.grasps[static_cast<std::size_t>(a.grasp)].chain.interpolate(a.qGrasp, b.qGrasp, t);
  out.qPlace = s.placements[static_cast<std::size_t>(a.placement)].chain.interpolate(a.qPlace, b.qPlace, t);
  // Active joints along the straight line; passive joints start where the previous step ended.
  out.q = s.robot.interpolate(a.q, b.q, t);
  if (planar_) placePlanarBase(a, b, t, out);
  for (int v : s.passiveVariables) out.q[v] = seed[v];
  // The continuation's corrector: the closed-form solution nearest the predicted passive joints
  // (the branch the path is on), or local IK from them.
  if (armIk_) return closeNearest(s, *armIk_, cgcpToolTarget(s, out), out.q, kin_);
  IkRequest r;
  r.link = s.endEffector;
  r.tip = s.tool;
  r.target = cgcpToolTarget(s, out);
  r.variables = s.passiveVariables;
  r.maxIterations = 50;
  r.tolerance = 1e-9;
  return solveIkLocal(s.robot, s.robotBase, r, out.q, kin_);
}

Type1Outcome Type1LocalPlanner::advance(const CgcpConfig& a, const CgcpConfig& b, double t0, double t1, double step,
                                        int depth, std::vector<CgcpConfig>& states) {
  const RobotModel& model = world_.scene().robot;
  const CgcpConfig& prev = states.back();
  // Secant predictor: the passive joints keep their last velocity, so the corrector (local IK)
  // starts closer to the solution and converges in fewer iterations.
  VectorX seed = prev.q;
  if (states.size() >= 2 && lastDt_ > 0.0) {
    const VectorX velocity = model.difference(states[states.size() - 2].q, prev.q) / lastDt_;
    for (int v : world_.scene().passiveVariables) seed[v] += (t1 - t0) * velocity[v];
  }
  CgcpConfig next;
  Type1Outcome failure = Type1Outcome::Connected;
  if (!interpolate(a, b, t1, seed, next)) {
    failure = Type1Outcome::IkFailure;
  } else {
    const VectorX dq = model.difference(prev.q, next.q);
    double jump = 0.0;
    for (int v = 0; v < model.dof(); ++v)
      if (passive_[static_cast<std::size_t>(v)]) jump = std::max(jump, std::abs(dq[v]));
    if (jump > settings_.maxJointStep || metric_.displacementBound(prev.q, next.q, true) > step)
      failure = Type1Outcome::BranchJump;
  }
  if (failure == Type1Outcome::Connected) {
    states.push_back(std::move(next));
    lastDt_ = t1 - t0;
    return Type1Outcome::Connected;
  }
  // A smaller step may keep the continuation on its branch; a true jump or loss of closure
  // persists down to the refinement limit.
  if (depth >= kMaxRefinement) return failure;
  const double tm = 0.5 * (t0 + t1);
  const Type1Outcome first = advance(a, b, t0, tm, step, depth + 1, states);
  if (first != Type1Outcome::Connected) return first;
  return advance(a, b, tm, t1, step, depth + 1, states);
}

Type1Outcome Type1LocalPlanner::follow(const CgcpConfig& a, const CgcpConfig& b, int n, double step,
                                       std::vector<CgcpConfig>& states) {
  states.clear();
  states.push_back(a);
  lastDt_ = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Type1Outcome o = advance(a, b, double(k - 1) / n, double(k) / n, step, 0, states);
    if (o != Type1Outcome::Connected) return o;
  }
  // The continuation ends at b's parameters and active joints; it must be b's branch too.
  if (world_.scene().robot.distance(states.back().q, b.q) > kEndTolerance) return Type1Outcome::EndMismatch;
  states.back() = b;
  return Type1Outcome::Connected;
}

Type1Outcome Type1LocalPlanner::trace(const CgcpConfig& a, const CgcpConfig& b, std::vector<CgcpConfig>& states) {
  const Scene& s = world_.scene();
  states.clear();
  if (a.grasp != b.grasp || a.placement != b.placement) return Type1Outcome::WrongPair;
  const double objectMove =
      poseDisplacement(cgcpObjectPose(s, a), cgcpObjectPose(s, b), s.object.radius());
  const double span = std::max(metric_.displacementBound(a.q, b.q, true), objectMove);
  const int n = std::max(1, static_cast<int>(std::ceil(span / settings_.stepSize)));
  // Most pairs fail on a joint limit or end on another branch: a coarse pass finds that for
  // an eighth of the IK solves; only what survives it is followed at the checking resolution.
  if (n > kCoarseFactor) {
    const Type1Outcome coarse =
        follow(a, b, (n + kCoarseFactor - 1) / kCoarseFactor, kCoarseFactor * settings_.stepSize, states);
    if (coarse != Type1Outcome::Connected) return coarse;
  }
  return follow(a, b, n, settings_.stepSize, states);
}

bool Type1LocalPlanner::connect(const CgcpConfig& a, const CgcpConfig& b, CollisionContext& ctx,
                                std::vector<CgcpConfig>* path) {
  ++pathsTested_;
  if (a.grasp != b.grasp || a.placement != b.placement)
    throw std::invalid_argument("Type1 connect: configurations of different (grasp, placement) classes");
  std::vector<CgcpConfig> local;
  std::vector<CgcpConfig>& states = path ? *path : local;
  lastOutcome_ = trace(a, b, states);
  if (lastOutcome_ == Type1Outcome::Connected) {
    const Scene& s = world_.scene();
    for (int k : bisectionOrder(static_cast<int>(states.size()) - 1)) {
      const CgcpConfig& c = states[static_cast<std::size_t>(k)];
      if (!ctx.valid(c.q, graspedState(s, c))) {
        lastOutcome_ = Type1Outcome::Collision;
        break;
      }
    }
  }
  ++outcomes_[static_cast<std::size_t>(lastOutcome_)];
  if (lastOutcome_ != Type1Outcome::Connected) {
    if (path) path->clear();
    return false;
  }
  return true;
}

}  // namespace regrasp
