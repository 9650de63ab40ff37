#include "regrasp/manip/path_validator.h"

#include <sstream>

#include "regrasp/motion.h"

namespace regrasp {

std::string Violation::describe() const {
  std::ostringstream os;
  if (segment >= 0) os << "segment " << segment;
  if (waypoint >= 0) os << (segment >= 0 ? ", " : "") << "waypoint " << waypoint;
  if (segment >= 0 || waypoint >= 0) os << ": ";
  os << what;
  return os.str();
}

PathValidator::PathValidator(std::shared_ptr<const Scene> scene)
    : scene_(std::move(scene)), world_(std::make_unique<CollisionWorld>(scene_)) {}

PathValidator::~PathValidator() = default;

namespace {

struct Failure {
  Violation v;
};
struct Stopped {};

[[noreturn]] void fail(int segment, int waypoint, const std::string& what) { throw Failure{{segment, waypoint, what}}; }

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

}  // namespace

ValidationReport PathValidator::validate(const PlanResult& result, const StopCondition& stop) const {
  const Scene& s = *scene_;
  const RobotModel& m = s.robot;
  ValidationReport report;
  report.resolution = kValidationResolution * s.planner.stepSize;
  CollisionContext ctx(*world_);
  MotionMetric metric(s);
  KinematicsData kin(m);
  const auto& segs = result.path.segments;

  auto toolPose = [&](const VectorX& q) {
    forwardKinematics(m, s.robotBase, q, kin);
    return Pose(kin.linkPoses[s.endEffector] * s.tool);
  };
  // Object pose implied by a segment at configuration q.
  auto objectPose = [&](const Segment& seg, const VectorX& q) {
    if (seg.kind == Segment::Kind::Transit) return s.placements[seg.domain].objectPose(seg.params);
    return Pose(toolPose(q) * s.grasps[seg.domain].eeInObject(seg.params).inverse());
  };
  auto stateObject = [&](const ManipulationState& st) {
    if (st.mode == ManipulationState::Mode::Placed) return s.placements[st.domain].objectPose(st.params);
    return Pose(toolPose(st.robot) * s.grasps[st.domain].eeInObject(st.params).inverse());
  };
  auto samePose = [](const Pose& a, const Pose& b) { return poseDisplacement(a, b, 1.0) <= kObjectTolerance; };

  try {
    if (!result.solved) fail(-1, -1, "the result is not marked solved");
    if (segs.empty()) fail(-1, -1, "no segments");
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const Segment& seg = segs[k];
      const int ki = static_cast<int>(k);
      const bool transit = seg.kind == Segment::Kind::Transit;
      const VirtualChain& chain = transit ? s.placements.at(seg.domain).chain : s.grasps.at(seg.domain).chain;
      if (!chain.contains(seg.params, 1e-9))
        fail(ki, -1, std::string(transit ? "placement" : "grasp") + " parameters outside their domain");
      if (seg.waypoints.empty()) fail(ki, -1, "no waypoints");
      for (std::size_t w = 0; w < seg.waypoints.size(); ++w)
        if (!m.withinBounds(seg.waypoints[w], 1e-9)) fail(ki, static_cast<int>(w), "joint limits violated");
    }
    // Continuity and the echo of start and goal.
    if (m.distance(segs.front().waypoints.front(), result.start.robot) > kContinuityTolerance)
      fail(0, 0, "does not start at the start configuration");
    if (m.distance(segs.back().waypoints.back(), result.goal.robot) > kContinuityTolerance)
      fail(static_cast<int>(segs.size()) - 1, static_cast<int>(segs.back().waypoints.size()) - 1,
           "does not end at the goal configuration");
    if (!samePose(objectPose(segs.front(), segs.front().waypoints.front()), stateObject(result.start)))
      fail(0, 0, "the object is not where the start state puts it");
    if (!samePose(objectPose(segs.back(), segs.back().waypoints.back()), stateObject(result.goal)))
      fail(static_cast<int>(segs.size()) - 1, -1, "the object is not where the goal state puts it");
    for (std::size_t k = 1; k < segs.size(); ++k) {
      const Segment& prev = segs[k - 1];
      const Segment& seg = segs[k];
      const int ki = static_cast<int>(k);
      const VectorX& q = seg.waypoints.front();
      if (m.distance(prev.waypoints.back(), q) > kContinuityTolerance)
        fail(ki, 0, "discontinuity: starts " + fmt(m.distance(prev.waypoints.back(), q)) + " away from the previous segment's end");
      if (prev.kind == seg.kind) {
        const bool same = prev.domain == seg.domain && (prev.params - seg.params).norm() <= 1e-12;
        if (!same)
          fail(ki, 0, seg.kind == Segment::Kind::Transfer ? "grasp changed inside a transfer (no placement between)"
                                                          : "object moved between two transit segments");
      }
      // At a grasp or release the object must rest at the placement and sit in the grasp.
      if (!samePose(objectPose(prev, q), objectPose(seg, q)))
        fail(ki, 0, std::string(seg.kind == Segment::Kind::Transfer ? "grasp" : "release") +
                        " event: the object is not both placed and grasped here (" +
                        fmt(poseDisplacement(objectPose(prev, q), objectPose(seg, q), 1.0)) + " apart)");
    }
    // Collisions along every segment, interpolated at the validation resolution.
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const Segment& seg = segs[k];
      const int ki = static_cast<int>(k);
      const bool transit = seg.kind == Segment::Kind::Transit;
      const ObjectState held = ObjectState::grasped(transit ? Pose::Identity() : s.grasps[seg.domain].eeInObject(seg.params).inverse());
      const ObjectState placed = transit ? ObjectState::placed(s.placements[seg.domain].objectPose(seg.params)) : ObjectState();
      // A transit's ends that are grasp or release events hold the object in the closed gripper.
      auto eventEnd = [&](std::size_t w) {
        return (w == 0 && k > 0) || (w + 1 == seg.waypoints.size() && k + 1 < segs.size());
      };
      // `where` is formatted only on a failure: this runs for every checked state.
      auto check = [&](const VectorX& q, bool atEvent, int w, auto&& where) {
        if (stop()) throw Stopped{};
        ++report.statesChecked;
        ObjectState st = placed;
        if (!transit) st = held;
        if (transit && atEvent) {
          const GraspDomain* g = nullptr;
          const Segment& other = w == 0 ? segs[k - 1] : segs[k + 1];
          g = &s.grasps[other.domain];
          st = ObjectState::grasped(g->eeInObject(other.params).inverse());
        }
        if (!ctx.valid(q, st)) fail(ki, w, where() + " in collision: " + ctx.lastCollision());
      };
      for (std::size_t w = 0; w < seg.waypoints.size(); ++w)
        check(seg.waypoints[w], transit && eventEnd(w), static_cast<int>(w), [] { return std::string("waypoint"); });
      const VectorX arms = metric.leverArms(transit ? placed : held);
      for (std::size_t w = 1; w < seg.waypoints.size(); ++w) {
        const VectorX& a = seg.waypoints[w - 1];
        const VectorX& b = seg.waypoints[w];
        const int n = metric.steps(a, b, report.resolution, arms);
        for (int i = 1; i < n; ++i)
          check(m.interpolate(a, b, static_cast<double>(i) / n), false, static_cast<int>(w) - 1, [&] {
            return "motion after waypoint " + std::to_string(w - 1) + " at " + fmt(static_cast<double>(i) / n) + ":";
          });
      }
    }
  } catch (const Failure& f) {
    report.valid = false;
    report.first = f.v;
  } catch (const Stopped&) {
    report.valid = false;
    report.stopped = true;
    report.first = Violation{-1, -1, "stopped after " + std::to_string(report.statesChecked) + " states, before the whole path was checked"};
  }
  return report;
}

}  // namespace regrasp
