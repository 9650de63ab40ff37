#pragma once
// Validity predicates of transit and transfer motions at the validator's resolution.
#include <vector>

#include "regrasp/connect/rrt_connect.h"
#include "regrasp/motion.h"

namespace regrasp {

/// Full validity of a state with the object where `object` says (one check).
StateValidity fullStateValidity(CollisionContext& ctx, const ObjectState& object);
/// segmentValid with CheckScope::Full at `step` metres (end states not re-checked).
EdgeValidity fullEdgeValidity(CollisionContext& ctx, const MotionMetric& metric,
                              const ObjectState& object, double step);

/// The independent re-check: every waypoint valid and every segment valid (Full scope) at
/// `step`. On failure `reason` (when given) names the first bad waypoint or segment.
bool pathValid(CollisionContext& ctx, const MotionMetric& metric, const std::vector<VectorX>& path,
               const ObjectState& object, double step, std::string* reason = nullptr);

/// Sub-steps segmentValid uses for a -> b with this object state (carrying when Grasped).
int segmentSteps(const MotionMetric& metric, const VectorX& a, const VectorX& b,
                 const ObjectState& object, double step);

}  // namespace regrasp
