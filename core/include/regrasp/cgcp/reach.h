#pragma once
// Approximated reachable workspace of the passive sub-chain, used to sample the active joints
// RLG-style (Cortés, Siméon & Laumond, "A Random Loop Generator for Planning the Motions of
// Closed Kinematic Chains using PRM Methods", ICRA 2002).
#include <cstdint>
#include <random>
#include <vector>

#include "regrasp/scene.h"
#include "regrasp/kinematics.h"

namespace regrasp {

/// Where the tool origin can be relative to the first passive joint, in cylindrical
/// coordinates about that joint's axis (rho: distance from the axis, h: height along it),
/// recorded on a grid from random passive configurations and dilated by one cell.
///
/// Rotating the first passive joint turns the whole passive sub-chain about its axis, so this
/// 2-D table answers "can the passive part still reach this point?" for any value of the
/// active joints upstream: it is the RLG's reachable-workspace approximation (a position-only
/// over-approximation; IK decides the rest).
class PassiveReach {
public:
  struct Options {
    int samples = 40000;      // random passive configurations (FK only, ~20 ms)
    int radialCells = 64;
    int axialCells = 128;
    std::uint64_t seed = 0x5eedULL;  // fixed: the table depends on the robot only
  };
  /// The axis of a joint in the world frame.
  struct Axis {
    Vec3 origin = Vec3::Zero();
    Vec3 direction = Vec3::UnitZ();
  };

  /// Throws std::invalid_argument when the scene has no passive variables.
  explicit PassiveReach(const Scene& scene) : PassiveReach(scene, Options{}) {}
  PassiveReach(const Scene& scene, const Options& options);

  /// First passive joint along the end-effector chain (index in model.joints()).
  int joint() const { return joint_; }
  /// Its axis in the world; requires forwardKinematics on `data` first.
  Axis axis(const RobotModel& model, const KinematicsData& data) const;
  /// (rho, h) of a world point about an axis.
  static Eigen::Vector2d cylindrical(const Axis& axis, const Vec3& point);

  bool contains(double rho, double h) const;
  bool contains(const Axis& axis, const Vec3& point) const {
    const Eigen::Vector2d c = cylindrical(axis, point);
    return contains(c.x(), c.y());
  }
  /// Samples rho among the cells reached at height h, uniformly in area (density ~ rho), so
  /// points drawn on the circle of radius rho are uniform on the reachable annuli. False when
  /// nothing is reachable at that height.
  bool sampleRadius(double h, std::mt19937_64& rng, double& rho) const;

  /// Largest distance from the axis origin to any recorded tool position (m).
  double extent() const { return extent_; }
  /// Fraction of grid cells marked reachable (diagnostic).
  double filledFraction() const;

private:
  int cellRho(double rho) const;
  int cellH(double h) const;
  int joint_ = -1;
  int nr_ = 0, nh_ = 0;
  double extent_ = 0.0, dr_ = 1.0, dh_ = 1.0;
  std::vector<char> cells_;  // [ih * nr_ + ir]
};

}  // namespace regrasp
