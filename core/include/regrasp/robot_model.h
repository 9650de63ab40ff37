#pragma once
// Kinematic tree of a robot, built from URDF (urdfdom) with collision and visual geometry.
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "regrasp/geometry.h"

namespace regrasp {

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Planar, Floating };

/// One planning variable (a scalar degree of freedom) with its bounds.
struct Variable {
  std::string name;
  double lower = -kPi;
  double upper = kPi;
  bool continuous = false;  // angle on the circle: distance and interpolation wrap
  bool angular = true;      // radians (revolute/continuous/planar yaw) vs metres
  int joint = -1;
};

/// A joint of the tree. Variables [firstVariable, firstVariable + variableCount) drive it.
/// Planar joints use (x, y, yaw) in the joint frame (motion plane normal to `axis`, assumed z);
/// floating joints use (x, y, z, roll, pitch, yaw).
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parentLink = -1;
  int childLink = -1;
  Pose origin = Pose::Identity();
  Vec3 axis = Vec3::UnitZ();
  int firstVariable = -1;
  int variableCount = 0;
  // Mimic joints are followed, not planned: value = multiplier * value(mimicked) + offset.
  int mimicJoint = -1;
  double mimicMultiplier = 1.0;
  double mimicOffset = 0.0;
  double lower = 0.0, upper = 0.0;  // of a mimic joint, for validation only
  // Set by RobotModel from the above, for forward kinematics (which runs for every check):
  bool originTurns = true;  // origin's rotation is not the identity
  int principalAxis = -1;   // k when axis is +-e_k exactly (URDF axes nearly always are), else -1
  Mat3 planeFrame = Mat3::Identity();  // a planar joint's frame: its z axis is `axis`, the plane's normal
};

struct Link {
  std::string name;
  int parentJoint = -1;  // -1 for the root
  std::vector<Geometry> collision;
  std::vector<Geometry> visual;
};

/// Resolves `package://NAME/rest` and relative paths to files.
struct PathResolver {
  std::string baseDir;                    // directory relative paths start from
  std::vector<std::string> packagePath;   // directories that contain package folders
  /// Returns the resolved path or throws LoadError(file=context) naming the unresolved URI.
  std::string resolve(const std::string& uri, const std::string& context) const;
};

struct RobotLoadOptions {
  PathResolver resolver;
  bool loadVisualMeshes = true;
  MeshLoadOptions mesh;
};

/// The immutable kinematic model. Joints are stored parents-first so one pass computes FK.
class RobotModel {
public:
  /// Parses a URDF file. Missing collision meshes throw; missing visual meshes are recorded in
  /// warnings() and replaced by a placeholder.
  static RobotModel fromUrdfFile(const std::string& path, const RobotLoadOptions& options);
  static RobotModel fromUrdfString(const std::string& xml, const std::string& sourceName,
                                   const RobotLoadOptions& options);

  /// Narrows a variable's range (a task's joint limits); a continuous joint becomes bounded.
  void setBounds(int variable, double lower, double upper);
  /// Mounts the root link on a planar joint (x, y, yaw) with the given bounds; for mobile bases.
  void addPlanarBase(double xmin, double xmax, double ymin, double ymax);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Variable>& variables() const { return variables_; }
  int dof() const { return static_cast<int>(variables_.size()); }
  int linkIndex(const std::string& name) const;   // -1 when absent
  int jointIndex(const std::string& name) const;  // -1 when absent
  int variableIndex(const std::string& name) const;
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Variables on the path from the root to `link`, in root-to-tip order.
  const std::vector<int>& chainVariables(int link) const { return chainVariables_[static_cast<std::size_t>(link)]; }
  /// Links whose poses change with variable v (the subtree below its joint).
  bool linkMovesWith(int link, int variable) const;
  /// Some joint is floating (its Euler-angle rates make no straight line: no local model).
  bool hasFloatingJoint() const { return hasFloating_; }
  /// The variable that ultimately drives 1-DoF joint `joint` through mimic chains, and the
  /// product of their multipliers; {-1, 0} for joints driven by no single variable.
  std::pair<int, double> mimicSource(int joint) const;
  /// The variable joint `joint` moves with and its multiplier: its own first variable (1.0), or
  /// for a mimic joint its mimicSource.
  std::pair<int, double> drivingVariable(int joint) const;
  /// True when two links are joined by one joint (or through fixed joints only).
  bool adjacent(int a, int b) const;

  /// Clamps / wraps q into the variable bounds.
  void enforceBounds(VectorX& q) const;
  bool withinBounds(const VectorX& q, double tolerance = 1e-9) const;
  /// Per-variable difference b - a (shortest angle on continuous variables).
  VectorX difference(const VectorX& a, const VectorX& b) const;
  /// a + t (b - a) along the shortest route.
  VectorX interpolate(const VectorX& a, const VectorX& b, double t) const;
  /// Euclidean norm of difference(a, b).
  double distance(const VectorX& a, const VectorX& b) const;

private:
  void finalize();
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Variable> variables_;
  std::map<std::string, int> linkByName_, jointByName_;
  std::vector<std::string> warnings_;
  std::vector<std::vector<bool>> movesWith_;  // [link][variable]
  std::vector<std::vector<int>> chainVariables_;  // [link]: the variables it moves with, in order
  std::array<double, 4> planarBounds_{0, 0, 0, 0};  // of a base added by addPlanarBase
  bool hasFloating_ = false;
};

}  // namespace regrasp
