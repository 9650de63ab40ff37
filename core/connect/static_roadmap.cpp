#include "regrasp/connect/static_roadmap.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <unordered_set>

#include "regrasp/connect/rrt_connect.h"

namespace regrasp {

StaticRoadmap::StaticRoadmap(JointMetric metric, int bodies) : bodies_(bodies), index_(std::move(metric)) {}

int StaticRoadmap::addNode(const VectorX& q, const std::vector<Eigen::AlignedBox3d>& boxes) {
  if (static_cast<int>(boxes.size()) != bodies_)
    throw std::invalid_argument("StaticRoadmap::addNode: " + std::to_string(boxes.size()) + " boxes for " +
                                std::to_string(bodies_) + " bodies");
  const int id = nodeCount();
  nodes_.push_back(q);
  adjacency_.emplace_back();
  nodeBoxes_.insert(nodeBoxes_.end(), boxes.begin(), boxes.end());
  index_.add(q, id);
  return id;
}

int StaticRoadmap::findEdge(int a, int b) const {
  for (const auto& [n, e] : adjacency_[a])
    if (n == b) return e;
  return -1;
}

int StaticRoadmap::addEdge(int a, int b, const std::vector<Eigen::AlignedBox3d>& sweep, Label transit, Label carry) {
  if (a < 0 || b < 0 || a >= nodeCount() || b >= nodeCount() || a == b)
    throw std::invalid_argument("StaticRoadmap::addEdge: bad node pair " + std::to_string(a) + "-" + std::to_string(b));
  if (static_cast<int>(sweep.size()) != bodies_)
    throw std::invalid_argument("StaticRoadmap::addEdge: " + std::to_string(sweep.size()) + " boxes for " +
                                std::to_string(bodies_) + " bodies");
  if (int e = findEdge(a, b); e >= 0) return e;
  const int e = edgeCount();
  edges_.push_back({a, b, metric().distance(nodes_[a], nodes_[b]), transit, carry});
  adjacency_[a].emplace_back(b, e);
  adjacency_[b].emplace_back(a, e);
  edgeSweeps_.insert(edgeSweeps_.end(), sweep.begin(), sweep.end());
  return e;
}

void StaticRoadmap::setTransit(int e, Label transit, const std::vector<Eigen::AlignedBox3d>& sweep) {
  if (static_cast<int>(sweep.size()) != bodies_)
    throw std::invalid_argument("StaticRoadmap::setTransit: " + std::to_string(sweep.size()) + " boxes for " +
                                std::to_string(bodies_) + " bodies");
  edges_[e].transit = transit;
  std::copy(sweep.begin(), sweep.end(), edgeSweeps_.begin() + std::ptrdiff_t(e) * bodies_);
}

void StaticRoadmap::updateComponents() const {
  if (componentEdges_ == edgeCount() && static_cast<int>(parent_.size()) == nodeCount()) return;
  parent_.resize(nodeCount());
  std::iota(parent_.begin(), parent_.end(), 0);
  auto find = [&](int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  for (const Edge& e : edges_) {
    const int ra = find(e.a), rb = find(e.b);
    if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
  }
  for (int i = 0; i < nodeCount(); ++i) parent_[i] = find(i);
  componentEdges_ = edgeCount();
}

int StaticRoadmap::component(int node) const {
  updateComponents();
  return parent_[node];
}

int StaticRoadmap::componentCount() const {
  updateComponents();
  int count = 0;
  for (int i = 0; i < nodeCount(); ++i) count += parent_[i] == i;
  return count;
}

namespace {
constexpr char kMagic[8] = {'R', 'G', 'S', 'R', 'M', 'A', 'P', '3'};

template <typename T>
void put(std::ofstream& os, const T& v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool get(std::ifstream& is, T& v) {
  return static_cast<bool>(is.read(reinterpret_cast<char*>(&v), sizeof(T)));
}
void putBox(std::ofstream& os, const Eigen::AlignedBox3d& b) {
  for (int i = 0; i < 3; ++i) put(os, b.min()[i]);
  for (int i = 0; i < 3; ++i) put(os, b.max()[i]);
}
bool getBox(std::ifstream& is, Eigen::AlignedBox3d& b) {
  for (int i = 0; i < 3; ++i)
    if (!get(is, b.min()[i])) return false;
  for (int i = 0; i < 3; ++i)
    if (!get(is, b.max()[i])) return false;
  return true;
}
}  // namespace

void StaticRoadmap::save(const std::string& file, std::uint64_t key) const {
  // Written next to its final name, then renamed: a reader never sees half a file.
  const std::string tmp = file + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw std::runtime_error("cannot write roadmap cache " + tmp);
    os.write(kMagic, sizeof(kMagic));
    put(os, key);
    const std::int32_t dof = metric().dimension(), n = nodeCount(), m = edgeCount(), bodies = bodies_;
    put(os, dof);
    put(os, bodies);
    put(os, n);
    put(os, m);
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < dof; ++i) put(os, nodes_[k][i]);
      for (int i = 0; i < bodies; ++i) putBox(os, nodeBoxes(k)[i]);
    }
    for (int k = 0; k < m; ++k) {
      put(os, static_cast<std::int32_t>(edges_[k].a));
      put(os, static_cast<std::int32_t>(edges_[k].b));
      put(os, static_cast<std::uint8_t>(edges_[k].transit));
      put(os, static_cast<std::uint8_t>(edges_[k].carry));
      for (int i = 0; i < bodies; ++i) putBox(os, edgeSweep(k)[i]);
    }
    if (!os) throw std::runtime_error("cannot write roadmap cache " + tmp);
  }
  std::filesystem::rename(tmp, file);
}

std::optional<StaticRoadmap> StaticRoadmap::load(const std::string& file, std::uint64_t key, JointMetric metric,
                                                 int bodies) {
  std::ifstream is(file, std::ios::binary);
  if (!is) return std::nullopt;
  char magic[8];
  std::uint64_t storedKey = 0;
  std::int32_t dof = 0, storedBodies = 0, n = 0, m = 0;
  if (!is.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) return std::nullopt;
  if (!get(is, storedKey) || storedKey != key) return std::nullopt;
  if (!get(is, dof) || !get(is, storedBodies) || !get(is, n) || !get(is, m)) return std::nullopt;
  if (dof != metric.dimension() || storedBodies != bodies || n < 0 || m < 0) return std::nullopt;
  StaticRoadmap roadmap(std::move(metric), bodies);
  VectorX q(dof);
  std::vector<Eigen::AlignedBox3d> boxes(bodies);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < dof; ++i)
      if (!get(is, q[i])) return std::nullopt;
    for (auto& b : boxes)
      if (!getBox(is, b)) return std::nullopt;
    if (!q.allFinite()) return std::nullopt;
    roadmap.addNode(q, boxes);
  }
  for (int k = 0; k < m; ++k) {
    std::int32_t a = 0, b = 0;
    std::uint8_t transit = 0, carry = 0;
    if (!get(is, a) || !get(is, b) || !get(is, transit) || !get(is, carry) || transit > 2 || carry > 2 || a < 0 ||
        b < 0 || a >= n || b >= n || a == b)
      return std::nullopt;
    for (auto& box : boxes)
      if (!getBox(is, box)) return std::nullopt;
    roadmap.addEdge(a, b, boxes, static_cast<Label>(transit), static_cast<Label>(carry));
  }
  roadmap.index_.rebuild();
  return roadmap;
}

Eigen::AlignedBox3d worldAabb(const Pose& t, const Eigen::AlignedBox3d& local, double margin) {
  const Vec3 c = t * local.center();
  const Vec3 h = t.linear().cwiseAbs() * (0.5 * local.sizes()) + Vec3::Constant(margin);
  return {c - h, c + h};
}

void linkBodyBoxes(const CollisionWorld& world, const KinematicsData& kin, std::vector<Eigen::AlignedBox3d>& out,
                   double margin) {
  for (const auto& b : world.linkBodies) out.push_back(worldAabb(kin.linkPoses[b.owner] * b.origin, b.bounds, margin));
}

Eigen::AlignedBox3d objectAabb(const CollisionWorld& world, const Pose& objectWorld) {
  Eigen::AlignedBox3d box;  // empty
  for (const auto& b : world.objectBodies) box.extend(worldAabb(objectWorld * b.origin, b.bounds));
  return box;
}

namespace {

// Sweeps are grown by this much so rounding in the collision world's own AABBs (computed the
// same way, possibly in another order) can never make a culled pair touch.
constexpr double kSweepMargin = 1e-6;

/// The interior states of a -> b with n sub-steps, robot-only, as segmentValid walks them;
/// extends `sweep` by the link-body AABBs of each state (of those proven free without a check
/// too, from forward kinematics alone, so the sweep is the same as if all were checked).
bool robotStates(CollisionContext& ctx, const VectorX& a, const VectorX& b, int n,
                 std::vector<Eigen::AlignedBox3d>& sweep) {
  const Scene& scene = ctx.scene();
  const RobotModel& model = scene.robot;
  const CollisionWorld& world = ctx.world();
  Pose t;
  auto extend = [&](const KinematicsData& kin) {
    for (std::size_t i = 0; i < world.linkBodies.size(); ++i) {
      const auto& body = world.linkBodies[i];
      composeInto(kin.linkPoses[body.owner], body.origin, body.originTurns, t);  // as the checker places it
      sweep[i].extend(worldAabb(t, body.bounds, kSweepMargin));
    }
  };
  BisectionWalk walk(model, a, b, n);
  for (bool free = true; walk.checkNext(ctx, ObjectState::absent(), CheckScope::RobotOnly, free);) {
    if (!free) return false;
    extend(ctx.kinematics());
  }
  std::optional<KinematicsData> kin;
  for (int j = 1; j < n; ++j) {
    if (!walk.certified(j)) continue;
    if (!kin) kin.emplace(model);
    forwardKinematics(model, scene.robotBase, walk.state(j), *kin);
    extend(*kin);
  }
  return true;
}

/// Adds the interior states of `path` (node `from` ... node `to`) as nodes and its segments as
/// edges, with their boxes and sweeps.
void addPath(CollisionContext& ctx, const MotionMetric& motion, const StaticRoadmapOptions& options,
             StaticRoadmap& roadmap, int from, int to, const std::vector<VectorX>& path) {
  const CollisionWorld& world = ctx.world();
  const int bodies = static_cast<int>(world.linkBodies.size());
  std::vector<Eigen::AlignedBox3d> boxes, sweep(bodies);
  int prev = from;
  for (std::size_t k = 1; k < path.size(); ++k) {
    int next = to;
    if (k + 1 < path.size()) {
      ctx.robotValid(path[k]);  // valid (the tree holds it): run for the link poses
      boxes.clear();
      linkBodyBoxes(world, ctx.kinematics(), boxes, kSweepMargin);
      next = roadmap.addNode(path[k], boxes);
    }
    const VectorX &qa = roadmap.node(prev), &qb = roadmap.node(next);
    for (int b = 0; b < bodies; ++b) sweep[b] = roadmap.nodeBoxes(prev)[b].merged(roadmap.nodeBoxes(next)[b]);
    robotStates(ctx, qa, qb, motion.steps(qa, qb, options.step, false), sweep);
    roadmap.addEdge(prev, next, sweep);
    prev = next;
  }
}

// Each component of two nodes or more (largest first) is joined to the largest component by
// one RRT-Connect attempt between its node and the largest component's node nearest each
// other; rounds repeat while one succeeds. Single nodes are left: they are many in a cluttered
// space, and one query end links to several roadmap nodes anyway.
void connectComponents(CollisionContext& ctx, const MotionMetric& motion, const StaticRoadmapOptions& options,
                       StaticRoadmap& roadmap, std::mt19937_64& rng, const StopCondition& stop) {
  const RobotModel& model = ctx.scene().robot;
  const StateValidity state = [&](const VectorX& q) { return ctx.robotValid(q); };
  // The same states as robotStates walks, without its sweep: only the path found needs one
  // (addPath), and the forward kinematics of every certified state of every motion RRT-Connect
  // tried was 12 % of a MobM run (seed 11).
  SegmentCheck check;
  check.step = options.step;
  check.scope = CheckScope::RobotOnly;
  const EdgeValidity edge = [&](const VectorX& a, const VectorX& b) {
    return segmentValid(ctx, motion, a, b, ObjectState::absent(), check);
  };
  std::set<std::pair<int, int>> tried;  // (component's first node, largest component's first node)
  for (bool merged = true; merged && !stop();) {
    merged = false;
    std::map<int, std::vector<int>> members;
    for (int i = 0; i < roadmap.nodeCount(); ++i) members[roadmap.component(i)].push_back(i);
    std::vector<std::vector<int>> comps;
    for (auto& [rep, m] : members) comps.push_back(std::move(m));
    std::stable_sort(comps.begin(), comps.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
    for (std::size_t c = 1; c < comps.size() && comps[c].size() >= 2 && !stop(); ++c) {
      if (!tried.emplace(comps[c].front(), comps[0].front()).second) continue;
      int a = -1, b = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int x : comps[c])
        for (int y : comps[0])
          if (const double d = roadmap.metric().distance(roadmap.node(x), roadmap.node(y)); d < best) {
            best = d;
            a = x;
            b = y;
          }
      RrtConnectRequest request;
      request.start = roadmap.node(a);
      request.goal = roadmap.node(b);
      request.maxIterations = options.connectIterations;
      request.range = options.connectRange;
      const RrtConnectResult r = rrtConnect(model, request, state, edge, rng, stop);
      if (!r.solved()) continue;
      addPath(ctx, motion, options, roadmap, a, b, r.path);
      merged = true;
      break;  // the components changed: recount
    }
  }
}

}  // namespace

StaticRoadmap buildStaticRoadmap(CollisionContext& ctx, const MotionMetric& motion, const JointMetric& metric,
                                 const StaticRoadmapOptions& options, std::mt19937_64& rng,
                                 const StopCondition& stop) {
  const RobotModel& model = ctx.scene().robot;
  const CollisionWorld& world = ctx.world();
  const int bodies = static_cast<int>(world.linkBodies.size());
  StaticRoadmap roadmap(metric, bodies);
  std::vector<Eigen::AlignedBox3d> boxes;
  const long long maxSamples = static_cast<long long>(options.nodes) * options.maxSamplesPerNode;
  for (long long tries = 0; roadmap.nodeCount() < options.nodes && tries < maxSamples; ++tries) {
    if (stop()) return roadmap;
    VectorX q = sampleUniform(model, rng);
    if (roadmap.nodeCount() % 2 == 1)
      for (const auto& [v, x] : options.stow) q[v] = x;
    if (!ctx.robotValid(q)) continue;
    boxes.clear();
    linkBodyBoxes(world, ctx.kinematics(), boxes, kSweepMargin);
    roadmap.addNode(q, boxes);
  }
  std::unordered_set<long long> tested;  // a rejected pair is not tried again from its other end
  const long long n = roadmap.nodeCount();
  std::vector<Eigen::AlignedBox3d> sweep(bodies), unknown(bodies);  // unknown: empty boxes
  for (int i = 0; i < roadmap.nodeCount(); ++i) {
    for (const auto& [d, j] : roadmap.index().kNearest(roadmap.node(i), options.neighbours + 1)) {
      if (stop()) return roadmap;
      if (j == i) continue;
      const long long pair = std::min(i, j) * n + std::max(i, j);
      if (!tested.insert(pair).second) continue;
      if (options.lazy) {
        roadmap.addEdge(i, j, unknown, StaticRoadmap::Label::Unknown);
        continue;
      }
      const VectorX &qa = roadmap.node(i), &qb = roadmap.node(j);
      for (int k = 0; k < bodies; ++k) sweep[k] = roadmap.nodeBoxes(i)[k].merged(roadmap.nodeBoxes(j)[k]);
      const int nTransit = motion.steps(qa, qb, options.step, false);
      if (!robotStates(ctx, qa, qb, nTransit, sweep)) continue;
      roadmap.addEdge(i, j, sweep);
    }
  }
  // A lazy roadmap's components are what its unchecked edges would join, so it has nothing to join.
  if (options.connectIterations > 0 && !options.lazy) connectComponents(ctx, motion, options, roadmap, rng, stop);
  return roadmap;
}

bool settleTransit(StaticRoadmap& roadmap, int e, CollisionContext& ctx, const MotionMetric& motion, double step) {
  const StaticRoadmap::Edge& edge = roadmap.edge(e);
  if (edge.transit != StaticRoadmap::Label::Unknown) return edge.transit == StaticRoadmap::Label::Valid;
  const VectorX &qa = roadmap.node(edge.a), &qb = roadmap.node(edge.b);
  std::vector<Eigen::AlignedBox3d> sweep(roadmap.bodies());
  for (int k = 0; k < roadmap.bodies(); ++k) sweep[k] = roadmap.nodeBoxes(edge.a)[k].merged(roadmap.nodeBoxes(edge.b)[k]);
  const bool valid = robotStates(ctx, qa, qb, motion.steps(qa, qb, step, false), sweep);
  // An invalid edge keeps no sweep: nothing reads it, as no query may use the edge.
  roadmap.setTransit(e, valid ? StaticRoadmap::Label::Valid : StaticRoadmap::Label::Invalid,
                     valid ? sweep : std::vector<Eigen::AlignedBox3d>(roadmap.bodies()));
  return valid;
}

namespace {

/// FNV-1a, 64 bits.
struct Hasher {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ULL;
    }
  }
  template <typename T>
  void value(const T& v) { bytes(&v, sizeof(T)); }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
  void pose(const Pose& p) { bytes(p.matrix().data(), sizeof(double) * 16); }
  void vec(const VectorX& v) {
    value(static_cast<long long>(v.size()));
    bytes(v.data(), sizeof(double) * v.size());
  }
  void geometry(const Geometry& g) {
    value(static_cast<int>(g.shape.type));
    bytes(g.shape.size.data(), sizeof(double) * 3);
    value(g.shape.radius);
    value(g.shape.length);
    pose(g.origin);
    if (g.shape.mesh) {
      value(g.shape.mesh->vertices.size());
      for (const auto& v : g.shape.mesh->vertices) bytes(v.data(), sizeof(float) * 3);
      value(g.shape.mesh->triangles.size());
      for (const auto& t : g.shape.mesh->triangles) bytes(t.data(), sizeof(int) * 3);
    }
  }
};

}  // namespace

std::uint64_t staticRoadmapKey(const Scene& scene, const StaticRoadmapOptions& options, const JointMetric& metric,
                               std::uint64_t seed) {
  Hasher h;
  h.text("regrasp static roadmap v5");
  const RobotModel& robot = scene.robot;
  for (const Variable& v : robot.variables()) {
    h.text(v.name);
    h.value(v.lower);
    h.value(v.upper);
    h.value(v.continuous);
  }
  for (const Joint& j : robot.joints()) {
    h.value(static_cast<int>(j.type));
    h.value(j.parentLink);
    h.value(j.childLink);
    h.pose(j.origin);
    h.bytes(j.axis.data(), sizeof(double) * 3);
    h.value(j.mimicJoint);
    h.value(j.mimicMultiplier);
    h.value(j.mimicOffset);
  }
  for (const Link& l : robot.links()) {
    h.text(l.name);
    for (const Geometry& g : l.collision) h.geometry(g);
  }
  h.pose(scene.robotBase);
  for (const auto& [a, b] : scene.disabledPairs) {
    h.value(a);
    h.value(b);
  }
  for (const Obstacle& o : scene.obstacles) {
    h.text(o.name);
    h.pose(o.pose);
    for (const Geometry& g : o.geometries) h.geometry(g);
  }
  h.value(options.nodes);
  h.value(options.neighbours);
  h.value(options.step);
  h.value(options.maxSamplesPerNode);
  h.value(options.connectIterations);
  h.value(options.connectRange);
  h.value(options.lazy);
  for (const auto& [v, x] : options.stow) {  // none: the keys of roadmaps cached before stow existed
    h.value(v);
    h.value(x);
  }
  h.vec(metric.weights());
  h.value(seed);
  return h.h;
}

std::string staticRoadmapCachePath(const Scene& scene, std::uint64_t key) {
  if (scene.path.empty()) return {};
  const std::filesystem::path p(scene.path);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(key));
  return (p.parent_path() / (p.stem().string() + ".roadmap-" + hex + ".bin")).string();
}

}  // namespace regrasp
