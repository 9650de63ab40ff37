#include "regrasp/domains.h"

namespace regrasp {

Pose VirtualChain::transform(const VectorX& params) const {
  Pose t = origin;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const VirtualJoint& j = joints[i];
    const double v = params[static_cast<Eigen::Index>(i)];
    Pose m = Pose::Identity();
    if (j.type == VirtualJoint::Type::Translation)
      m.translation() = v * j.axis;
    else
      m.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
    t = t * m;
  }
  return t * frame;
}

bool VirtualChain::contains(const VectorX& params, double tolerance) const {
  if (params.size() != dimension() || !params.allFinite()) return false;
  for (int i = 0; i < dimension(); ++i)
    if (params[i] < joints[i].lower - tolerance || params[i] > joints[i].upper + tolerance) return false;
  return true;
}

VectorX VirtualChain::lower() const {
  VectorX v(dimension());
  for (int i = 0; i < dimension(); ++i) v[i] = joints[i].lower;
  return v;
}

VectorX VirtualChain::upper() const {
  VectorX v(dimension());
  for (int i = 0; i < dimension(); ++i) v[i] = joints[i].upper;
  return v;
}

VectorX VirtualChain::clamp(const VectorX& params) const { return params.cwiseMax(lower()).cwiseMin(upper()); }

VectorX VirtualChain::interpolate(const VectorX& a, const VectorX& b, double t) const { return a + t * (b - a); }

Pose PlacementDomain::objectPose(const VectorX& params) const {
  Pose lift = Pose::Identity();
  lift.translation().z() = clearance;
  return surface * lift * chain.transform(params);
}

}  // namespace regrasp
