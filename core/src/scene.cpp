#include "regrasp/scene.h"

#include <sys/stat.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "regrasp/error.h"
#include "regrasp/kinematics.h"
#include "regrasp/parameters.h"

namespace regrasp {

int Scene::graspIndex(const std::string& n) const {
  for (std::size_t i = 0; i < grasps.size(); ++i)
    if (grasps[i].name == n) return static_cast<int>(i);
  return -1;
}
int Scene::placementIndex(const std::string& n) const {
  for (std::size_t i = 0; i < placements.size(); ++i)
    if (placements[i].name == n) return static_cast<int>(i);
  return -1;
}
int Scene::obstacleIndex(const std::string& n) const {
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].name == n) return static_cast<int>(i);
  return -1;
}

Pose Scene::objectPose(const ManipulationState& s, const VectorX& q) const {
  if (s.mode == ManipulationState::Mode::Placed) return placements.at(s.domain).objectPose(s.params);
  KinematicsData data(robot);
  forwardKinematics(robot, robotBase, q, data);
  return data.linkPoses[endEffector] * tool * grasps.at(s.domain).eeInObject(s.params).inverse();
}

double MovableObject::radius() const {
  double r = 0.0;
  for (const auto& g : geometries) {
    const auto b = g.shape.localBounds();
    for (int c = 0; c < 8; ++c) r = std::max(r, (g.origin * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).norm());
  }
  return r;
}

namespace {

// Typed, strict access to the YAML tree: every error names the file, line and key.
class Reader {
public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    int line = n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    throw LoadError(file_, line, (key.empty() ? "" : "'" + key + "': ") + what);
  }

  // A mapping key as a name (a null, list or mapping key is an error, not a conversion exception).
  std::string keyName(const YAML::Node& k, const std::string& parent) const {
    if (!k.IsScalar()) fail(k, parent, "expected a name as key");
    return k.Scalar();
  }

  void checkKeys(const YAML::Node& n, const std::string& key, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, key, "expected a mapping");
    for (const auto& kv : n) {
      const std::string k = keyName(kv.first, key);
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (allowed: " + list + ")");
      }
    }
  }

  YAML::Node required(const YAML::Node& n, const std::string& parent, const std::string& k) const {
    YAML::Node c = n[k];
    if (!c.IsDefined() || c.IsNull()) fail(n, join(parent, k), "missing required key");
    return c;
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    const std::string s = n.Scalar();
    double v;
    const std::string lower = lowerCase(s);
    if (lower == ".nan" || lower == "nan") fail(n, key, "NaN is not allowed");
    if (lower == ".inf" || lower == "-.inf" || lower == "+.inf" || lower == "inf" || lower == "-inf")
      fail(n, key, "infinity is not allowed");
    // `pi` multiples keep angles readable: pi, -pi, pi/2, 2*pi.
    if (parsePi(lower, v)) return v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + s + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "expected a finite number, got '" + s + "'");
    return v;
  }

  int integer(const YAML::Node& n, const std::string& key) const {
    double v = number(n, key);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(n, key, "expected an integer");
    return static_cast<int>(v);
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      if (n.IsScalar()) return n.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail(n, key, "expected true or false");
  }

  VectorX vector(const YAML::Node& n, const std::string& key, int size = -1) const {
    if (!n.IsSequence()) fail(n, key, "expected a list of numbers");
    if (size >= 0 && static_cast<int>(n.size()) != size)
      fail(n, key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
    if (n.size() > 100000) fail(n, key, "list is too long");
    VectorX v(static_cast<Eigen::Index>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(n[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  Vec3 vec3(const YAML::Node& n, const std::string& key) const { return vector(n, key, 3); }

  std::vector<std::string> strings(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) fail(n, key, "expected a list of names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(string(n[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  Pose pose(const YAML::Node& n, const std::string& key) const {
    if (!n.IsDefined() || n.IsNull()) return Pose::Identity();
    checkKeys(n, key, {"xyz", "rpy", "quaternion"});
    Vec3 xyz = n["xyz"] ? vec3(n["xyz"], key + ".xyz") : Vec3::Zero();
    if (n["rpy"] && n["quaternion"]) fail(n, key, "give either rpy or quaternion, not both");
    if (n["quaternion"]) {
      VectorX q = vector(n["quaternion"], key + ".quaternion", 4);  // w x y z
      if (q.norm() < 1e-9) fail(n["quaternion"], key + ".quaternion", "zero quaternion");
      Pose p = Pose::Identity();
      p.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
      p.translation() = xyz;
      return p;
    }
    Vec3 rpy = n["rpy"] ? vec3(n["rpy"], key + ".rpy") : Vec3::Zero();
    return poseFromXyzRpy(xyz, rpy);
  }

  Eigen::Vector2d range(const YAML::Node& n, const std::string& key) const {
    VectorX r = vector(n, key, 2);
    if (!(r[0] <= r[1])) fail(n, key, "empty range [" + fmt(r[0]) + ", " + fmt(r[1]) + "]: lower bound above upper");
    return {r[0], r[1]};
  }

  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }

private:
  static std::string lowerCase(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }
  static bool parsePi(const std::string& s, double& v) {
    std::string t;
    for (char c : s)
      if (c != ' ') t += c;
    double sign = 1.0;
    if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
      sign = t[0] == '-' ? -1.0 : 1.0;
      t = t.substr(1);
    }
    auto pos = t.find("pi");
    if (pos == std::string::npos) return false;
    std::string before = t.substr(0, pos), after = t.substr(pos + 2);
    double k = 1.0, d = 1.0;
    try {
      if (!before.empty()) {
        if (before.back() != '*') return false;
        std::size_t used = 0;
        k = std::stod(before.substr(0, before.size() - 1), &used);
        if (used != before.size() - 1) return false;
      }
      if (!after.empty()) {
        if (after[0] != '/') return false;
        std::size_t used = 0;
        d = std::stod(after.substr(1), &used);
        if (used != after.size() - 1 || d == 0.0) return false;
      }
    } catch (const std::exception&) {
      return false;
    }
    v = sign * k * kPi / d;
    return std::isfinite(v);
  }
  std::string file_;
};

std::string dirOf(const std::string& p) {
  auto s = p.find_last_of('/');
  return s == std::string::npos ? "." : p.substr(0, s);
}

// What the shapes of one scene may add up to. YAML aliases repeat a list for free (a thousand
// obstacles naming one list of a thousand shapes, or one mesh), so a small file could otherwise
// ask for any number of geometries: count what is built.
struct ShapeBudget {
  static constexpr std::size_t kMaxShapes = 100000;
  static constexpr std::size_t kMaxTriangles = 20000000;
  std::size_t shapes = 0, triangles = 0;
};

std::vector<Geometry> readShapes(const Reader& r, const YAML::Node& owner, const std::string& key,
                                 const PathResolver& resolver, const MeshLoadOptions& meshOptions, ShapeBudget& budget) {
  std::vector<YAML::Node> list;
  std::vector<std::string> keys;
  if (owner["shape"] && owner["shapes"]) r.fail(owner, key, "give either shape or shapes, not both");
  if (owner["shape"]) {
    list.push_back(owner["shape"]);
    keys.push_back(Reader::join(key, "shape"));
  } else if (owner["shapes"]) {
    const YAML::Node s = owner["shapes"];
    if (!s.IsSequence() || s.size() == 0) r.fail(s, Reader::join(key, "shapes"), "expected a non-empty list of shapes");
    for (std::size_t i = 0; i < s.size(); ++i) {
      list.push_back(s[i]);
      keys.push_back(Reader::join(key, "shapes[" + std::to_string(i) + "]"));
    }
  } else {
    r.fail(owner, key, "missing 'shape' or 'shapes'");
  }
  std::vector<Geometry> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node& n = list[i];
    const std::string& k = keys[i];
    r.checkKeys(n, k, {"type", "size", "radius", "length", "file", "scale", "pose", "color"});
    Geometry g;
    const std::string type = r.string(r.required(n, k, "type"), k + ".type");
    auto positive = [&](double v, const YAML::Node& at, const std::string& kk) {
      if (!(v > 0)) r.fail(at, kk, "must be positive");
      return v;
    };
    if (type == "box") {
      g.shape.type = Shape::Type::Box;
      g.shape.size = r.vec3(r.required(n, k, "size"), k + ".size");
      for (int a = 0; a < 3; ++a) positive(g.shape.size[a], n["size"], k + ".size");
    } else if (type == "cylinder") {
      g.shape.type = Shape::Type::Cylinder;
      g.shape.radius = positive(r.number(r.required(n, k, "radius"), k + ".radius"), n["radius"], k + ".radius");
      g.shape.length = positive(r.number(r.required(n, k, "length"), k + ".length"), n["length"], k + ".length");
    } else if (type == "sphere") {
      g.shape.type = Shape::Type::Sphere;
      g.shape.radius = positive(r.number(r.required(n, k, "radius"), k + ".radius"), n["radius"], k + ".radius");
    } else if (type == "mesh") {
      g.shape.type = Shape::Type::Mesh;
      MeshLoadOptions mo = meshOptions;
      if (n["scale"]) mo.scale = r.vec3(n["scale"], k + ".scale");
      const std::string file = r.string(r.required(n, k, "file"), k + ".file");
      try {
        g.shape.mesh = loadMesh(resolver.resolve(file, r.file()), mo);
      } catch (const LoadError& e) {
        r.fail(n["file"], k + ".file", e.reason() + (e.file() != r.file() ? " [" + e.file() + "]" : ""));
      }
    } else {
      r.fail(n["type"], k + ".type", "unknown shape type '" + type + "' (box, cylinder, sphere, mesh)");
    }
    g.origin = r.pose(n["pose"], k + ".pose");
    if (n["color"]) {
      VectorX c = r.vector(n["color"], k + ".color");
      if (c.size() != 3 && c.size() != 4) r.fail(n["color"], k + ".color", "expected [r, g, b] or [r, g, b, a]");
      g.rgba = Eigen::Vector4d(c[0], c[1], c[2], c.size() == 4 ? c[3] : 1.0);
    }
    if (++budget.shapes > ShapeBudget::kMaxShapes)
      r.fail(n, k, "the scene has more than " + std::to_string(ShapeBudget::kMaxShapes) + " shapes (YAML aliases repeat lists)");
    if (g.shape.mesh && (budget.triangles += g.shape.mesh->triangles.size()) > ShapeBudget::kMaxTriangles)
      r.fail(n, k, "the scene's meshes have more than " + std::to_string(ShapeBudget::kMaxTriangles) + " triangles");
    out.push_back(g);
  }
  return out;
}

VirtualChain readChain(const Reader& r, const YAML::Node& n, const std::string& key) {
  VirtualChain chain;
  chain.origin = r.pose(n["origin"], key + ".origin");
  chain.frame = r.pose(n["frame"], key + ".frame");
  if (n["joints"]) {
    const YAML::Node js = n["joints"];
    if (!js.IsSequence()) r.fail(js, key + ".joints", "expected a list of virtual joints");
    for (std::size_t i = 0; i < js.size(); ++i) {
      const std::string k = key + ".joints[" + std::to_string(i) + "]";
      r.checkKeys(js[i], k, {"name", "type", "axis", "range"});
      VirtualJoint j;
      j.name = js[i]["name"] ? r.string(js[i]["name"], k + ".name") : "p" + std::to_string(i);
      const std::string type = r.string(r.required(js[i], k, "type"), k + ".type");
      if (type == "translation") j.type = VirtualJoint::Type::Translation;
      else if (type == "rotation") j.type = VirtualJoint::Type::Rotation;
      else r.fail(js[i]["type"], k + ".type", "unknown virtual joint type '" + type + "' (translation, rotation)");
      j.axis = r.vec3(r.required(js[i], k, "axis"), k + ".axis");
      if (j.axis.norm() < 1e-9) r.fail(js[i]["axis"], k + ".axis", "zero axis");
      j.axis.normalize();
      if (js[i]["range"]) {
        Eigen::Vector2d rg = r.range(js[i]["range"], k + ".range");
        j.lower = rg[0];
        j.upper = rg[1];
      } else if (j.type == VirtualJoint::Type::Rotation) {
        j.lower = -kPi;
        j.upper = kPi;
      } else {
        j.lower = -std::numeric_limits<double>::infinity();  // placements clip to the face below
        j.upper = std::numeric_limits<double>::infinity();
      }
      chain.joints.push_back(j);
    }
  }
  return chain;
}

ManipulationState readState(const Reader& r, const YAML::Node& n, const std::string& key, const Scene& s) {
  r.checkKeys(n, key, {"robot", "placement", "grasp"});
  ManipulationState st;
  st.robot = r.vector(r.required(n, key, "robot"), key + ".robot");
  if (st.robot.size() != s.robot.dof())
    r.fail(n["robot"], key + ".robot",
           "expected " + std::to_string(s.robot.dof()) + " joint values (robot DoF), got " + std::to_string(st.robot.size()));
  if (!s.robot.withinBounds(st.robot, 1e-6)) {
    for (int i = 0; i < s.robot.dof(); ++i) {
      const auto& v = s.robot.variables()[i];
      if (!v.continuous && (st.robot[i] < v.lower - 1e-6 || st.robot[i] > v.upper + 1e-6))
        r.fail(n["robot"], key + ".robot", "joint '" + v.name + "' = " + Reader::fmt(st.robot[i]) + " outside its limits [" +
                                               Reader::fmt(v.lower) + ", " + Reader::fmt(v.upper) + "]");
    }
  }
  if (n["placement"] && n["grasp"]) r.fail(n, key, "give either placement or grasp, not both");
  const bool placed = static_cast<bool>(n["placement"]);
  if (!placed && !n["grasp"]) r.fail(n, key, "missing 'placement' or 'grasp'");
  const std::string k = key + (placed ? ".placement" : ".grasp");
  const YAML::Node d = placed ? n["placement"] : n["grasp"];
  r.checkKeys(d, k, {"domain", "params"});
  const std::string dom = r.string(r.required(d, k, "domain"), k + ".domain");
  st.mode = placed ? ManipulationState::Mode::Placed : ManipulationState::Mode::Grasped;
  st.domain = placed ? s.placementIndex(dom) : s.graspIndex(dom);
  if (st.domain < 0) r.fail(d["domain"], k + ".domain", "unknown " + std::string(placed ? "placement" : "grasp") + " domain '" + dom + "'");
  const VirtualChain& chain = placed ? s.placements[st.domain].chain : s.grasps[st.domain].chain;
  st.params = d["params"] ? r.vector(d["params"], k + ".params") : VectorX();
  if (st.params.size() != chain.dimension())
    r.fail(d, k + ".params", "domain '" + dom + "' has " + std::to_string(chain.dimension()) + " parameters, got " +
                                 std::to_string(st.params.size()));
  if (!chain.contains(st.params, 1e-9)) r.fail(d["params"], k + ".params", "parameters outside the domain's ranges");
  return st;
}

void readSrdf(const std::string& path, Scene& s) {
  // tinyxml2 reads the whole file into memory first: refuse a huge one before it does.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && st.st_size > (64 << 20))
    throw LoadError(path, 0, "SRDF file is " + std::to_string(st.st_size >> 20) + " MiB, above the 64 MiB limit");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw LoadError(path, doc.ErrorLineNum(), std::string("cannot read SRDF: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw LoadError(path, 0, "SRDF has no <robot> element");
  for (auto* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !b) throw LoadError(path, e->GetLineNum(), "<disable_collisions> needs link1 and link2");
    int ia = s.robot.linkIndex(a), ib = s.robot.linkIndex(b);
    // SRDFs often list links of a larger robot description; unknown links are harmless there.
    if (ia < 0 || ib < 0) {
      s.warnings.push_back(path + ":" + std::to_string(e->GetLineNum()) + ": disable_collisions names unknown link '" +
                           std::string(ia < 0 ? a : b) + "', ignored");
      continue;
    }
    s.disabledPairs.emplace_back(std::min(ia, ib), std::max(ia, ib));
  }
}

}  // namespace

namespace {
std::shared_ptr<const Scene> readScene(const std::string& path, const SceneLoadOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw LoadError(path, 0, "scene file not found");
  if (!S_ISREG(st.st_mode)) throw LoadError(path, 0, "scene path is not a regular file");
  if (st.st_size > (16 << 20)) throw LoadError(path, 0, "scene file larger than 16 MiB");
  Reader r(path);
  // Read at most the limit: stat() says nothing of /proc-like files (size 0, then any amount).
  std::string text;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw LoadError(path, 0, "cannot open scene file");
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      text.append(buffer, static_cast<std::size_t>(in.gcount()));
      if (text.size() > (16u << 20)) throw LoadError(path, 0, "scene file larger than 16 MiB");
    }
    if (in.bad()) throw LoadError(path, 0, "cannot read scene file (read error)");
  } catch (const std::ios_base::failure& e) {
    throw LoadError(path, 0, std::string("cannot read scene file: ") + e.what());
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw LoadError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw LoadError(path, 0, std::string("cannot read YAML: ") + e.what());
  }
  if (!root.IsMap()) throw LoadError(path, 0, "a scene file is a YAML mapping (robot, obstacles, object, ...)");
  r.checkKeys(root, "", {"name", "package_path", "robot", "obstacles", "object", "grasps", "placements", "start", "goal",
                         "planner"});

  auto scene = std::make_shared<Scene>();
  Scene& s = *scene;
  s.path = path;
  s.name = root["name"] ? r.string(root["name"], "name") : path;

  PathResolver resolver;
  resolver.baseDir = dirOf(path);
  if (root["package_path"]) {
    for (auto& p : r.strings(root["package_path"], "package_path"))
      resolver.packagePath.push_back(p.empty() || p[0] == '/' || p.find('=') != std::string::npos ? p : resolver.baseDir + "/" + p);
  }
  for (const auto& p : options.packagePath) resolver.packagePath.push_back(p);
  if (const char* env = std::getenv("REGRASP_PACKAGE_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) resolver.packagePath.push_back(item);
  }

  // Robot.
  const YAML::Node rn = r.required(root, "", "robot");
  r.checkKeys(rn, "robot", {"urdf", "srdf", "base", "planar_base", "end_effector", "tool", "gripper_links",
                            "passive_joints", "disable_collisions", "joint_limits", "link_shapes", "convex_hulls", "stow"});
  const std::string urdfKey = r.string(r.required(rn, "robot", "urdf"), "robot.urdf");
  RobotLoadOptions ro;
  ro.resolver = resolver;
  ro.loadVisualMeshes = options.loadVisualMeshes;
  std::string urdfPath;
  try {
    urdfPath = resolver.resolve(urdfKey, path);
  } catch (const LoadError& e) {
    r.fail(rn["urdf"], "robot.urdf", e.reason());
  }
  ro.resolver.baseDir = dirOf(urdfPath);
  s.robot = RobotModel::fromUrdfFile(urdfPath, ro);
  for (const auto& w : s.robot.warnings()) s.warnings.push_back(w);
  if (rn["planar_base"]) {
    const YAML::Node pb = rn["planar_base"];
    r.checkKeys(pb, "robot.planar_base", {"x", "y"});
    Eigen::Vector2d x = r.range(r.required(pb, "robot.planar_base", "x"), "robot.planar_base.x");
    Eigen::Vector2d y = r.range(r.required(pb, "robot.planar_base", "y"), "robot.planar_base.y");
    s.robot.addPlanarBase(x[0], x[1], y[0], y[1]);
  }
  if (rn["joint_limits"]) {
    // Task limits narrow the URDF's: keep an arm on the IK branches the task needs.
    const YAML::Node jl = rn["joint_limits"];
    if (!jl.IsMap()) r.fail(jl, "robot.joint_limits", "expected a mapping joint: [lower, upper]");
    for (const auto& kv : jl) {
      const std::string name = r.keyName(kv.first, "robot.joint_limits");
      const std::string key = "robot.joint_limits." + name;
      const int v = s.robot.variableIndex(name);
      if (v < 0) r.fail(kv.first, key, "unknown joint variable '" + name + "' in " + urdfPath);
      const Eigen::Vector2d range = r.range(kv.second, key);
      const Variable& var = s.robot.variables()[v];
      const double lo = var.continuous ? range[0] : std::max(range[0], var.lower);
      const double hi = var.continuous ? range[1] : std::min(range[1], var.upper);
      if (!(lo <= hi))
        r.fail(kv.second, key, "does not overlap the URDF limits [" + Reader::fmt(var.lower) + ", " + Reader::fmt(var.upper) + "]");
      s.robot.setBounds(v, lo, hi);
    }
  }
  if (rn["stow"]) {
    // Read after joint_limits: a stowed value must lie within the task's bounds.
    const YAML::Node st = rn["stow"];
    if (!st.IsMap() || st.size() == 0) r.fail(st, "robot.stow", "expected a non-empty mapping joint: value");
    for (const auto& kv : st) {
      const std::string name = r.keyName(kv.first, "robot.stow");
      const std::string key = "robot.stow." + name;
      const int v = s.robot.variableIndex(name);
      if (v < 0) r.fail(kv.first, key, "unknown joint variable '" + name + "' in " + urdfPath);
      const double x = r.number(kv.second, key);
      const Variable& var = s.robot.variables()[v];
      if (!var.continuous && (x < var.lower || x > var.upper))
        r.fail(kv.second, key, Reader::fmt(x) + " is outside the joint's limits [" + Reader::fmt(var.lower) + ", " + Reader::fmt(var.upper) + "]");
      s.stow.emplace_back(v, x);
    }
  }
  s.robotBase = r.pose(rn["base"], "robot.base");
  const std::string ee = r.string(r.required(rn, "robot", "end_effector"), "robot.end_effector");
  s.endEffector = s.robot.linkIndex(ee);
  if (s.endEffector < 0) r.fail(rn["end_effector"], "robot.end_effector", "unknown link '" + ee + "' in " + urdfPath);
  s.tool = r.pose(rn["tool"], "robot.tool");
  if (rn["gripper_links"]) {
    for (const auto& l : r.strings(rn["gripper_links"], "robot.gripper_links")) {
      int li = s.robot.linkIndex(l);
      if (li < 0) r.fail(rn["gripper_links"], "robot.gripper_links", "unknown link '" + l + "' in " + urdfPath);
      s.gripperLinks.push_back(li);
    }
  }
  if (rn["srdf"]) {
    const std::string srdfKey = r.string(rn["srdf"], "robot.srdf");
    std::string srdfPath;
    try {
      srdfPath = resolver.resolve(srdfKey, path);
    } catch (const LoadError& e) {
      r.fail(rn["srdf"], "robot.srdf", e.reason());
    }
    readSrdf(srdfPath, s);
  }
  if (rn["disable_collisions"]) {
    const YAML::Node dc = rn["disable_collisions"];
    if (!dc.IsSequence()) r.fail(dc, "robot.disable_collisions", "expected a list of [link, link] pairs");
    for (std::size_t i = 0; i < dc.size(); ++i) {
      auto names = r.strings(dc[i], "robot.disable_collisions[" + std::to_string(i) + "]");
      if (names.size() != 2) r.fail(dc[i], "robot.disable_collisions", "expected a pair of link names");
      int a = s.robot.linkIndex(names[0]), b = s.robot.linkIndex(names[1]);
      if (a < 0 || b < 0) r.fail(dc[i], "robot.disable_collisions", "unknown link '" + (a < 0 ? names[0] : names[1]) + "'");
      s.disabledPairs.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  // Passive joints close the chain by IK: by default the last six variables to the end effector.
  const std::vector<int> chain = s.robot.chainVariables(s.endEffector);
  if (rn["passive_joints"]) {
    for (const auto& jn : r.strings(rn["passive_joints"], "robot.passive_joints")) {
      int v = s.robot.variableIndex(jn);
      if (v < 0) r.fail(rn["passive_joints"], "robot.passive_joints", "unknown joint variable '" + jn + "'");
      if (std::find(chain.begin(), chain.end(), v) == chain.end())
        r.fail(rn["passive_joints"], "robot.passive_joints", "'" + jn + "' does not move the end effector");
      s.passiveVariables.push_back(v);
    }
  } else {
    const std::size_t n = std::min<std::size_t>(6, chain.size());
    s.passiveVariables.assign(chain.end() - static_cast<std::ptrdiff_t>(n), chain.end());
  }
  for (int v : chain)
    if (std::find(s.passiveVariables.begin(), s.passiveVariables.end(), v) == s.passiveVariables.end())
      s.activeVariables.push_back(v);

  // Obstacles.
  ShapeBudget budget;
  if (root["obstacles"]) {
    const YAML::Node on = root["obstacles"];
    if (!on.IsSequence()) r.fail(on, "obstacles", "expected a list of obstacles");
    for (std::size_t i = 0; i < on.size(); ++i) {
      const std::string k = "obstacles[" + std::to_string(i) + "]";
      r.checkKeys(on[i], k, {"name", "pose", "shape", "shapes"});
      Obstacle o;
      o.name = on[i]["name"] ? r.string(on[i]["name"], k + ".name") : "obstacle" + std::to_string(i);
      if (s.obstacleIndex(o.name) >= 0) r.fail(on[i]["name"], k + ".name", "duplicate obstacle name '" + o.name + "'");
      o.pose = r.pose(on[i]["pose"], k + ".pose");
      o.geometries = readShapes(r, on[i], k, resolver, {}, budget);
      s.obstacles.push_back(std::move(o));
    }
  }

  // Convex hulls trade exactness (never a missed contact, some false ones) for speed: `true` for
  // every link, a list of links, or link: [nx, ny, nz] to cut a concave link into grid cells.
  if (rn["convex_hulls"]) {
    const YAML::Node ch = rn["convex_hulls"];
    const std::string key = "robot.convex_hulls";
    auto link = [&](const YAML::Node& at, const std::string& l) {
      const int li = s.robot.linkIndex(l);
      if (li < 0) r.fail(at, key, "unknown link '" + l + "' in " + urdfPath);
      return li;
    };
    if (ch.IsSequence()) {
      for (std::size_t i = 0; i < ch.size(); ++i) s.convexHulls.push_back({link(ch[i], r.string(ch[i], key + "[" + std::to_string(i) + "]"))});
    } else if (ch.IsMap()) {
      for (const auto& kv : ch) {
        const std::string name = r.keyName(kv.first, key);
        ConvexHullSpec spec{link(kv.first, name)};
        const VectorX g = r.vector(kv.second, key + "." + name, 3);
        for (int a = 0; a < 3; ++a) {
          if (g[a] != std::floor(g[a]) || g[a] < 1 || g[a] > 16) r.fail(kv.second, key + "." + name, "grid cells per axis: integers 1 to 16");
          spec.grid[static_cast<std::size_t>(a)] = static_cast<int>(g[a]);
        }
        s.convexHulls.push_back(spec);
      }
    } else if (r.boolean(ch, key)) {
      for (std::size_t li = 0; li < s.robot.links().size(); ++li) s.convexHulls.push_back({static_cast<int>(li)});
    }
  }
  // Shapes fixed to robot links: a gripper the URDF lacks, a tool, a camera.
  if (rn["link_shapes"]) {
    const YAML::Node ls = rn["link_shapes"];
    if (!ls.IsSequence()) r.fail(ls, "robot.link_shapes", "expected a list of {link, shape | shapes}");
    for (std::size_t i = 0; i < ls.size(); ++i) {
      const std::string k = "robot.link_shapes[" + std::to_string(i) + "]";
      r.checkKeys(ls[i], k, {"link", "shape", "shapes"});
      const std::string link = r.string(r.required(ls[i], k, "link"), k + ".link");
      const int li = s.robot.linkIndex(link);
      if (li < 0) r.fail(ls[i]["link"], k + ".link", "unknown link '" + link + "' in " + urdfPath);
      for (auto& g : readShapes(r, ls[i], k, resolver, {}, budget)) s.linkGeometries.push_back({li, std::move(g)});
    }
  }

  // Object.
  const YAML::Node obn = r.required(root, "", "object");
  r.checkKeys(obn, "object", {"name", "shape", "shapes"});
  s.object.name = obn["name"] ? r.string(obn["name"], "object.name") : "object";
  s.object.geometries = readShapes(r, obn, "object", resolver, {}, budget);

  // Grasp domains.
  const YAML::Node gn = r.required(root, "", "grasps");
  if (!gn.IsSequence() || gn.size() == 0) r.fail(gn, "grasps", "expected a non-empty list of grasp domains");
  for (std::size_t i = 0; i < gn.size(); ++i) {
    const std::string k = "grasps[" + std::to_string(i) + "]";
    r.checkKeys(gn[i], k, {"name", "origin", "frame", "joints", "approach"});
    GraspDomain g;
    g.name = gn[i]["name"] ? r.string(gn[i]["name"], k + ".name") : "grasp" + std::to_string(i);
    if (s.graspIndex(g.name) >= 0) r.fail(gn[i]["name"], k + ".name", "duplicate grasp domain name");
    g.chain = readChain(r, gn[i], k);
    for (std::size_t j = 0; j < g.chain.joints.size(); ++j)
      if (!std::isfinite(g.chain.joints[j].lower))
        r.fail(gn[i]["joints"][j], k + ".joints[" + std::to_string(j) + "].range", "a translation of a grasp needs a range");
    if (gn[i]["approach"]) {
      g.approach = r.number(gn[i]["approach"], k + ".approach");
      if (g.approach < 0) r.fail(gn[i]["approach"], k + ".approach", "must be >= 0");
    }
    s.grasps.push_back(std::move(g));
  }

  // Placement domains.
  const YAML::Node pn = r.required(root, "", "placements");
  if (!pn.IsSequence() || pn.size() == 0) r.fail(pn, "placements", "expected a non-empty list of placement domains");
  for (std::size_t i = 0; i < pn.size(); ++i) {
    const std::string k = "placements[" + std::to_string(i) + "]";
    r.checkKeys(pn[i], k, {"name", "support", "surface", "frame", "joints", "clearance"});
    PlacementDomain p;
    p.name = pn[i]["name"] ? r.string(pn[i]["name"], k + ".name") : "placement" + std::to_string(i);
    if (s.placementIndex(p.name) >= 0) r.fail(pn[i]["name"], k + ".name", "duplicate placement domain name");
    if (pn[i]["support"]) {
      p.support = r.string(pn[i]["support"], k + ".support");
      if (s.obstacleIndex(p.support) < 0) r.fail(pn[i]["support"], k + ".support", "unknown obstacle '" + p.support + "'");
    }
    const YAML::Node sf = r.required(pn[i], k, "surface");
    r.checkKeys(sf, k + ".surface", {"pose", "size"});
    p.surface = r.pose(sf["pose"], k + ".surface.pose");
    if (!p.support.empty()) p.surface = s.obstacles[s.obstacleIndex(p.support)].pose * p.surface;
    VectorX size = r.vector(r.required(sf, k + ".surface", "size"), k + ".surface.size", 2);
    if (!(size[0] >= 0 && size[1] >= 0)) r.fail(sf["size"], k + ".surface.size", "must be >= 0");
    p.surfaceSize = Eigen::Vector2d(size[0], size[1]);
    YAML::Node chainNode = pn[i];
    p.chain = readChain(r, chainNode, k);
    if (pn[i]["clearance"]) {
      p.clearance = r.number(pn[i]["clearance"], k + ".clearance");
      if (p.clearance < 0) r.fail(pn[i]["clearance"], k + ".clearance", "must be >= 0");
    }
    // Translations along the face axes stay on the face.
    for (std::size_t j = 0; j < p.chain.joints.size(); ++j) {
      VirtualJoint& vj = p.chain.joints[j];
      if (vj.type != VirtualJoint::Type::Translation) continue;
      for (int a = 0; a < 2; ++a) {
        if (std::abs(std::abs(vj.axis[a]) - 1.0) < 1e-9) {
          const double half = 0.5 * p.surfaceSize[a];
          vj.lower = std::max(vj.lower, -half);
          vj.upper = std::min(vj.upper, half);
        }
      }
      if (!std::isfinite(vj.lower) || !std::isfinite(vj.upper))
        r.fail(pn[i]["joints"][j], k + ".joints[" + std::to_string(j) + "]", "a translation off the face axes needs a range");
      if (!(vj.lower <= vj.upper))
        r.fail(pn[i]["joints"][j], k + ".joints[" + std::to_string(j) + "].range", "empty once clipped to the support face");
    }
    s.placements.push_back(std::move(p));
  }

  s.start = readState(r, r.required(root, "", "start"), "start", s);
  s.goal = readState(r, r.required(root, "", "goal"), "goal", s);

  if (root["planner"]) {
    const YAML::Node pl = root["planner"];
    if (!pl.IsMap()) r.fail(pl, "planner", "expected a mapping of planner parameters");
    for (const auto& kv : pl) {
      const std::string name = r.keyName(kv.first, "planner");
      const ParameterDecl* d = findParameter(name);
      if (!d) {
        std::string list;
        for (const auto& p : plannerParameters()) list += (list.empty() ? "" : ", ") + p.name;
        r.fail(kv.first, "planner." + name, "unknown planner parameter (known: " + list + ")");
      }
      try {
        double value = 0.0;
        if (d->kind == ParameterDecl::Kind::Switch) {
          const std::string text = kv.second.IsScalar() ? kv.second.Scalar() : "";
          const std::optional<double> on = parseSwitch(text);
          if (!on) r.fail(kv.second, "planner." + name, "expected true, false, 1 or 0, got '" + text + "'");
          value = *on;
        } else {
          value = r.number(kv.second, "planner." + name);
        }
        setParameter(s.planner, *d, value);
      } catch (const std::invalid_argument& e) {
        r.fail(kv.second, "planner." + name, e.what());
      }
    }
  }
  return scene;
}
}  // namespace

std::shared_ptr<const Scene> loadScene(const std::string& path, const SceneLoadOptions& options) {
  try {
    return readScene(path, options);
  } catch (const YAML::Exception& e) {
    // What the typed reader above does not foresee is still bad input, at its place in the file.
    throw LoadError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "unexpected YAML: " + e.msg);
  }
}

}  // namespace regrasp
