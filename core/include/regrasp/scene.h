#pragma once
// The immutable planning problem: robot, obstacles, movable object, domains, start and goal.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "regrasp/domains.h"
#include "regrasp/robot_model.h"

namespace regrasp {

/// A static rigid body made of one or more geometries.
struct Obstacle {
  std::string name;
  Pose pose = Pose::Identity();
  std::vector<Geometry> geometries;
};

/// A shape the scene fixes to a robot link, e.g. the gripper a URDF lacks (`robot.link_shapes`):
/// part of that link in every collision pair (the studio does not draw them yet).
struct LinkGeometry {
  int link = -1;  // link index
  Geometry geometry;  // origin in the link frame
};

/// A link whose URDF collision meshes are checked as convex pieces (`robot.convex_hulls`): the
/// mesh surface cut by a grid of cells over its bounds, one convex hull per cell (1 x 1 x 1: the
/// hull of the whole mesh). Conservative: no contact is missed, a few near misses are contacts.
struct ConvexHullSpec {
  int link = -1;
  std::array<int, 3> grid{1, 1, 1};
};

/// The one movable rigid object.
struct MovableObject {
  std::string name;
  std::vector<Geometry> geometries;
  double radius() const;  // bounding radius about its frame origin
};

/// How the object relates to the robot in a manipulation state.
struct ManipulationState {
  VectorX robot;             // robot configuration (dim robot dof)
  enum class Mode { Placed, Grasped } mode = Mode::Placed;
  int domain = -1;           // placement or grasp domain index
  VectorX params;            // its parameters
};

/// Planner defaults read from the scene's `planner:` section.
struct PlannerSettings {
  double alpha = 0.9;
  int ntry = 30;
  std::uint64_t seed = 1;
  double timeLimit = 60.0;     // s
  double stepSize = 0.02;      // m: max displacement of any body point between checks
  double maxJointStep = 0.3;   // rad: IK branch-jump bound along Type1 paths
  int staticRoadmapNodes = 300;
  int rrtMaxIterations = 2000;
  int staticRoadmapNeighbors = 10;  // k of the static roadmap's k-nearest rule (and query links)
  int staticRoadmapConnect = 5000;  // RRT-Connect iterations per attempt to join two static-roadmap components
  bool staticRoadmapLazy = false;   // static-roadmap edges checked when a query first needs them
  double rrtRange = 0.5;       // rad: RRT-Connect extension step in joint space
  int ikRestarts = 40;         // random IK restarts per closed-chain sample (CG∩CP)
  int ikBranches = 8;          // distinct IK branches kept per closed-chain sample
  bool analyticIk = true;      // closed-form IK where the arm allows it (UrArmIk); off: numerical everywhere
  double localSampling = 0.0;  // share of NEW_CONFIG draws near a graph node (0: uniform only)
  double localSamplingScale = 0.02;  // their spread, as a fraction of each parameter range
  double extension = 0.0;      // share of expansions that grow a component along a Type1 path (0: paper)
  int queryChecks = 50000;     // motion states (checked or certified free) one transit/transfer query may cover while expanding
  int trappedEndFailures = 0;  // failed queries trapped at one end after which that end is not tried again (0: no limit)
  int queryTrappedRepairs = 2; // failed repairs trapped at one end after which an expansion query gives up (0: no limit)
  double queryRepairRadius = 0.5;  // rad: an expansion query skips repairs this near, end to end, one it failed (0: none skipped)
  int transferFailedRepairs = 1;   // failed repairs after which an expansion transfer query gives up (0: no limit)
};

/// Loaded scene; never modified after loadScene returns.
class Scene {
public:
  std::string path;       // scene file
  std::string name;
  RobotModel robot;
  Pose robotBase = Pose::Identity();
  int endEffector = -1;             // link index
  Pose tool = Pose::Identity();     // tool frame on the end-effector link
  std::vector<int> gripperLinks;    // may touch the object while grasping
  std::vector<int> passiveVariables;// solved by IK in closed chains (last 6 arm joints)
  std::vector<int> activeVariables; // the rest
  std::vector<std::pair<int, int>> disabledPairs;  // link pairs never checked
  // robot.stow: (variable, value) of the posture the robot travels in, e.g. a mobile
  // manipulator's arm tucked to pass a narrow doorway; empty when the scene names none.
  std::vector<std::pair<int, double>> stow;
  std::vector<LinkGeometry> linkGeometries;        // scene shapes fixed to robot links
  std::vector<ConvexHullSpec> convexHulls;  // robot.convex_hulls
  std::vector<Obstacle> obstacles;
  MovableObject object;
  std::vector<GraspDomain> grasps;
  std::vector<PlacementDomain> placements;
  ManipulationState start, goal;
  PlannerSettings planner;
  std::vector<std::string> warnings;

  int graspIndex(const std::string& name) const;
  int placementIndex(const std::string& name) const;
  int obstacleIndex(const std::string& name) const;
  /// World pose of the object in state s (placement, or FK of the robot with the grasp).
  Pose objectPose(const ManipulationState& s, const VectorX& q) const;
};

struct SceneLoadOptions {
  std::vector<std::string> packagePath;  // added to the scene's and REGRASP_PACKAGE_PATH
  bool loadVisualMeshes = true;
};

/// Reads and validates a scene file. Throws LoadError(file, line, reason) on any bad input.
std::shared_ptr<const Scene> loadScene(const std::string& path, const SceneLoadOptions& options = {});

}  // namespace regrasp
