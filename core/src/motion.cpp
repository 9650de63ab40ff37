#include "regrasp/motion.h"

#include <cmath>
#include <algorithm>
#include <tuple>

namespace regrasp {

namespace {

// Largest distance from a link frame to any point of its collision geometry and of the shapes
// the scene adds to it (a gripper the URDF lacks).
double linkReach(const Scene& s, int link) {
  auto reach = [](const Geometry& g) { return farthestCorner(g.origin, g.shape.localBounds()); };
  double r = 0.0;
  for (const auto& g : s.robot.links()[link].collision) r = std::max(r, reach(g));
  for (const auto& lg : s.linkGeometries)
    if (lg.link == link) r = std::max(r, reach(lg.geometry));
  return r;
}

// Largest distance between the tool frame and any object point over the grasp domains, sampled
// on a 3^d grid of each domain's parameter box.
double carriedReach(const Scene& s) {
  const double objectRadius = s.object.radius();
  double best = 0.0;
  for (const auto& g : s.grasps) {
    const int d = g.chain.dimension();
    int count = 1;
    for (int i = 0; i < d; ++i) count *= 3;
    for (int k = 0; k < count; ++k) {
      VectorX p(d);
      int code = k;
      for (int i = 0; i < d; ++i, code /= 3) {
        const auto& j = g.chain.joints[i];
        p[i] = j.lower + 0.5 * (code % 3) * (j.upper - j.lower);
      }
      best = std::max(best, g.eeInObject(p).translation().norm() + objectRadius);
    }
  }
  return s.tool.translation().norm() + best;
}

}  // namespace

MotionMetric::MotionMetric(const Scene& scene) : model_(scene.robot) {
  const RobotModel& m = scene.robot;
  const auto& joints = m.joints();
  const auto& links = m.links();
  const double carried = carriedReach(scene);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> linkR(links.size()), jointR(joints.size(), 0.0);
    for (std::size_t l = 0; l < links.size(); ++l) {
      linkR[l] = linkReach(scene, static_cast<int>(l));
      if (pass == 1 && static_cast<int>(l) == scene.endEffector) linkR[l] = std::max(linkR[l], carried);
    }
    // Joints are stored parents-first: a reverse sweep sees children before parents.
    std::vector<double> subtree(linkR);
    for (int ji = static_cast<int>(joints.size()) - 1; ji >= 0; --ji) {
      const Joint& j = joints[ji];
      jointR[ji] = subtree[j.childLink];
      subtree[j.parentLink] = std::max(subtree[j.parentLink], j.origin.translation().norm() + jointR[ji]);
    }
    VectorX arms = VectorX::Zero(m.dof());
    for (std::size_t ji = 0; ji < joints.size(); ++ji) {
      const Joint& j = joints[ji];
      auto [var, scale] = m.drivingVariable(static_cast<int>(ji));
      if (j.mimicJoint >= 0 && var < 0) continue;
      scale = std::abs(scale);
      switch (j.type) {
        case JointType::Fixed: break;
        case JointType::Revolute:
        case JointType::Continuous: arms[var] += scale * jointR[ji]; break;
        case JointType::Prismatic: arms[var] += scale; break;
        case JointType::Planar:
          arms[var] += 1.0;
          arms[var + 1] += 1.0;
          arms[var + 2] += jointR[ji];
          break;
        case JointType::Floating:
          for (int k = 0; k < 3; ++k) arms[var + k] += 1.0;
          for (int k = 3; k < 6; ++k) arms[var + k] += jointR[ji];
          break;
      }
    }
    (pass == 0 ? arms_ : armsCarrying_) = arms;
    if (pass == 1) continue;
    // The end effector's ancestors, lowest first, as the sweep above would meet a reach added
    // at the end effector: a parent's subtree reach is its joint's origin plus the child's.
    for (int link = scene.endEffector; link >= 0;) {
      const int ji = links[link].parentJoint;
      if (ji < 0) break;
      const Joint& j = joints[ji];
      CarryJoint c;
      c.reach = jointR[ji];
      c.origin = j.origin.translation().norm();
      auto [var, scale] = m.drivingVariable(ji);
      if (!(j.mimicJoint >= 0 && var < 0)) {
        switch (j.type) {
          case JointType::Revolute:
          case JointType::Continuous: c.weights.emplace_back(var, std::abs(scale)); break;
          case JointType::Planar: c.weights.emplace_back(var + 2, 1.0); break;
          case JointType::Floating:
            for (int k = 3; k < 6; ++k) c.weights.emplace_back(var + k, 1.0);
            break;
          default: break;
        }
      }
      carryChain_.push_back(std::move(c));
      link = j.parentLink;
    }
  }
  tool_ = scene.tool;
  objectRadius_ = scene.object.radius();
}

VectorX MotionMetric::leverArms(const ObjectState& object) const {
  if (object.kind != ObjectState::Kind::Grasped) return arms_;
  VectorX arms = arms_;
  double reach = (tool_ * object.pose).translation().norm() + objectRadius_;
  for (const CarryJoint& c : carryChain_) {
    if (reach > c.reach)
      for (const auto& [var, weight] : c.weights) arms[var] += weight * (reach - c.reach);
    reach = c.origin + reach;
  }
  return arms;
}

double MotionMetric::displacementBound(const VectorX& a, const VectorX& b, const VectorX& arms) const {
  return model_.difference(a, b).cwiseAbs().dot(arms);
}

double MotionMetric::displacementBound(const VectorX& a, const VectorX& b, bool carrying) const {
  return displacementBound(a, b, carrying ? armsCarrying_ : arms_);
}

int MotionMetric::steps(const VectorX& a, const VectorX& b, double step, const VectorX& arms) const {
  const double d = displacementBound(a, b, arms);
  return std::max(1, static_cast<int>(std::ceil(d / step)));
}

int MotionMetric::steps(const VectorX& a, const VectorX& b, double step, bool carrying) const {
  return steps(a, b, step, carrying ? armsCarrying_ : arms_);
}

int MotionMetric::steps(const VectorX& a, const VectorX& b, double step, const ObjectState& object) const {
  if (object.kind != ObjectState::Kind::Grasped) return steps(a, b, step, arms_);  // no copy of the arms
  return steps(a, b, step, leverArms(object));
}

bool stateValid(CollisionContext& ctx, const VectorX& q, const ObjectState& object, CheckScope scope) {
  switch (scope) {
    case CheckScope::Full: return ctx.valid(q, object);
    case CheckScope::RobotOnly: return ctx.robotValid(q);
    case CheckScope::ObjectOnly: return ctx.objectValid(q, object);
  }
  return false;
}

BisectionWalk::BisectionWalk(const RobotModel& model, const VectorX& a, const VectorX& b, int n) {
  reset(model, a, b, n);
}

void BisectionWalk::reset(const RobotModel& model, const VectorX& a, const VectorX& b, int n) {
  model_ = &model;
  a_ = a;
  b_ = b;
  n_ = std::max(1, n);
  unknown_ = n_ - 1;
  last_ = -1;
  state_.assign(static_cast<std::size_t>(n_) + 1, kUnknown);
  // A walk holds a few intervals per check made, whatever its length.
  intervals_.assign(1, Interval{0, n_});
  head_ = 0;
  step_ = model.difference(a, b) / static_cast<double>(n_);
}

VectorX BisectionWalk::state(int index) const {
  return model_->interpolate(a_, b_, static_cast<double>(index) / n_);
}

bool BisectionWalk::checkNext(CollisionContext& ctx, const ObjectState& object, CheckScope scope, bool& free) {
  auto known = [&](int j) { return state_[static_cast<std::size_t>(j)] != kUnknown; };
  while (head_ < intervals_.size()) {
    const Interval interval = intervals_[head_++];
    int lo = interval.lo, hi = interval.hi;
    // Another interval's certificate may have reached into this one: only its unknown middle
    // is left, and checking the middle of that (not of the index range) wastes less of the
    // next certificate on states already known.
    while (hi - lo >= 2 && known(lo + 1)) ++lo;
    while (hi - lo >= 2 && known(hi - 1)) --hi;
    if (hi - lo < 2) continue;
    int mid = (lo + hi) / 2;
    // When a certificate like its neighbour's could not cover the interval from its middle but
    // two could, the check goes that far in from the neighbour: one piece is left, not two, and
    // one check covers it (along a motion in the open certificates reach about as far all along).
    const int r = interval.reach;
    if (r > 0 && hi - lo - 1 > 2 * r + 1 && hi - lo - 1 <= 4 * r + 2) mid = interval.nearHi ? hi - 1 - r : lo + 1 + r;
    if (known(mid)) {  // a certified island inside: split round it
      intervals_.push_back({lo, mid});
      intervals_.push_back({mid, hi});
      continue;
    }
    state_[static_cast<std::size_t>(mid)] = kChecked;
    --unknown_;
    last_ = mid;
    Certificate certificate;
    free = ctx.certifiedValid(state(mid), object, scope, step_, std::min(kCap, std::max(mid - lo, hi - mid)), certificate);
    // What the certificate leaves of (lo, hi) on either side is walked next, coarse to fine with
    // every other interval.
    const int back = free ? reach(certificate.backward) : 0, ahead = free ? reach(certificate.forward) : 0;
    certify(ctx, mid - back, mid + ahead);
    intervals_.push_back({lo, std::max(lo, mid - back), back, true});
    intervals_.push_back({std::min(hi, mid + ahead), hi, ahead, false});
    return true;
  }
  return false;
}

bool BisectionWalk::checkEnd(CollisionContext& ctx, const ObjectState& object, CheckScope scope, bool atB) {
  // Capped at half the motion: the walk's first check, at the middle, covers the rest, and a
  // longer cap makes this check dearer (more pairs to refine) for no fewer checks.
  Certificate certificate;
  if (!ctx.certifiedValid(atB ? b_ : a_, object, scope, step_, std::max(1, n_ / 2), certificate)) return false;
  if (atB)
    certify(ctx, n_ - reach(certificate.backward), n_ - 1);
  else
    certify(ctx, 1, reach(certificate.forward));
  return true;
}

int BisectionWalk::reach(double steps) {
  // A certificate covers the states strictly fewer than `steps` sub-steps away.
  return steps > 0.0 ? std::max(0, static_cast<int>(std::ceil(steps)) - 1) : 0;
}

void BisectionWalk::certify(CollisionContext& ctx, int first, int last) {
  first = std::max(1, first);
  last = std::min(n_ - 1, last);
  // Branch-free, so that it vectorises: a certificate covers up to 64 states.
  int fresh = 0;
  for (char *p = state_.data() + first, *end = state_.data() + last + 1; p < end; ++p) {
    const bool unknown = *p == kUnknown;
    fresh += unknown;
    *p = unknown ? kCertified : *p;
  }
  unknown_ -= fresh;
  ctx.counters.certifiedStates += static_cast<std::uint64_t>(fresh);
}

bool segmentValid(CollisionContext& ctx, const MotionMetric& metric, const VectorX& a, const VectorX& b,
                  const ObjectState& object, const SegmentCheck& check) {
  if (check.checkEnds && (!stateValid(ctx, a, object, check.scope) || !stateValid(ctx, b, object, check.scope)))
    return false;
  const int n = metric.steps(a, b, check.step, check.scope == CheckScope::RobotOnly ? ObjectState::absent() : object);
  BisectionWalk walk(ctx.scene().robot, a, b, n);
  for (bool free = true; walk.checkNext(ctx, object, check.scope, free);)
    if (!free) return false;
  return true;
}

double pathLength(const RobotModel& model, const std::vector<VectorX>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += model.distance(path[i - 1], path[i]);
  return l;
}

}  // namespace regrasp
