// regrasp info SCENE: describe a scene and check that its start and goal are valid.
#include <iomanip>
#include <ostream>
#include <sstream>

#include "cli.h"
#include "regrasp/collision.h"
#include "regrasp/error.h"
#include "regrasp/scene.h"

namespace regrasp::cli {

namespace {

std::string range(double lo, double hi) {
  std::ostringstream os;
  os << std::setprecision(4) << "[" << lo << ", " << hi << "]";
  return os.str();
}

std::string shapeText(const Geometry& g) {
  std::ostringstream os;
  os << std::setprecision(4);
  switch (g.shape.type) {
    case Shape::Type::Box: os << "box " << g.shape.size.x() << " x " << g.shape.size.y() << " x " << g.shape.size.z(); break;
    case Shape::Type::Cylinder: os << "cylinder r=" << g.shape.radius << " l=" << g.shape.length; break;
    case Shape::Type::Sphere: os << "sphere r=" << g.shape.radius; break;
    case Shape::Type::Mesh: os << "mesh " << g.shape.mesh->path << " (" << g.shape.mesh->triangles.size() << " triangles)"; break;
  }
  return os.str();
}

const char* jointTypeName(JointType t) {
  switch (t) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Planar: return "planar";
    case JointType::Floating: return "floating";
  }
  return "?";
}

void printChain(std::ostream& out, const VirtualChain& c) {
  if (c.joints.empty()) out << "      (fixed: no parameters)\n";
  for (const auto& j : c.joints)
    out << "      " << std::left << std::setw(10) << j.name << (j.type == VirtualJoint::Type::Translation ? "translation" : "rotation   ")
        << " axis (" << j.axis.transpose() << ") range " << range(j.lower, j.upper) << "\n";
}

// Checks a start or goal state; returns an empty string when valid, else why not.
std::string checkState(const Scene& s, const ManipulationState& st, CollisionContext& ctx) {
  if (!s.robot.withinBounds(st.robot, 1e-9)) return "robot configuration outside the joint limits";
  if (st.mode == ManipulationState::Mode::Placed) {
    const PlacementDomain& p = s.placements[st.domain];
    if (!p.chain.contains(st.params)) return "placement parameters outside domain '" + p.name + "'";
    if (!ctx.valid(st.robot, ObjectState::placed(p.objectPose(st.params)))) return "in collision: " + ctx.lastCollision();
  } else {
    const GraspDomain& g = s.grasps[st.domain];
    if (!g.chain.contains(st.params)) return "grasp parameters outside domain '" + g.name + "'";
    if (!ctx.valid(st.robot, ObjectState::grasped(g.eeInObject(st.params).inverse())))
      return "in collision: " + ctx.lastCollision();
  }
  return {};
}

}  // namespace

int cmdInfo(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  Args args(argv, {});
  if (args.positional().size() != 1) throw UsageError("expected one scene file");
  auto scene = loadScene(args.positional()[0]);
  const Scene& s = *scene;
  const RobotModel& m = s.robot;
  out << "scene " << s.name << " (" << s.path << ")\n";
  out << "robot " << m.name() << ": " << m.dof() << " DoF, " << m.joints().size() << " joints, " << m.links().size()
      << " links; end effector '" << m.links()[s.endEffector].name << "'\n";
  out << "  variables:\n";
  for (int i = 0; i < m.dof(); ++i) {
    const Variable& v = m.variables()[i];
    const bool passive = std::find(s.passiveVariables.begin(), s.passiveVariables.end(), i) != s.passiveVariables.end();
    const bool active = std::find(s.activeVariables.begin(), s.activeVariables.end(), i) != s.activeVariables.end();
    out << "    " << std::left << std::setw(22) << v.name << std::setw(11) << jointTypeName(m.joints()[v.joint].type)
        << (v.continuous ? std::string("continuous") : range(v.lower, v.upper)) << (passive ? "  passive" : active ? "  active" : "  held")
        << "\n";
  }
  out << "  joints:";
  for (const auto& j : m.joints()) {
    out << " " << j.name << "(" << jointTypeName(j.type);
    if (j.mimicJoint >= 0) out << ", mimics " << m.joints()[j.mimicJoint].name;
    out << ")";
  }
  out << "\n  links:";
  for (const auto& l : m.links()) out << " " << l.name << "[" << l.collision.size() << "]";
  out << "\n  gripper links:";
  for (int l : s.gripperLinks) out << " " << m.links()[l].name;
  out << "\n  disabled collision pairs: " << s.disabledPairs.size() << "\n";
  if (!s.stow.empty()) {
    out << "  stow (travel posture):";
    for (const auto& [v, x] : s.stow) out << " " << m.variables()[static_cast<std::size_t>(v)].name << " " << x;
    out << "\n";
  }
  out << "obstacles (" << s.obstacles.size() << "):\n";
  for (const auto& o : s.obstacles) {
    out << "  " << o.name << " at (" << o.pose.translation().transpose() << "):";
    for (const auto& g : o.geometries) out << " " << shapeText(g) << ";";
    out << "\n";
  }
  out << "object " << s.object.name << ":";
  for (const auto& g : s.object.geometries) out << " " << shapeText(g) << ";";
  out << "\ngrasp domains (" << s.grasps.size() << "):\n";
  for (const auto& g : s.grasps) {
    out << "  " << g.name << " (" << g.chain.dimension() << " parameters";
    if (g.approach > 0) out << ", approach " << g.approach << " m";
    out << ")\n";
    printChain(out, g.chain);
  }
  out << "placement domains (" << s.placements.size() << "):\n";
  for (const auto& p : s.placements) {
    out << "  " << p.name << " on " << (p.support.empty() ? std::string("(free surface)") : p.support) << ", face "
        << p.surfaceSize.x() << " x " << p.surfaceSize.y() << " m (" << p.chain.dimension() << " parameters)\n";
    printChain(out, p.chain);
  }
  for (const auto& w : s.warnings) err << "warning: " << w << "\n";

  CollisionWorld world(scene);
  for (const auto& w : world.warnings) err << "warning: " << w << "\n";
  CollisionContext ctx(world);
  const std::string startProblem = checkState(s, s.start, ctx);
  const std::string goalProblem = checkState(s, s.goal, ctx);
  auto describe = [&](const char* what, const ManipulationState& st, const std::string& problem) {
    const bool placed = st.mode == ManipulationState::Mode::Placed;
    out << what << ": object " << (placed ? "placed on '" + s.placements[st.domain].name : "grasped with '" + s.grasps[st.domain].name)
        << "' params (" << st.params.transpose() << ") -> " << (problem.empty() ? "valid" : "INVALID: " + problem) << "\n";
  };
  describe("start", s.start, startProblem);
  describe("goal", s.goal, goalProblem);
  return startProblem.empty() && goalProblem.empty() ? kOk : kFailed;
}

}  // namespace regrasp::cli
