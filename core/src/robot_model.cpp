#include "regrasp/robot_model.h"

#include <console_bridge/console.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "regrasp/error.h"

namespace regrasp {

namespace {

bool fileExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string joinPath(const std::string& dir, const std::string& rest) {
  if (dir.empty() || (!rest.empty() && rest[0] == '/')) return rest;
  return dir.back() == '/' ? dir + rest : dir + "/" + rest;
}

std::string dirName(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

Pose toPose(const urdf::Pose& p) {
  Pose t = Pose::Identity();
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return t;
}

// The joint graph of a URDF, checked on the XML before urdfdom sees it: urdfdom links its tree
// before checking it (a loop of joints then keeps itself alive: a leak), and a deep chain would
// exhaust the stack of any recursive walk (urdfdom's destructor, the model walk below).
void checkJointTree(const tinyxml2::XMLDocument& doc, const std::string& sourceName) {
  constexpr int kMaxLinks = 1000;  // real robots have tens to a few hundred
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;  // urdfdom says what is missing
  int links = 0;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    if (++links > kMaxLinks)
      throw LoadError(sourceName, l->GetLineNum(), "more than " + std::to_string(kMaxLinks) + " links");
  struct Parent {
    std::string link, joint;
  };
  std::map<std::string, Parent> parentOf;  // child link -> its parent link and joint
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* p = j->FirstChildElement("parent");
    const tinyxml2::XMLElement* c = j->FirstChildElement("child");
    const char* parent = p ? p->Attribute("link") : nullptr;
    const char* child = c ? c->Attribute("link") : nullptr;
    const std::string name = j->Attribute("name") ? j->Attribute("name") : "";
    if (!parent || !child) continue;  // urdfdom reports it
    if (std::string(parent) == child)
      throw LoadError(sourceName, j->GetLineNum(), "joint '" + name + "': link '" + child + "' is its own parent");
    const auto [it, fresh] = parentOf.emplace(child, Parent{parent, name});
    if (!fresh)
      throw LoadError(sourceName, j->GetLineNum(), "link '" + std::string(child) + "' is the child of two joints, '" +
                                                       it->second.joint + "' and '" + name + "': a URDF is a tree");
  }
  // Follow each link's parents up to a root; a link met again on the same walk closes a loop.
  std::map<std::string, int> seen;  // 1: on the current walk, 2: leads to a root
  for (const auto& entry : parentOf) {
    std::vector<std::string> walk;
    std::string link = entry.first;
    for (auto it = parentOf.find(link); it != parentOf.end() && seen[link] == 0; it = parentOf.find(link)) {
      seen[link] = 1;
      walk.push_back(link);
      link = it->second.link;
    }
    if (seen[link] == 1)
      throw LoadError(sourceName, 0, "the joints above link '" + link + "' form a loop (joint '" + parentOf.at(link).joint +
                                         "'): a URDF is a tree");
    for (const auto& w : walk) seen[w] = 2;
  }
  // Mimic joints that end up mimicking themselves have no value at all (kinematics would find
  // out only when it first runs).
  std::map<std::string, std::pair<std::string, int>> mimics;  // joint -> (joint it mimics, line)
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* m = j->FirstChildElement("mimic");
    if (m && j->Attribute("name") && m->Attribute("joint")) mimics[j->Attribute("name")] = {m->Attribute("joint"), j->GetLineNum()};
  }
  for (const auto& entry : mimics) {
    std::string joint = entry.first;
    for (std::size_t steps = 0; mimics.count(joint); ++steps) {
      if (steps > mimics.size())
        throw LoadError(sourceName, entry.second.second, "joint '" + entry.first + "' mimics itself through a loop of mimic joints");
      joint = mimics.at(joint).first;
    }
  }
}

}  // namespace

std::string PathResolver::resolve(const std::string& uri, const std::string& context) const {
  const std::string pkg = "package://";
  const std::string file = "file://";
  if (uri.compare(0, pkg.size(), pkg) == 0) {
    std::string rest = uri.substr(pkg.size());
    auto slash = rest.find('/');
    std::string name = rest.substr(0, slash);
    std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (const auto& entry : packagePath) {
      // Entries are either a folder holding package folders, a package folder itself, or
      // NAME=DIR mapping one package name to its root.
      auto eq = entry.find('=');
      if (eq != std::string::npos) {
        if (entry.substr(0, eq) == name && fileExists(joinPath(entry.substr(eq + 1), inside)))
          return joinPath(entry.substr(eq + 1), inside);
        continue;
      }
      if (fileExists(joinPath(joinPath(entry, name), inside))) return joinPath(joinPath(entry, name), inside);
      if (baseName(entry) == name && fileExists(joinPath(entry, inside))) return joinPath(entry, inside);
    }
    std::string searched;
    for (const auto& e : packagePath) searched += (searched.empty() ? "" : ", ") + e;
    throw LoadError(context, 0, "cannot resolve '" + uri + "': package '" + name + "' not found in the package path [" +
                                    searched + "] (scene key robot.package_path or REGRASP_PACKAGE_PATH)");
  }
  std::string path = uri.compare(0, file.size(), file) == 0 ? uri.substr(file.size()) : joinPath(baseDir, uri);
  if (!fileExists(path)) throw LoadError(context, 0, "file not found: '" + uri + "' (resolved to " + path + ")");
  return path;
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotLoadOptions& options) {
  // A scene names its URDF: refuse a huge file before reading it, and read at most the limit,
  // since stat() says nothing of /proc-like files (size 0, then any amount of data).
  constexpr std::size_t kMaxUrdfBytes = 64u << 20;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && static_cast<std::size_t>(st.st_size) > kMaxUrdfBytes)
    throw LoadError(path, 0, "URDF file is " + std::to_string(st.st_size >> 20) + " MiB, above the 64 MiB limit");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path, 0, "cannot open URDF file");
  std::string xml;
  try {
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      xml.append(buffer, static_cast<std::size_t>(in.gcount()));
      if (xml.size() > kMaxUrdfBytes) throw LoadError(path, 0, "URDF file is above the 64 MiB limit");
    }
  } catch (const std::ios_base::failure& e) {
    throw LoadError(path, 0, std::string("cannot read URDF file: ") + e.what());
  }
  if (in.bad()) throw LoadError(path, 0, "cannot read URDF file (read error)");
  RobotLoadOptions opts = options;
  opts.resolver.baseDir = dirName(path);
  return fromUrdfString(xml, path, opts);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& sourceName,
                                      const RobotLoadOptions& options) {
  // urdfdom reports no line numbers; tinyxml2 does, so syntax errors are found first here.
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw LoadError(sourceName, doc.ErrorLineNum(), std::string("XML syntax error: ") + doc.ErrorStr());
  checkJointTree(doc, sourceName);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw LoadError(sourceName, 0, "not a valid URDF robot (urdfdom rejected it: check links, joints and limits)");
  if (!urdf->getRoot()) throw LoadError(sourceName, 0, "URDF has no root link");
  // urdfdom links own their children (shared_ptr) and it accepts joints that close a loop (a
  // child that is an ancestor, or the link itself): cut the child lists on the way out so such a
  // model does not keep itself alive.
  struct CutChildLists {
    const urdf::ModelInterfaceSharedPtr& model;
    ~CutChildLists() {
      for (auto& link : model->links_) link.second->child_links.clear();
    }
  } cut{urdf};

  RobotModel m;
  m.name_ = urdf->getName();

  auto color = [&](const urdf::VisualSharedPtr& v) -> Eigen::Vector4d {
    if (v && v->material) {
      urdf::MaterialSharedPtr mat = v->material;
      if (auto named = urdf->getMaterial(mat->name)) mat = named;
      const auto& c = mat->color;
      if (c.r != 0 || c.g != 0 || c.b != 0 || c.a != 1) return {c.r, c.g, c.b, c.a > 0 ? c.a : 1.0};
    }
    return {0.7, 0.7, 0.72, 1.0};
  };

  auto makeGeometry = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const std::string& linkName,
                          bool visual, Geometry& out) -> bool {
    out.origin = toPose(origin);
    if (!g) return false;
    switch (g->type) {
      case urdf::Geometry::SPHERE: {
        auto s = std::static_pointer_cast<urdf::Sphere>(g);
        out.shape.type = Shape::Type::Sphere;
        out.shape.radius = s->radius;
        break;
      }
      case urdf::Geometry::BOX: {
        auto b = std::static_pointer_cast<urdf::Box>(g);
        out.shape.type = Shape::Type::Box;
        out.shape.size = Vec3(b->dim.x, b->dim.y, b->dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        auto c = std::static_pointer_cast<urdf::Cylinder>(g);
        out.shape.type = Shape::Type::Cylinder;
        out.shape.radius = c->radius;
        out.shape.length = c->length;
        break;
      }
      case urdf::Geometry::MESH: {
        auto mg = std::static_pointer_cast<urdf::Mesh>(g);
        out.shape.type = Shape::Type::Mesh;
        MeshLoadOptions mo = options.mesh;
        mo.scale = Vec3(mg->scale.x, mg->scale.y, mg->scale.z);
        const std::string what = std::string(visual ? "visual" : "collision") + " mesh of link '" + linkName + "'";
        try {
          std::string path = options.resolver.resolve(mg->filename, sourceName);
          out.shape.mesh = loadMesh(path, mo);
        } catch (const LoadError& e) {
          if (!visual) throw LoadError(sourceName, 0, what + ": " + e.reason() + " [" + e.file() + "]");
          m.warnings_.push_back(sourceName + ": " + what + " missing (" + e.reason() + "); drawn as a placeholder");
          out.shape.type = Shape::Type::Sphere;
          out.shape.radius = 0.03;
          out.placeholder = true;
        }
        break;
      }
    }
    return true;
  };

  std::function<void(const urdf::LinkConstSharedPtr&, int)> addLink = [&](const urdf::LinkConstSharedPtr& l, int parentJoint) {
    Link link;
    link.name = l->name;
    link.parentJoint = parentJoint;
    for (const auto& c : l->collision_array) {
      Geometry g;
      if (makeGeometry(c->geometry, c->origin, l->name, false, g)) link.collision.push_back(g);
    }
    if (options.loadVisualMeshes) {
      for (const auto& v : l->visual_array) {
        Geometry g;
        if (makeGeometry(v->geometry, v->origin, l->name, true, g)) {
          g.rgba = color(v);
          link.visual.push_back(g);
        }
      }
    }
    const int index = static_cast<int>(m.links_.size());
    m.links_.push_back(std::move(link));
    m.linkByName_[l->name] = index;
    for (const auto& child : l->child_links) {
      const auto& uj = child->parent_joint;
      Joint j;
      j.name = uj->name;
      j.parentLink = index;
      j.origin = toPose(uj->parent_to_joint_origin_transform);
      j.axis = Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
      if (j.axis.norm() < 1e-12) j.axis = Vec3::UnitX();
      j.axis.normalize();
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
        case urdf::Joint::PLANAR: j.type = JointType::Planar; break;
        case urdf::Joint::FLOATING: j.type = JointType::Floating; break;
        case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
        default: throw LoadError(sourceName, 0, "joint '" + uj->name + "' has an unsupported type");
      }
      if (uj->limits) {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
      if ((j.type == JointType::Revolute || j.type == JointType::Prismatic) && !(j.lower <= j.upper))
        throw LoadError(sourceName, 0, "joint '" + uj->name + "' has an empty range [" + std::to_string(j.lower) +
                                           ", " + std::to_string(j.upper) + "]");
      if (uj->mimic) {
        j.mimicMultiplier = uj->mimic->multiplier;
        j.mimicOffset = uj->mimic->offset;
        j.mimicJoint = -2;  // resolved once every joint exists
      }
      // A link reached twice has two parent joints: the joints close a loop (walking on would
      // never end). A URDF is a tree.
      if (m.linkByName_.count(child->name))
        throw LoadError(sourceName, 0, "joint '" + uj->name + "' makes link '" + child->name +
                                           "' a child twice (a loop of joints): a URDF must be a tree");
      const int ji = static_cast<int>(m.joints_.size());
      m.joints_.push_back(j);
      m.jointByName_[j.name] = ji;
      const int childIndex = static_cast<int>(m.links_.size());
      m.joints_[ji].childLink = childIndex;
      addLink(child, ji);
      (void)childIndex;
    }
  };
  addLink(urdf->getRoot(), -1);
  for (const auto& link : urdf->links_)
    if (!m.linkByName_.count(link.first))
      throw LoadError(sourceName, 0, "link '" + link.first + "' is not connected to the root link '" + urdf->getRoot()->name +
                                         "' (its joints form a loop): a URDF must be a tree");

  // Mimic targets and variables.
  for (auto& j : m.joints_) {
    if (j.mimicJoint != -2) continue;
    auto uj = urdf->getJoint(j.name);
    auto it = m.jointByName_.find(uj->mimic->joint_name);
    if (it == m.jointByName_.end())
      throw LoadError(sourceName, 0, "joint '" + j.name + "' mimics unknown joint '" + uj->mimic->joint_name + "'");
    j.mimicJoint = it->second;
  }
  m.finalize();
  return m;
}

void RobotModel::addPlanarBase(double xmin, double xmax, double ymin, double ymax) {
  if (!links_.empty() && links_[0].parentJoint != -1) return;
  // Shift every index by one link and one joint: new root "world" + planar joint.
  for (auto& l : links_) l.parentJoint += 1;
  links_[0].parentJoint = 0;
  for (auto& j : joints_) {
    j.parentLink += 1;
    j.childLink += 1;
    if (j.mimicJoint >= 0) j.mimicJoint += 1;
  }
  Link world;
  world.name = "world";
  links_.insert(links_.begin(), world);
  Joint base;
  base.name = "base_planar";
  base.type = JointType::Planar;
  base.parentLink = 0;
  base.childLink = 1;
  base.lower = 0;
  base.upper = 0;
  joints_.insert(joints_.begin(), base);
  planarBounds_ = {xmin, xmax, ymin, ymax};
  linkByName_.clear();
  jointByName_.clear();
  for (std::size_t i = 0; i < links_.size(); ++i) linkByName_[links_[i].name] = static_cast<int>(i);
  for (std::size_t i = 0; i < joints_.size(); ++i) jointByName_[joints_[i].name] = static_cast<int>(i);
  finalize();
}

void RobotModel::setBounds(int variable, double lower, double upper) {
  Variable& v = variables_.at(static_cast<std::size_t>(variable));
  v.lower = lower;
  v.upper = upper;
  v.continuous = false;
}

void RobotModel::finalize() {
  variables_.clear();
  hasFloating_ = false;
  for (std::size_t ji = 0; ji < joints_.size(); ++ji) {
    Joint& j = joints_[ji];
    j.firstVariable = static_cast<int>(variables_.size());
    j.variableCount = 0;
    j.originTurns = turns(j.origin);
    j.principalAxis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(j.axis[k]) == 1.0 && j.axis[(k + 1) % 3] == 0.0 && j.axis[(k + 2) % 3] == 0.0) j.principalAxis = k;
    j.planeFrame = j.type == JointType::Planar
                       ? Mat3(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), j.axis).toRotationMatrix())
                       : Mat3::Identity();
    hasFloating_ = hasFloating_ || j.type == JointType::Floating;  // mimic or not, as documented
    if (j.mimicJoint >= 0 || j.type == JointType::Fixed) continue;
    auto add = [&](const std::string& n, double lo, double hi, bool cont, bool angular) {
      Variable v;
      v.name = n;
      v.lower = lo;
      v.upper = hi;
      v.continuous = cont;
      v.angular = angular;
      v.joint = static_cast<int>(ji);
      variables_.push_back(v);
      ++j.variableCount;
    };
    switch (j.type) {
      case JointType::Revolute: add(j.name, j.lower, j.upper, false, true); break;
      case JointType::Continuous: add(j.name, -kPi, kPi, true, true); break;
      case JointType::Prismatic: add(j.name, j.lower, j.upper, false, false); break;
      case JointType::Planar: {
        const bool own = ji == 0 && planarBounds_[1] > planarBounds_[0];
        add(j.name + "_x", own ? planarBounds_[0] : -10.0, own ? planarBounds_[1] : 10.0, false, false);
        add(j.name + "_y", own ? planarBounds_[2] : -10.0, own ? planarBounds_[3] : 10.0, false, false);
        add(j.name + "_yaw", -kPi, kPi, true, true);
        break;
      }
      case JointType::Floating:
        add(j.name + "_x", -10, 10, false, false);
        add(j.name + "_y", -10, 10, false, false);
        add(j.name + "_z", -10, 10, false, false);
        add(j.name + "_roll", -kPi, kPi, true, true);
        add(j.name + "_pitch", -kPi / 2, kPi / 2, false, true);
        add(j.name + "_yaw", -kPi, kPi, true, true);
        break;
      case JointType::Fixed: break;
    }
  }
  // movesWith_[link][var]: the variable's joint (or a joint mimicking it) is an ancestor.
  movesWith_.assign(links_.size(), std::vector<bool>(variables_.size(), false));
  for (std::size_t li = 0; li < links_.size(); ++li) {
    for (int ji = links_[li].parentJoint; ji >= 0; ji = links_[joints_[ji].parentLink].parentJoint) {
      const Joint& j = joints_[ji];
      const Joint& src = j.mimicJoint >= 0 ? joints_[j.mimicJoint] : j;
      for (int k = 0; k < src.variableCount; ++k) movesWith_[li][src.firstVariable + k] = true;
    }
  }
  // Variables are numbered parents-first, so these are in root-to-tip order.
  chainVariables_.assign(links_.size(), {});
  for (std::size_t li = 0; li < links_.size(); ++li)
    for (int v = 0; v < dof(); ++v)
      if (movesWith_[li][v]) chainVariables_[li].push_back(v);
}

int RobotModel::linkIndex(const std::string& n) const {
  auto it = linkByName_.find(n);
  return it == linkByName_.end() ? -1 : it->second;
}
int RobotModel::jointIndex(const std::string& n) const {
  auto it = jointByName_.find(n);
  return it == jointByName_.end() ? -1 : it->second;
}
int RobotModel::variableIndex(const std::string& n) const {
  for (std::size_t i = 0; i < variables_.size(); ++i)
    if (variables_[i].name == n) return static_cast<int>(i);
  return -1;
}

std::pair<int, double> RobotModel::mimicSource(int joint) const {
  double scale = 1.0;
  int src = joint;
  for (int depth = 0; joints_[src].mimicJoint >= 0 && depth < 16; ++depth) {
    scale *= joints_[src].mimicMultiplier;
    src = joints_[src].mimicJoint;
  }
  if (joints_[src].mimicJoint >= 0 || joints_[src].variableCount != 1) return {-1, 0.0};
  return {joints_[src].firstVariable, scale};
}

std::pair<int, double> RobotModel::drivingVariable(int joint) const {
  if (joints_[joint].mimicJoint >= 0) return mimicSource(joint);
  return {joints_[joint].firstVariable, 1.0};
}

bool RobotModel::linkMovesWith(int link, int variable) const { return movesWith_[link][variable]; }

bool RobotModel::adjacent(int a, int b) const {
  // Climb through fixed joints to the rigid group's top link, then allow one movable joint.
  auto top = [&](int l) {
    while (links_[l].parentJoint >= 0 && joints_[links_[l].parentJoint].type == JointType::Fixed)
      l = joints_[links_[l].parentJoint].parentLink;
    return l;
  };
  int ta = top(a), tb = top(b);
  if (ta == tb) return true;
  auto parentGroup = [&](int t) { return links_[t].parentJoint >= 0 ? top(joints_[links_[t].parentJoint].parentLink) : -1; };
  return parentGroup(ta) == tb || parentGroup(tb) == ta;
}

void RobotModel::enforceBounds(VectorX& q) const {
  for (int i = 0; i < dof(); ++i) {
    const Variable& v = variables_[i];
    q[i] = v.continuous ? wrapAngle(q[i]) : std::min(v.upper, std::max(v.lower, q[i]));
  }
}

bool RobotModel::withinBounds(const VectorX& q, double tol) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  for (int i = 0; i < dof(); ++i) {
    const Variable& v = variables_[i];
    if (v.continuous) continue;
    if (q[i] < v.lower - tol || q[i] > v.upper + tol) return false;
  }
  return true;
}

VectorX RobotModel::difference(const VectorX& a, const VectorX& b) const {
  VectorX d = b - a;
  for (int i = 0; i < dof(); ++i)
    if (variables_[i].continuous) d[i] = wrapAngle(d[i]);
  return d;
}

VectorX RobotModel::interpolate(const VectorX& a, const VectorX& b, double t) const {
  VectorX q = a + t * difference(a, b);
  for (int i = 0; i < dof(); ++i)
    if (variables_[i].continuous) q[i] = wrapAngle(q[i]);
  return q;
}

double RobotModel::distance(const VectorX& a, const VectorX& b) const { return difference(a, b).norm(); }

}  // namespace regrasp
