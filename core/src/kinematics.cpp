#include "regrasp/kinematics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace regrasp {

KinematicsData::KinematicsData(const RobotModel& model)
    : linkPoses(model.links().size(), Pose::Identity()),
      jointFrames(model.joints().size(), Pose::Identity()),
      jointValues(VectorX::Zero(static_cast<Eigen::Index>(model.joints().size()))) {}

namespace {

double jointValue(const RobotModel& model, const VectorX& q, int ji, int depth = 0) {
  const Joint& j = model.joints()[ji];
  if (j.mimicJoint >= 0) {
    if (depth > 16) throw std::runtime_error("mimic joints form a cycle at '" + j.name + "'");
    return j.mimicMultiplier * jointValue(model, q, j.mimicJoint, depth + 1) + j.mimicOffset;
  }
  return j.variableCount == 1 ? q[j.firstVariable] : 0.0;
}

Pose jointMotion(const Joint& j, const VectorX& q, double value) {
  Pose m = Pose::Identity();
  switch (j.type) {
    case JointType::Fixed: break;
    case JointType::Revolute:
    case JointType::Continuous: m.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix(); break;
    case JointType::Prismatic: m.translation() = value * j.axis; break;
    case JointType::Planar: {
      const int v = j.firstVariable;
      const Mat3& r = j.planeFrame;
      m.translation() = r * Vec3(q[v], q[v + 1], 0.0);
      m.linear() = r * Eigen::AngleAxisd(q[v + 2], Vec3::UnitZ()).toRotationMatrix() * r.transpose();
      break;
    }
    case JointType::Floating: {
      const int v = j.firstVariable;
      m = poseFromXyzRpy(Vec3(q[v], q[v + 1], q[v + 2]), Vec3(q[v + 3], q[v + 4], q[v + 5]));
      break;
    }
  }
  return m;
}

}  // namespace

void forwardKinematics(const RobotModel& model, const Pose& base, const VectorX& q, KinematicsData& data) {
  if (q.size() != model.dof())
    throw std::invalid_argument("forwardKinematics: q has " + std::to_string(q.size()) + " values, the robot " +
                                std::to_string(model.dof()));
  const auto& joints = model.joints();
  data.linkPoses[0] = base;
  for (std::size_t ji = 0; ji < joints.size(); ++ji) {
    const Joint& j = joints[ji];
    const double value = (j.type == JointType::Planar || j.type == JointType::Floating)
                             ? 0.0
                             : jointValue(model, q, static_cast<int>(ji));
    data.jointValues[static_cast<Eigen::Index>(ji)] = value;
    Pose& child = data.linkPoses[j.childLink];
    // A fixed joint's frame is its child's pose, and nothing reads the frames of fixed joints
    // (rates and Jacobians have no column for them): half the mobile arm's joints are fixed.
    if (j.type == JointType::Fixed) {
      composeInto(data.linkPoses[j.parentLink], j.origin, j.originTurns, child);
      continue;
    }
    Pose& frame = data.jointFrames[ji];
    composeInto(data.linkPoses[j.parentLink], j.origin, j.originTurns, frame);
    // FK runs for every collision check: the common joints skip the general pose product.
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        child.translation() = frame.translation();
        const int k = j.principalAxis;
        if (k < 0) {
          child.linear().noalias() = frame.linear() * Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
          break;
        }
        // A rotation about a frame axis mixes only the other two columns.
        const double angle = j.axis[k] > 0.0 ? value : -value;
        const double c = std::cos(angle), sn = std::sin(angle);
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        child.linear().col(k) = frame.linear().col(k);
        child.linear().col(u) = c * frame.linear().col(u) + sn * frame.linear().col(v);
        child.linear().col(v) = c * frame.linear().col(v) - sn * frame.linear().col(u);
        break;
      }
      default: child = frame * jointMotion(j, q, value); break;
    }
  }
}

namespace {

// A floating joint's angular velocity per unit rate of roll, pitch and yaw (R = Rz(yaw) Ry(pitch)
// Rx(roll) relative to the joint frame `r`; `child` is the child link's world rotation).
std::array<Vec3, 3> floatingRateAxes(const Mat3& r, const Mat3& child) {
  const Vec3 rpy = rpyFromRotation(r.transpose() * child);
  const Mat3 rz = Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()).toRotationMatrix();
  const Mat3 ry = Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()).toRotationMatrix();
  return {r * rz * ry * Vec3::UnitX(), r * rz * Vec3::UnitY(), r * Vec3::UnitZ()};
}

}  // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> linkJacobian(const RobotModel& model, const KinematicsData& data, int link,
                                                      const Pose& tip) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  linkJacobian(model, data, link, tip, J);
  return J;
}

void linkJacobian(const RobotModel& model, const KinematicsData& data, int link, const Pose& tip,
                  Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  J.setZero(6, model.dof());
  const Vec3 p = (data.linkPoses[link] * tip).translation();
  const auto& joints = model.joints();
  for (int ji = model.links()[link].parentJoint; ji >= 0; ji = model.links()[joints[ji].parentLink].parentJoint) {
    const Joint& j = joints[ji];
    const Pose& f = data.jointFrames[ji];
    // A mimic joint feeds the column of the variable it follows, scaled by its multiplier.
    const auto [var, scale] = model.drivingVariable(ji);
    if (j.mimicJoint >= 0 && var < 0) continue;
    switch (j.type) {
      case JointType::Fixed: break;
      case JointType::Revolute:
      case JointType::Continuous: {
        const Vec3 w = f.linear() * j.axis;
        J.block<3, 1>(0, var) += scale * w.cross(p - f.translation());
        J.block<3, 1>(3, var) += scale * w;
        break;
      }
      case JointType::Prismatic: J.block<3, 1>(0, var) += scale * (f.linear() * j.axis); break;
      case JointType::Planar: {
        const Mat3 r = f.linear() * j.planeFrame;
        const Vec3 origin = data.linkPoses[j.childLink].translation();
        J.block<3, 1>(0, var) += r.col(0);
        J.block<3, 1>(0, var + 1) += r.col(1);
        J.block<3, 1>(0, var + 2) += r.col(2).cross(p - origin);
        J.block<3, 1>(3, var + 2) += r.col(2);
        break;
      }
      case JointType::Floating: {
        const Mat3 r = f.linear();
        const Pose& child = data.linkPoses[j.childLink];
        const Vec3 origin = child.translation();
        for (int k = 0; k < 3; ++k) J.block<3, 1>(0, var + k) += r.col(k);
        const std::array<Vec3, 3> w = floatingRateAxes(r, child.linear());
        for (int k = 0; k < 3; ++k) {
          J.block<3, 1>(0, var + 3 + k) += w[k].cross(p - origin);
          J.block<3, 1>(3, var + 3 + k) += w[k];
        }
        break;
      }
    }
  }
}

void linkVelocities(const RobotModel& model, const KinematicsData& data, const VectorX& dq, std::vector<Vec3>& angular,
                    std::vector<Vec3>& linear, std::vector<Vec3>* jointTurns) {
  const auto& joints = model.joints();
  // Every link but the root (link 0, which stands still) is written by its parent joint before
  // any child reads it: only the root needs zeros (the assign was 1.7 % of a Cage query).
  angular.resize(model.links().size());
  linear.resize(model.links().size());
  angular[0].setZero();
  linear[0].setZero();
  if (jointTurns) jointTurns->assign(joints.size(), Vec3::Zero());
  for (std::size_t ji = 0; ji < joints.size(); ++ji) {  // parents before children, as in FK
    const Joint& j = joints[ji];
    const Vec3 origin = data.linkPoses[j.childLink].translation();
    Vec3 w = angular[j.parentLink];
    Vec3 v = linear[j.parentLink] + w.cross(origin - data.linkPoses[j.parentLink].translation());
    const auto [var, scale] = model.drivingVariable(static_cast<int>(ji));
    const Pose& f = data.jointFrames[ji];
    if (var >= 0) {
      switch (j.type) {
        case JointType::Fixed: break;
        case JointType::Revolute:
        case JointType::Continuous: {
          const Vec3 axis = scale * dq[var] * (f.linear() * j.axis);
          w += axis;
          v += axis.cross(origin - f.translation());
          if (jointTurns) (*jointTurns)[ji] = axis;
          break;
        }
        case JointType::Prismatic: v += scale * dq[var] * (f.linear() * j.axis); break;
        case JointType::Planar: {
          const Mat3 r = f.linear() * j.planeFrame;
          v += dq[var] * r.col(0) + dq[var + 1] * r.col(1);  // the turn is about the child's origin
          w += dq[var + 2] * r.col(2);
          if (jointTurns) (*jointTurns)[ji] = dq[var + 2] * r.col(2);
          break;
        }
        case JointType::Floating: {
          const Mat3 r = f.linear();
          const Pose& child = data.linkPoses[j.childLink];
          for (int k = 0; k < 3; ++k) v += dq[var + k] * r.col(k);
          const std::array<Vec3, 3> axes = floatingRateAxes(r, child.linear());
          for (int k = 0; k < 3; ++k) w += dq[var + 3 + k] * axes[k];
          break;
        }
      }
    }
    angular[j.childLink] = w;
    linear[j.childLink] = v;
  }
}

bool linkAccelerations(const RobotModel& model, const KinematicsData& data, const VectorX& dq,
                       const std::vector<Vec3>& angular, std::vector<Vec3>& angularAcc, std::vector<Vec3>& linearAcc) {
  if (model.hasFloatingJoint()) return false;
  const auto& joints = model.joints();
  angularAcc.resize(model.links().size());  // as in linkVelocities: only the root needs zeros
  linearAcc.resize(model.links().size());
  angularAcc[0].setZero();
  linearAcc[0].setZero();
  for (std::size_t ji = 0; ji < joints.size(); ++ji) {  // parents before children, as in FK
    const Joint& j = joints[ji];
    // The child's origin is carried by the parent's rotation; a joint's axis and translation
    // directions are fixed in the parent, so they turn at the parent's rate.
    const Vec3 r = data.linkPoses[j.childLink].translation() - data.linkPoses[j.parentLink].translation();
    const Vec3& w = angular[j.parentLink];
    Vec3 alpha = angularAcc[j.parentLink];
    Vec3 a = linearAcc[j.parentLink] + alpha.cross(r) + w.cross(w.cross(r));
    const auto [var, scale] = model.drivingVariable(static_cast<int>(ji));
    const Pose& f = data.jointFrames[ji];
    if (var >= 0) {
      switch (j.type) {
        case JointType::Fixed:
        case JointType::Floating: break;
        case JointType::Revolute:
        case JointType::Continuous:  // its axis passes through the child's origin
          alpha += w.cross(scale * dq[var] * (f.linear() * j.axis));
          break;
        case JointType::Prismatic: a += 2.0 * w.cross(scale * dq[var] * (f.linear() * j.axis)); break;
        case JointType::Planar: {  // translation in the plane, then the turn about the child's origin
          const Mat3 p = f.linear() * j.planeFrame;
          a += 2.0 * w.cross(dq[var] * p.col(0) + dq[var + 1] * p.col(1));
          alpha += w.cross(dq[var + 2] * p.col(2));
          break;
        }
      }
    }
    angularAcc[j.childLink] = alpha;
    linearAcc[j.childLink] = a;
  }
  return true;
}

RelativeAcceleration::RelativeAcceleration(const KinematicsData& data, const std::vector<Vec3>& angular,
                                           const std::vector<Vec3>& linear, const std::vector<Vec3>& angularAcc,
                                           const std::vector<Vec3>& linearAcc, int moving, int anchor)
    : omegaMoving_(angular[moving]), omegaAnchor_(angular[anchor]),
      alpha_(angularAcc[moving] - angularAcc[anchor]), delta_(angular[moving] - angular[anchor]) {
  // a_rel = a_p - a_A - alpha_A x d - w_A x (w_A x d) - 2 w_A x v_rel, d = p - o_A.
  const Vec3 d = data.linkPoses[moving].translation() - data.linkPoses[anchor].translation();
  const Vec3& wA = omegaAnchor_;
  const Vec3 velocity = linear[moving] - linear[anchor] - wA.cross(d);
  origin_ = linearAcc[moving] - linearAcc[anchor] - angularAcc[anchor].cross(d) - wA.cross(wA.cross(d)) -
            2.0 * wA.cross(velocity);
}

Vec3 RelativeAcceleration::at(const Vec3& r) const {
  const Vec3 &wM = omegaMoving_, &wA = omegaAnchor_;
  return origin_ + alpha_.cross(r) + wM.cross(wM.cross(r)) - wA.cross(wA.cross(r)) - 2.0 * wA.cross(delta_.cross(r));
}

Vec3 RelativeAcceleration::gradient(const Vec3& n) const {
  const Vec3 &wM = omegaMoving_, &wA = omegaAnchor_;
  return n.cross(alpha_) + n.dot(wM) * wM - wM.squaredNorm() * n - n.dot(wA) * wA + wA.squaredNorm() * n -
         2.0 * n.cross(wA).cross(delta_);
}

namespace {

const std::vector<int>& solvedVariables(const RobotModel& model, const IkRequest& r) {
  return r.variables.empty() ? model.chainVariables(r.link) : r.variables;
}

}  // namespace

bool solveIkLocal(const RobotModel& model, const Pose& base, const IkRequest& request, VectorX& q, KinematicsData& data,
                  double* residual, bool kinematicsAtQ) {
  const std::vector<int>& vars = solvedVariables(model, request);
  const int n = static_cast<int>(vars.size());
  if (!kinematicsAtQ) forwardKinematics(model, base, q, data);
  Eigen::Matrix<double, 6, 1> e = poseError(data.linkPoses[request.link] * request.tip, request.target);
  double err = e.norm();
  double lambda = 1e-3;
  // Buffers reused by every iteration: local solves run for every escape and continuation.
  Eigen::Matrix<double, 6, Eigen::Dynamic> J, Js(6, n);
  VectorX trial = q, dq(n);
  bool atQ = true;  // data holds q's kinematics (not a rejected trial's)
  for (int it = 0; it < request.maxIterations && err > request.tolerance; ++it) {
    linkJacobian(model, data, request.link, request.tip, J);
    for (int k = 0; k < n; ++k) Js.col(k) = J.col(vars[k]);
    const Eigen::Matrix<double, 6, 6> JJt = Js * Js.transpose();
    bool improved = false;
    // Levenberg-Marquardt: grow the damping until the step reduces the error.
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      const Eigen::Matrix<double, 6, 6> A = JJt + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
      dq.noalias() = Js.transpose() * A.ldlt().solve(e);
      const double norm = dq.norm();
      if (norm > 0.5) dq *= 0.5 / norm;  // trust region: large steps jump between IK branches
      trial = q;
      for (int k = 0; k < n; ++k) trial[vars[k]] += dq[k];
      model.enforceBounds(trial);
      forwardKinematics(model, base, trial, data);
      const auto et = poseError(data.linkPoses[request.link] * request.tip, request.target);
      atQ = et.norm() < err;
      if (atQ) {
        q = trial;
        e = et;
        err = et.norm();
        lambda = std::max(1e-6, lambda * 0.3);
        improved = true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  if (!atQ) forwardKinematics(model, base, q, data);
  if (residual) *residual = err;
  return err <= request.tolerance;
}

IkResult solveIk(const RobotModel& model, const Pose& base, const IkRequest& request, const VectorX& q0,
                 KinematicsData& data, std::mt19937_64& rng) {
  if (request.link < 0 || request.link >= static_cast<int>(model.links().size()))
    throw std::invalid_argument("solveIk: invalid end-effector link");
  IkResult result;
  result.bestResidual = std::numeric_limits<double>::infinity();
  const std::vector<int>& vars = solvedVariables(model, request);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt <= request.restarts; ++attempt) {
    VectorX q = q0;
    if (attempt > 0) {
      for (int v : vars) {
        const Variable& var = model.variables()[v];
        q[v] = var.lower + unit(rng) * (var.upper - var.lower);
      }
    }
    double res = 0;
    const bool ok = solveIkLocal(model, base, request, q, data, &res);
    result.bestResidual = std::min(result.bestResidual, res);
    if (!ok) continue;
    bool distinct = true;
    for (const auto& s : result.solutions)
      if (model.distance(s, q) < request.distinctThreshold) distinct = false;
    if (distinct) result.solutions.push_back(q);
    if (static_cast<int>(result.solutions.size()) >= request.maxSolutions) break;
  }
  return result;
}

}  // namespace regrasp
