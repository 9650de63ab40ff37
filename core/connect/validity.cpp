#include "regrasp/connect/validity.h"

#include <sstream>

namespace regrasp {

StateValidity fullStateValidity(CollisionContext& ctx, const ObjectState& object) {
  return [&ctx, object](const VectorX& q) { return ctx.valid(q, object); };
}

EdgeValidity fullEdgeValidity(CollisionContext& ctx, const MotionMetric& metric, const ObjectState& object,
                              double step) {
  SegmentCheck check;
  check.step = step;
  check.scope = CheckScope::Full;
  return [&ctx, &metric, object, check](const VectorX& a, const VectorX& b) {
    return segmentValid(ctx, metric, a, b, object, check);
  };
}

int segmentSteps(const MotionMetric& metric, const VectorX& a, const VectorX& b, const ObjectState& object,
                 double step) {
  return metric.steps(a, b, step, object);
}

bool pathValid(CollisionContext& ctx, const MotionMetric& metric, const std::vector<VectorX>& path,
               const ObjectState& object, double step, std::string* reason) {
  auto fail = [&](const std::string& why) {
    if (reason) *reason = why;
    return false;
  };
  if (path.empty()) return fail("empty path");
  const RobotModel& model = ctx.scene().robot;
  SegmentCheck check;
  check.step = step;
  check.scope = CheckScope::Full;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!model.withinBounds(path[i], 1e-9)) return fail("waypoint " + std::to_string(i) + " outside the joint bounds");
    if (!ctx.valid(path[i], object))
      return fail("waypoint " + std::to_string(i) + " in collision (" + ctx.lastCollision() + ")");
    if (i > 0 && !segmentValid(ctx, metric, path[i - 1], path[i], object, check))
      return fail("segment " + std::to_string(i - 1) + "-" + std::to_string(i) + " in collision (" +
                  ctx.lastCollision() + ")");
  }
  return true;
}

}  // namespace regrasp
