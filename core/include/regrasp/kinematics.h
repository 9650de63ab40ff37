#pragma once
// Forward kinematics, Jacobians and numerical inverse kinematics on a RobotModel.
#include <random>
#include <vector>

#include "regrasp/robot_model.h"

namespace regrasp {

/// Mutable per-thread kinematic buffers for one RobotModel.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);
  std::vector<Pose> linkPoses;   // world frame, indexed like model.links()
  std::vector<Pose> jointFrames; // world pose of each moving joint's frame (after origin, before
                                 // motion); a fixed joint's entry is not kept (its child's pose is it)
  VectorX jointValues;           // scalar value of each 1-DoF joint incl. mimics (internal)
};

/// Computes every link pose. q: robot configuration (dim model.dof()); base: world pose of root.
void forwardKinematics(const RobotModel& model, const Pose& base, const VectorX& q,
                       KinematicsData& data);

/// 6 x dof Jacobian (rows: linear then angular velocity, world frame) of a point fixed to
/// `link` at `tip` (link frame). Requires forwardKinematics on the same q first.
Eigen::Matrix<double, 6, Eigen::Dynamic> linkJacobian(const RobotModel& model,
                                                      const KinematicsData& data, int link,
                                                      const Pose& tip = Pose::Identity());
/// The same into J (resized), for loops that reuse one buffer.
void linkJacobian(const RobotModel& model, const KinematicsData& data, int link, const Pose& tip,
                  Eigen::Matrix<double, 6, Eigen::Dynamic>& J);

/// Velocity of every link for the joint-space velocity dq (world frame): `angular[l]` and the
/// velocity `linear[l]` of the link frame's origin. Requires forwardKinematics first; the same
/// columns as linkJacobian, summed down the tree in one pass. `jointTurns` (when given) receives per
/// joint the rotation it adds (zero for a joint that does not turn its child).
void linkVelocities(const RobotModel& model, const KinematicsData& data, const VectorX& dq, std::vector<Vec3>& angular,
                    std::vector<Vec3>& linear, std::vector<Vec3>* jointTurns = nullptr);

/// Acceleration of every link along the joint-space line q + t dq at t = 0 (world frame, the
/// joint rates constant): `angularAcc[l]` and the acceleration `linearAcc[l]` of the link frame's
/// origin, from the velocities `angular` linkVelocities gave for the same dq. False (and nothing
/// set) for a robot with a floating joint, whose Euler-angle rates do not make a straight line.
bool linkAccelerations(const RobotModel& model, const KinematicsData& data, const VectorX& dq,
                       const std::vector<Vec3>& angular, std::vector<Vec3>& angularAcc, std::vector<Vec3>& linearAcc);

/// Second-order motion of the points fixed to link `moving`, seen in link `anchor`'s frame, along
/// the line q + t dq at t = 0 (world coordinates; the Coriolis theorem on the links' world rates).
/// For the point o + r, o the moving link's origin, at(r) is its second derivative, and
/// n . at(r) = n . at(0) + r . gradient(n): so over points within R of o, n . at(r) lies within
/// gradient(n).norm() R of n . at(0).
class RelativeAcceleration {
public:
  RelativeAcceleration(const KinematicsData& data, const std::vector<Vec3>& angular, const std::vector<Vec3>& linear,
                       const std::vector<Vec3>& angularAcc, const std::vector<Vec3>& linearAcc, int moving, int anchor);
  Vec3 at(const Vec3& r) const;
  Vec3 gradient(const Vec3& n) const;
  /// The largest n . at(r) over the points within `reach` of o.
  double largestAlong(const Vec3& n, double reach) const { return n.dot(origin_) + gradient(n).norm() * reach; }

private:
  Vec3 origin_;                  // at(0)
  Vec3 omegaMoving_, omegaAnchor_, alpha_, delta_;  // the moving and anchor links' rates, alpha and omega relative
};

struct IkRequest {
  int link = -1;                 // end-effector link
  Pose tip = Pose::Identity();   // tool frame on that link
  Pose target = Pose::Identity();// desired world pose of the tool frame
  std::vector<int> variables;    // variables solved for; empty = the chain to `link`
  int maxIterations = 100;
  int restarts = 20;             // random restarts after the seed fails
  int maxSolutions = 1;          // distinct solutions wanted (IK branches)
  double tolerance = 1e-8;       // on the pose error norm (m, rad)
  double distinctThreshold = 0.1;// two solutions are distinct beyond this joint distance
};

struct IkResult {
  std::vector<VectorX> solutions;
  double bestResidual = 0.0;
  bool ok() const { return !solutions.empty(); }
};

/// Damped least squares / Levenberg-Marquardt IK with joint limits and random restarts.
/// q0: seed configuration (dim dof); unsolved variables keep their value from q0.
IkResult solveIk(const RobotModel& model, const Pose& base, const IkRequest& request,
                 const VectorX& q0, KinematicsData& data, std::mt19937_64& rng);

/// Single local solve from q (no restarts): continues a solution along a path. Returns
/// false when it does not converge within request.maxIterations. `kinematicsAtQ`: data already
/// holds q's kinematics (a caller that set the target from them), so they are not computed again.
bool solveIkLocal(const RobotModel& model, const Pose& base, const IkRequest& request,
                  VectorX& q, KinematicsData& data, double* residual = nullptr, bool kinematicsAtQ = false);

}  // namespace regrasp
