#include "regrasp/manip/manipulation_path.h"

#include <cmath>
#include <fstream>

#include "regrasp/error.h"

namespace regrasp {

int ManipulationPath::regrasps() const {
  int grasps = 0;
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (segments[i].kind == Segment::Kind::Transfer && (i == 0 || segments[i - 1].kind == Segment::Kind::Transit)) ++grasps;
  return std::max(0, grasps - 1);
}

double ManipulationPath::length(const RobotModel& model) const {
  double l = 0.0;
  for (const auto& s : segments)
    for (std::size_t i = 1; i < s.waypoints.size(); ++i) l += model.distance(s.waypoints[i - 1], s.waypoints[i]);
  return l;
}

int ManipulationPath::waypointCount() const {
  int n = 0;
  for (const auto& s : segments) n += static_cast<int>(s.waypoints.size());
  return n;
}

namespace {

nlohmann::json vec(const VectorX& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json stateJson(const Scene& s, const ManipulationState& st) {
  nlohmann::json j;
  j["robot"] = vec(st.robot);
  const bool placed = st.mode == ManipulationState::Mode::Placed;
  j[placed ? "placement" : "grasp"] = {{"domain", placed ? s.placements[st.domain].name : s.grasps[st.domain].name},
                                       {"params", vec(st.params)}};
  return j;
}

class JsonReader {
public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const { throw LoadError(file_, 0, "'" + key + "': " + what); }
  const nlohmann::json& at(const nlohmann::json& j, const std::string& parent, const std::string& k) const {
    if (!j.is_object()) fail(parent, "expected an object");
    auto it = j.find(k);
    if (it == j.end()) fail(parent.empty() ? k : parent + "." + k, "missing");
    return *it;
  }
  VectorX vector(const nlohmann::json& j, const std::string& key, int size) const {
    if (!j.is_array()) fail(key, "expected an array of numbers");
    if (size >= 0 && static_cast<int>(j.size()) != size)
      fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(j.size()));
    VectorX v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number()) fail(key + "[" + std::to_string(i) + "]", "expected a number");
      v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
      if (!std::isfinite(v[static_cast<Eigen::Index>(i)])) fail(key + "[" + std::to_string(i) + "]", "not finite");
    }
    return v;
  }
  std::string string(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_string()) fail(key, "expected a string");
    return j.get<std::string>();
  }
  // {domain, params} of a placement or grasp.
  std::pair<int, VectorX> domain(const Scene& s, const nlohmann::json& j, const std::string& key, bool placement) const {
    const std::string name = string(at(j, key, "domain"), key + ".domain");
    const int d = placement ? s.placementIndex(name) : s.graspIndex(name);
    if (d < 0) fail(key + ".domain", "unknown " + std::string(placement ? "placement" : "grasp") + " domain '" + name + "'");
    const int dim = placement ? s.placements[d].chain.dimension() : s.grasps[d].chain.dimension();
    return {d, vector(at(j, key, "params"), key + ".params", dim)};
  }
  ManipulationState state(const Scene& s, const nlohmann::json& j, const std::string& key) const {
    ManipulationState st;
    st.robot = vector(at(j, key, "robot"), key + ".robot", s.robot.dof());
    const bool placed = j.contains("placement");
    if (!placed && !j.contains("grasp")) fail(key, "needs 'placement' or 'grasp'");
    st.mode = placed ? ManipulationState::Mode::Placed : ManipulationState::Mode::Grasped;
    std::tie(st.domain, st.params) = domain(s, j.at(placed ? "placement" : "grasp"), key + (placed ? ".placement" : ".grasp"), placed);
    return st;
  }

private:
  std::string file_;
};

}  // namespace

nlohmann::json toJson(const Scene& scene, const PlanResult& r) {
  nlohmann::json j;
  j["format"] = "regrasp-result-1";
  j["scene"] = scene.path;
  j["solved"] = r.solved;
  j["status"] = r.status;
  if (!r.reason.empty()) j["reason"] = r.reason;
  j["stats"] = r.stats;
  nlohmann::json names = nlohmann::json::array();
  for (const auto& v : scene.robot.variables()) names.push_back(v.name);
  j["joint_names"] = names;
  j["start"] = stateJson(scene, r.start);
  j["goal"] = stateJson(scene, r.goal);
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : r.path.segments) {
    nlohmann::json sj;
    const bool transit = s.kind == Segment::Kind::Transit;
    sj["kind"] = transit ? "transit" : "transfer";
    sj[transit ? "placement" : "grasp"] = {
        {"domain", transit ? scene.placements[s.domain].name : scene.grasps[s.domain].name}, {"params", vec(s.params)}};
    nlohmann::json w = nlohmann::json::array();
    for (const auto& q : s.waypoints) w.push_back(vec(q));
    sj["waypoints"] = w;
    segs.push_back(sj);
  }
  j["segments"] = segs;
  return j;
}

PlanResult planResultFromJson(const Scene& scene, const nlohmann::json& j, const std::string& file) {
  JsonReader r(file);
  if (!j.is_object()) r.fail("", "a result file is a JSON object");
  PlanResult out;
  const auto& solved = r.at(j, "", "solved");
  if (!solved.is_boolean()) r.fail("solved", "expected true or false");
  out.solved = solved.get<bool>();
  if (j.contains("status")) out.status = r.string(j["status"], "status");
  if (j.contains("reason")) out.reason = r.string(j["reason"], "reason");
  if (j.contains("stats")) out.stats = j["stats"];
  out.start = r.state(scene, r.at(j, "", "start"), "start");
  out.goal = r.state(scene, r.at(j, "", "goal"), "goal");
  const auto& segs = r.at(j, "", "segments");
  if (!segs.is_array()) r.fail("segments", "expected an array");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string key = "segments[" + std::to_string(i) + "]";
    Segment s;
    const std::string kind = r.string(r.at(segs[i], key, "kind"), key + ".kind");
    if (kind == "transit") s.kind = Segment::Kind::Transit;
    else if (kind == "transfer") s.kind = Segment::Kind::Transfer;
    else r.fail(key + ".kind", "expected 'transit' or 'transfer', got '" + kind + "'");
    const bool transit = s.kind == Segment::Kind::Transit;
    std::tie(s.domain, s.params) =
        r.domain(scene, r.at(segs[i], key, transit ? "placement" : "grasp"), key + (transit ? ".placement" : ".grasp"), transit);
    const auto& w = r.at(segs[i], key, "waypoints");
    if (!w.is_array() || w.empty()) r.fail(key + ".waypoints", "expected a non-empty array of robot configurations");
    for (std::size_t k = 0; k < w.size(); ++k)
      s.waypoints.push_back(r.vector(w[k], key + ".waypoints[" + std::to_string(k) + "]", scene.robot.dof()));
    out.path.segments.push_back(std::move(s));
  }
  return out;
}

PlanResult readPlanResult(const Scene& scene, const std::string& file) {
  std::ifstream in(file);
  if (!in) throw LoadError(file, 0, "cannot open result file");
  nlohmann::json j;
  // Copying or printing a json value recurses once per level: refuse deep nesting while parsing.
  constexpr int kMaxDepth = 64;
  auto depthGuard = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxDepth) throw LoadError(file, 0, "JSON nested more than 64 levels deep");
    return true;
  };
  try {
    j = nlohmann::json::parse(in, depthGuard);
  } catch (const nlohmann::json::parse_error& e) {
    throw LoadError(file, 0, std::string("JSON syntax error: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double (1e999)
    throw LoadError(file, 0, std::string("bad JSON: ") + e.what());
  }
  return planResultFromJson(scene, j, file);
}

}  // namespace regrasp
