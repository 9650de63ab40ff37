#include "regrasp/connect/connection_planner.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>

#include "regrasp/analytic_ik.h"
#include "regrasp/connect/validity.h"
#include "regrasp/kinematics.h"

namespace regrasp {

const char* toString(ConnectionStatus s) {
  switch (s) {
    case ConnectionStatus::Solved: return "solved";
    case ConnectionStatus::NoPath: return "no_path";
    case ConnectionStatus::Timeout: return "timeout";
    case ConnectionStatus::InvalidStart: return "invalid_start";
    case ConnectionStatus::InvalidGoal: return "invalid_goal";
    case ConnectionStatus::Aborted: return "aborted";
  }
  return "unknown";
}

namespace {

// Search costs are predicted collision-checking work, in full checks: an edge of n states
// costs n times the price of a state still to check plus kTraversal per state (so that among
// equally cheap routes the shorter wins). A query edge (a new motion) needs full checks; a
// roadmap edge needs object checks only (measured on the Cage: 0.79 us placed, 1.46 us held,
// against 2.3 and 3.4 us for a full check), or none when its swept boxes miss a resting object.
// An edge of a lazy roadmap whose robot states no query has checked yet also costs a robot-only
// check per state (the full check's 2.3 us less the object's 0.79). A blocked edge is priced
// as an RRT-Connect repair: kBlockedFactor full checks per state plus
// kRepairChecks, so the search tries detours it has not refuted before it repairs.
constexpr double kTraversal = 0.5;
constexpr double kPricePlaced = 0.35;
constexpr double kPriceHeld = 0.45;
constexpr double kPriceRobot = 0.65;
constexpr double kBlockedFactor = 3.0;
constexpr double kRepairChecks = 300.0;

enum class NodeLabel : signed char { Unknown, Valid, Invalid };
enum class EdgeLabel : signed char { Unknown, Free, Blocked, Unrepairable };

/// Lever arms with a carried object as metric weights: a joint-space distance then tracks how
/// far the robot and a held object travel, i.e. how many states a transfer check visits, so
/// roadmap neighbours are cheap to move between even when carrying (transit edges are mostly
/// labelled from their swept boxes alone).
VectorX roadmapWeights(const MotionMetric& motion) {
  VectorX w = motion.leverArms(true);
  const double floor = std::max(1e-3, 0.01 * w.maxCoeff());
  for (int i = 0; i < w.size(); ++i) w[i] = std::max(w[i], floor);
  return w;
}

}  // namespace

struct ConnectionPlanner::Impl {
  Impl(const CollisionWorld& w, const PlannerSettings& s, std::uint64_t seed)
      : world(w), settings(s), seed(seed), motion(w.scene()),
        metric(w.scene().robot, roadmapWeights(motion)),
        roadmap(metric, static_cast<int>(w.linkBodies.size())), rng(seed ^ 0x9e3779b97f4a7c15ULL) {}

  const CollisionWorld& world;
  PlannerSettings settings;
  std::uint64_t seed;
  MotionMetric motion;
  JointMetric metric;
  StaticRoadmap roadmap;
  StaticRoadmapInfo info;
  ConnectionStats stats;
  std::mt19937_64 rng;
  std::string cacheFile;
  std::vector<int> stepsTransit, stepsCarry;  // per roadmap edge: states at each resolution

  // ---- per query ----
  struct QueryEdge {
    int a, b;
    double length;
    int steps;  // at this query's resolution
  };
  const ConnectionQuery* query = nullptr;
  CollisionContext* ctx = nullptr;
  KinematicsData kin{world.scene().robot};
  // Closed-form IK for the escapes when the arm allows it (exact, and a fraction of the cost). An
  // escape moves the whole chain, so an arm on a moving base keeps the numerical IK.
  const std::optional<UrArmIk> armIk = [this]() -> std::optional<UrArmIk> {
    auto ik = settings.analyticIk ? UrArmIk::detect(world.scene().robot, world.scene().endEffector) : std::nullopt;
    return ik && ik->fixedBase() ? ik : std::nullopt;
  }();
  // Query vertices after the roadmap nodes: start, goal, the escape configurations of each,
  // and each end's escape (or the end) in the scene's stow posture (absent ones have no edges).
  static constexpr int kQueryVertices = 6;
  std::vector<VectorX> queryVertices;
  std::vector<QueryEdge> queryEdges;                        // edge id = roadmap.edgeCount() + k
  std::vector<std::vector<std::pair<int, int>>> extraAdj;   // query edges by node (size N + 2)
  std::vector<int> touched;                                 // nodes with query edges
  std::vector<NodeLabel> nodeLabel;
  std::vector<EdgeLabel> edgeLabel;
  /// Bisection progress of an edge whose label is still being established.
  struct Progress {
    BisectionWalk walk;  // the interior states segmentValid would visit
    CheckScope scope;
  };
  std::vector<Progress> progress;  // by edge, for edges in edgeLabel that started checking; the
                                   // first `progressUsed` are this query's, the rest kept for reuse
  std::size_t progressUsed = 0;
  std::vector<int> progressOf;     // edge -> index into progress, -1 none
  Eigen::AlignedBox3d objectBox;   // of a resting object (transit); empty otherwise
  bool cullByBoxes = false;
  std::vector<signed char> culledOf;  // per roadmap edge: -1 not yet known, else its swept boxes miss
  std::vector<double> heuristicOf;    // per vertex, -1 until computed
  // The roadmap edges and nodes whose entries above this query wrote, so that the next one
  // resets those alone: most queries touch a handful of the roadmap's thousands of edges.
  std::vector<int> dirtyEdges, dirtyNodes;
  int fromTraps = 0, toTraps = 0;  // this query's failed repairs trapped at each end
  int failedRepairs = 0;           // and its failed repairs of any kind
  std::vector<std::pair<int, int>> failedStretches;  // ends of this query's unrepaired stretches
  bool resetAll = true;  // the roadmap is new: every entry is reset
  VectorX arms;                       // lever arms of this query's resolution
  std::vector<char> continuous;
  ConnectionResult result;

  int startNode() const { return roadmap.nodeCount(); }
  int goalNode() const { return roadmap.nodeCount() + 1; }
  int escapeNode(int end) const { return roadmap.nodeCount() + 2 + (end == goalNode() ? 1 : 0); }
  int stowNode(int end) const { return roadmap.nodeCount() + 4 + (end == goalNode() ? 1 : 0); }
  int vertexCount() const { return roadmap.nodeCount() + kQueryVertices; }
  const VectorX& vertex(int v) const {
    return v < roadmap.nodeCount() ? roadmap.node(v) : queryVertices[v - roadmap.nodeCount()];
  }
  bool isQueryEdge(int e) const { return e >= roadmap.edgeCount(); }
  std::pair<int, int> ends(int e) const {
    if (!isQueryEdge(e)) return {roadmap.edge(e).a, roadmap.edge(e).b};
    const QueryEdge& q = queryEdges[e - roadmap.edgeCount()];
    return {q.a, q.b};
  }
  double length(int e) const {
    return isQueryEdge(e) ? queryEdges[e - roadmap.edgeCount()].length : roadmap.edge(e).length;
  }

  void addQueryEdge(int a, int b) {
    const int id = roadmap.edgeCount() + static_cast<int>(queryEdges.size());
    queryEdges.push_back({a, b, metric.distance(vertex(a), vertex(b)),
                          segmentSteps(motion, vertex(a), vertex(b), query->object, settings.stepSize)});
    edgeLabel.push_back(EdgeLabel::Unknown);
    progressOf.push_back(-1);
    for (int v : {a, b}) {
      if (extraAdj[v].empty()) touched.push_back(v);
      extraAdj[v].emplace_back(v == a ? b : a, id);
    }
  }

  void resetQuery() {
    for (int v : touched) extraAdj[v].clear();
    touched.clear();
    queryEdges.clear();
    extraAdj.resize(vertexCount());
    const auto edges = static_cast<std::size_t>(roadmap.edgeCount());
    if (resetAll) {
      nodeLabel.assign(vertexCount(), NodeLabel::Unknown);
      edgeLabel.assign(edges, EdgeLabel::Unknown);
      progressOf.assign(edges, -1);
      culledOf.assign(edges, -1);
      heuristicOf.assign(vertexCount(), -1.0);
      resetAll = false;
    } else {
      edgeLabel.resize(edges);  // drops the last query's edges
      progressOf.resize(edges);
      for (int e : dirtyEdges) {
        edgeLabel[e] = EdgeLabel::Unknown;
        progressOf[e] = -1;
        culledOf[e] = -1;
      }
      auto reset = [&](int v) {
        nodeLabel[v] = NodeLabel::Unknown;
        heuristicOf[v] = -1.0;
      };
      for (int v : dirtyNodes) reset(v);
      for (int v = roadmap.nodeCount(); v < vertexCount(); ++v) reset(v);  // the query vertices
    }
    dirtyEdges.clear();
    dirtyNodes.clear();
    fromTraps = toTraps = failedRepairs = 0;
    failedStretches.clear();
    progressUsed = 0;
    arms = motion.leverArms(query->object);
    continuous.resize(arms.size());
    for (int i = 0; i < arms.size(); ++i) continuous[i] = world.scene().robot.variables()[i].continuous;
    cullByBoxes = query->object.kind == ObjectState::Kind::Placed && roadmap.bodies() > 0;
    objectBox = cullByBoxes ? objectAabb(world, query->object.pose) : Eigen::AlignedBox3d();
  }

  /// The configuration `escapeDistance` away from q that leaves the object: the tool backed
  /// out along its own -z (approach) axis when the object rests (the query ends are grasps of
  /// it), lifted along world +z when it is held (it rests on a support at the ends). It stays on
  /// q's IK branch; nullopt when there is none within the bounds.
  std::optional<VectorX> escape(const VectorX& q) {
    const ObjectState& object = query->object;
    if (query->escapeDistance <= 0.0 || object.kind == ObjectState::Kind::Absent) return std::nullopt;
    const Scene& s = world.scene();
    forwardKinematics(s.robot, s.robotBase, q, kin);
    const Pose tool = kin.linkPoses[s.endEffector] * s.tool;
    const Pose target = object.kind == ObjectState::Kind::Placed
                            ? tool * Eigen::Translation3d(0.0, 0.0, -query->escapeDistance)
                            : Eigen::Translation3d(0.0, 0.0, query->escapeDistance) * tool;
    VectorX out = q;
    // A UR-type arm has it in closed form: the solution nearest q.
    if (armIk) {
      if (!armIk->solveNearest(s.robot, armIk->frame0(s.robotBase), s.tool, target, out)) return std::nullopt;
      return out;
    }
    IkRequest request;
    request.link = s.endEffector;
    request.tip = s.tool;
    request.target = target;
    // Any configuration about escapeDistance away serves (the route through it is checked), so
    // IK continued from q stops within 2 mm: one or two iterations.
    request.maxIterations = 50;
    request.tolerance = 2e-3;
    if (!solveIkLocal(s.robot, s.robotBase, request, out, kin, nullptr, true) || !s.robot.withinBounds(out))
      return std::nullopt;
    return out;
  }

  // The escape configurations of start and goal, linked to their end and to each other.
  void addEscapes() {
    for (int end : {startNode(), goalNode()}) {
      const int e = escapeNode(end);
      if (auto q = escape(vertex(end))) {
        queryVertices[e - roadmap.nodeCount()] = *q;
        addQueryEdge(end, e);
      } else {
        nodeLabel[e] = NodeLabel::Invalid;
      }
    }
    if (nodeLabel[escapeNode(startNode())] != NodeLabel::Invalid && nodeLabel[escapeNode(goalNode())] != NodeLabel::Invalid)
      addQueryEdge(escapeNode(startNode()), escapeNode(goalNode()));
    addStowed();
  }

  /// Each end stowed where it stands (Scene::stow, from its escape when it has one), linked to
  /// it and to the other end's: from a grasp at a wall the robot tucks its arm in place, and the
  /// roadmap's stowed layer carries it through the passage that only the stowed robot fits
  /// (MobM, seeds 1-20 at 30 s: 19 solved with the stowed vertices and layer, 7.5 s CPU at the
  /// median, against 13 in 12.3 s without).
  void addStowed() {
    const std::vector<std::pair<int, double>>& stow = world.scene().stow;
    for (int end : {startNode(), goalNode()}) {
      const int s = stowNode(end);
      if (stow.empty()) {
        nodeLabel[s] = NodeLabel::Invalid;
        continue;
      }
      const int from = nodeLabel[escapeNode(end)] == NodeLabel::Invalid ? end : escapeNode(end);
      VectorX q = vertex(from);
      for (const auto& [v, x] : stow) q[v] = x;
      queryVertices[s - roadmap.nodeCount()] = q;
      addQueryEdge(from, s);
    }
    if (!stow.empty()) addQueryEdge(stowNode(startNode()), stowNode(goalNode()));
  }

  // Start, goal, their escapes and their stowed vertices are linked to their k nearest roadmap
  // nodes; the links are checked only when the search wants them, like every other edge.
  void linkToRoadmap() {
    const int k = std::max(1, settings.staticRoadmapNeighbors);
    for (int v : {startNode(), goalNode(), escapeNode(startNode()), escapeNode(goalNode()), stowNode(startNode()),
                  stowNode(goalNode())}) {
      if (nodeLabel[v] == NodeLabel::Invalid) continue;
      for (const auto& [d, n] : roadmap.index().kNearest(vertex(v), k)) addQueryEdge(v, n);
    }
  }

  bool blocked(int e) const {
    const auto [a, b] = ends(e);
    return edgeLabel[e] == EdgeLabel::Blocked || nodeLabel[a] == NodeLabel::Invalid ||
           nodeLabel[b] == NodeLabel::Invalid;
  }
  int steps(int e) const {
    if (isQueryEdge(e)) return queryEdges[e - roadmap.edgeCount()].steps;
    return query->object.kind == ObjectState::Kind::Grasped ? stepsCarry[e] : stepsTransit[e];
  }
  /// Roadmap edge e in a transfer query: checked at the carrying resolution.
  bool carrying(int e) const { return !isQueryEdge(e) && query->object.kind == ObjectState::Kind::Grasped; }
  /// Roadmap edge e of a lazy roadmap whose robot states this query would have to check first.
  bool robotUnknown(int e) const {
    return !isQueryEdge(e) && !carrying(e) && roadmap.edge(e).transit == StaticRoadmap::Label::Unknown;
  }
  /// Price of checking one more state of unknown edge e (0 when no check will be needed).
  double price(int e) {
    if (isQueryEdge(e)) return 1.0;
    switch (query->object.kind) {
      case ObjectState::Kind::Absent: return 0.0;
      case ObjectState::Kind::Placed: return cullByBoxes && culled(e) ? 0.0 : kPricePlaced;
      case ObjectState::Kind::Grasped: return kPriceHeld;
    }
    return 1.0;
  }
  double cost(int e) {
    const EdgeLabel l = edgeLabel[e];
    // Unrepairable, or robot-invalid (an edge a lazy roadmap has found the robot alone collides
    // along is no edge at all, as an eager roadmap would not have it).
    if (l == EdgeLabel::Unrepairable || (!isQueryEdge(e) && roadmap.edge(e).transit == StaticRoadmap::Label::Invalid))
      return std::numeric_limits<double>::infinity();
    const double n = steps(e);
    if (blocked(e) || (carrying(e) && roadmap.edge(e).carry == StaticRoadmap::Label::Invalid))
      return kBlockedFactor * n + kRepairChecks;
    if (l == EdgeLabel::Free) return kTraversal * n;
    double left = n;  // states still to check, at the planning step
    if (progressOf[e] >= 0) {
      const BisectionWalk& walk = progress[progressOf[e]].walk;
      left = n * walk.unknown() / std::max(1.0, walk.steps() - 1.0);
    }
    return kTraversal * n + price(e) * left + (robotUnknown(e) ? kPriceRobot * n : 0.0);
  }
  /// Admissible A* heuristic: kTraversal per state of the fewest states any path to the goal
  /// can have (displacement bounds obey the triangle inequality). Cached per query.
  double heuristic(int v) {
    double& h = heuristicOf[v];
    if (h < 0.0) {
      dirtyNodes.push_back(v);
      const VectorX& a = vertex(v);
      const VectorX& b = vertex(goalNode());
      double bound = 0.0;  // MotionMetric::displacementBound without allocating
      for (int i = 0; i < a.size(); ++i) {
        double d = std::abs(b[i] - a[i]);
        if (continuous[i]) {
          if (d >= 2.0 * kPi) d = std::fmod(d, 2.0 * kPi);
          d = std::min(d, 2.0 * kPi - d);
        }
        bound += d * arms[i];
      }
      h = kTraversal * bound / settings.stepSize;
    }
    return h;
  }

  /// A* from start to goal over labelled costs (unknown labels count as free: lazy labelling).
  /// Fills vertices and edges of the cheapest path; false when none exists.
  bool search(std::vector<int>& vertices, std::vector<int>& edges) {
    ++result.searches;
    const int n = vertexCount();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> g(n, inf);
    std::vector<int> parentEdge(n, -1);
    std::vector<char> closed(n, 0);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    g[startNode()] = 0.0;
    open.emplace(heuristic(startNode()), startNode());
    auto relax = [&](int u, int v, int e) {
      const double c = cost(e);
      if (c == inf || g[u] + c >= g[v]) return;
      g[v] = g[u] + c;
      parentEdge[v] = e;
      open.emplace(g[v] + heuristic(v), v);
    };
    while (!open.empty()) {
      const int u = open.top().second;
      open.pop();
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == goalNode()) break;
      if (u < roadmap.nodeCount())
        for (const auto& [v, e] : roadmap.neighbours(u)) relax(u, v, e);
      for (const auto& [v, e] : extraAdj[u]) relax(u, v, e);
    }
    if (g[goalNode()] == inf) return false;
    vertices.clear();
    edges.clear();
    for (int v = goalNode(); v != startNode();) {
      const int e = parentEdge[v];
      vertices.push_back(v);
      edges.push_back(e);
      const auto [a, b] = ends(e);
      v = a == v ? b : a;
    }
    vertices.push_back(startNode());
    std::reverse(vertices.begin(), vertices.end());
    std::reverse(edges.begin(), edges.end());
    return true;
  }

  /// True when some link-body box (of a node, or swept along an edge) reaches the resting object.
  bool mayTouchObject(const Eigen::AlignedBox3d* boxes) const {
    for (int i = 0; i < roadmap.bodies(); ++i)
      if (boxes[i].intersects(objectBox)) return true;
    return false;
  }

  /// Roadmap edge e's swept boxes miss the resting object (cached per query); false while a
  /// lazy roadmap has not swept the edge yet.
  bool culled(int e) {
    if (roadmap.edge(e).transit != StaticRoadmap::Label::Valid) return false;
    signed char& c = culledOf[e];
    if (c < 0) {
      dirtyEdges.push_back(e);
      c = mayTouchObject(roadmap.edgeSweep(e)) ? 0 : 1;
    }
    return c == 1;
  }

  /// The query edge u - v, or -1.
  int queryEdgeBetween(int u, int v) const {
    for (const auto& [w, e] : extraAdj[u])
      if (w == v) return e;
    return -1;
  }
  /// A query end (start or goal) or an escape configuration is checked as an end of the motion
  /// between them, so that its certificate spares that motion the states next to it.
  bool checkedAsEnd(int end, bool escape) {
    const int e = queryEdgeBetween(end, escapeNode(end));
    if (e < 0) return ctx->valid(vertex(escape ? escapeNode(end) : end), query->object);
    if (progressOf[e] < 0) beginEdge(e);
    return progress[progressOf[e]].walk.checkEnd(*ctx, query->object, CheckScope::Full, escape);
  }
  bool endValid(int end) { return checkedAsEnd(end, false); }

  bool nodeValid(int v) {
    NodeLabel& l = nodeLabel[v];
    if (l == NodeLabel::Unknown) {
      dirtyNodes.push_back(v);
      bool free;
      if (v == stowNode(startNode()) || v == stowNode(goalNode()))  // not a roadmap node: all pairs
        free = ctx->valid(vertex(v), query->object);
      else if (v >= roadmap.nodeCount())  // an escape configuration: all pairs
        free = checkedAsEnd(v == escapeNode(startNode()) ? startNode() : goalNode(), true);
      else
        free = (cullByBoxes && !mayTouchObject(roadmap.nodeBoxes(v))) || ctx->objectValid(roadmap.node(v), query->object);
      l = free ? NodeLabel::Valid : NodeLabel::Invalid;
    }
    return l == NodeLabel::Valid;
  }

  /// Roadmap edge e's entries written by this query.
  void dirty(int e) {
    if (!isQueryEdge(e)) dirtyEdges.push_back(e);
  }

  void settle(int e, bool free) {
    dirty(e);
    edgeLabel[e] = free ? EdgeLabel::Free : EdgeLabel::Blocked;
    ++result.edgesLabelled;
    if (!free) ++result.blockedEdges;
  }

  /// Starts labelling edge e (ends known valid): settles it at once when it can (no object,
  /// swept boxes clear of a resting object, or robot-invalid at the carrying resolution), else
  /// prepares its bisection over the states segmentValid would visit.
  void beginEdge(int e) {
    const auto [a, b] = ends(e);
    const VectorX &qa = vertex(a), &qb = vertex(b);
    const ObjectState& object = query->object;
    CheckScope scope = CheckScope::Full;  // a query edge is a new motion: robot and object
    if (!isQueryEdge(e)) {
      if (robotUnknown(e)) {
        const std::uint64_t checks0 = ctx->counters.checks;
        const bool valid = settleTransit(roadmap, e, *ctx, motion, settings.stepSize);
        ++stats.lazyEdges;
        stats.lazyEdgeChecks += ctx->counters.checks - checks0;
        if (!valid) return settle(e, false);
      }
      if (object.kind == ObjectState::Kind::Absent) return settle(e, true);
      const StaticRoadmap::Label carry = roadmap.edge(e).carry;
      if (carrying(e) && carry == StaticRoadmap::Label::Invalid) return settle(e, false);
      if (cullByBoxes && culled(e)) {
        ++result.edgesCulled;
        return settle(e, true);
      }
      // Carrying states of an edge no transfer has checked yet: the robot's pairs too.
      scope = carrying(e) && carry == StaticRoadmap::Label::Unknown ? CheckScope::Full : CheckScope::ObjectOnly;
    }
    // A roadmap edge keeps the states of its kind whatever the grasp (the farthest grasp's when
    // carrying), so that its carry label, set by one transfer, holds for the states of the next.
    const int n = isQueryEdge(e) ? segmentSteps(motion, qa, qb, object, resolution(e)) : steps(e);
    dirty(e);
    progressOf[e] = static_cast<int>(progressUsed);
    if (progressUsed == progress.size()) {
      progress.push_back({BisectionWalk(world.scene().robot, qa, qb, n), scope});
    } else {
      progress[progressUsed].walk.reset(world.scene().robot, qa, qb, n);
      progress[progressUsed].scope = scope;
    }
    ++progressUsed;
  }

  /// A query edge is a new motion that ends up in the returned path unless it is refuted, so
  /// when the query wants its path valid at the validator's resolution, it is labelled there at
  /// once: a free label then needs no second pass. Roadmap edges keep the planning step (their
  /// robot part is settled there once per scene) and are re-checked only on the solution.
  double resolution(int e) const {
    return isQueryEdge(e) && query->validatorResolution ? kValidationResolution * settings.stepSize
                                                        : settings.stepSize;
  }
  /// Edge e (a -> b or b -> a), free at the planning step, is free at the validator's resolution.
  bool fineEdge(int e) {
    if (isQueryEdge(e) && query->validatorResolution) return true;  // labelled there
    const auto [a, b] = ends(e);
    return fine(vertex(a), vertex(b));
  }

  /// Checks up to `count` more states of edge e; settles it when one fails or none is left.
  void advanceEdge(int e, std::size_t count) {
    Progress& p = progress[progressOf[e]];
    const bool settlesCarry = carrying(e) && p.scope == CheckScope::Full;
    bool free = true;
    for (std::size_t k = 0; k < count && p.walk.checkNext(*ctx, query->object, p.scope, free); ++k) {
      if (!free) {
        // Blocked by the object, or by the robot alone (then for every later transfer too).
        if (settlesCarry && !ctx->robotValid(p.walk.state(p.walk.lastChecked())))
          roadmap.setCarry(e, StaticRoadmap::Label::Invalid);
        return settle(e, false);
      }
    }
    if (p.walk.unknown() == 0) {
      if (settlesCarry) roadmap.setCarry(e, StaticRoadmap::Label::Valid);
      settle(e, true);
    }
  }

  /// Labels what is unknown along a path: its nodes, then its edges coarse to fine together
  /// (the first states of every edge before the next ones of any), so that an edge blocked
  /// anywhere is found before the others are checked in full. Returns false as soon as a node
  /// or an edge turns out blocked.
  bool labelPath(const std::vector<int>& vertices, const std::vector<int>& edges) {
    const int k = static_cast<int>(edges.size());
    for (int i = 1; i < k; ++i) {
      const int v = vertices[(i % 2) ? (i + 1) / 2 : k - i / 2];  // from both ends inwards
      if (nodeLabel[v] == NodeLabel::Unknown && !nodeValid(v)) return false;
    }
    std::vector<int> pending;
    for (int i = 0; i < k; ++i) {
      const int e = edges[(i % 2) ? k - 1 - i / 2 : i / 2];
      if (edgeLabel[e] != EdgeLabel::Unknown || blocked(e)) continue;
      if (progressOf[e] < 0) beginEdge(e);
      if (edgeLabel[e] == EdgeLabel::Blocked) return false;
      if (edgeLabel[e] == EdgeLabel::Unknown) pending.push_back(e);
    }
    for (std::size_t batch = 1; !pending.empty(); batch *= 2) {
      std::vector<int> still;
      for (int e : pending) {
        advanceEdge(e, batch);
        if (edgeLabel[e] == EdgeLabel::Blocked) return false;
        if (edgeLabel[e] == EdgeLabel::Unknown) still.push_back(e);
      }
      pending.swap(still);
    }
    return true;
  }

  RrtConnectResult rrt(const VectorX& a, const VectorX& b, const StopCondition& stop) {
    ++stats.rrtCalls;
    RrtConnectRequest request;
    request.start = a;
    request.goal = b;
    request.maxIterations = query->rrtIterations > 0 ? query->rrtIterations : settings.rrtMaxIterations;
    request.range = settings.rrtRange;
    return rrtConnect(world.scene().robot, request, fullStateValidity(*ctx, query->object),
                      fullEdgeValidity(*ctx, motion, query->object, settings.stepSize), rng, stop);
  }

  /// Notes a query end as trapped when a failed RRT-Connect call rooted a tree there that never grew.
  void trapped(const RrtConnectResult& r, bool atFrom, bool atTo) {
    if (r.solved()) return;
    if (atFrom && r.startTreeNodes == 1) {
      result.fromTrapped = true;
      ++fromTraps;
    }
    if (atTo && r.goalTreeNodes == 1) {
      result.toTrapped = true;
      ++toTraps;
    }
  }
  /// The stretch u ... v lies, end to end, within query->failedStretchRadius of one this query
  /// failed to repair.
  bool nearFailedStretch(int u, int v) const {
    const double r = query->failedStretchRadius;
    if (!(r > 0.0)) return false;
    const RobotModel& model = world.scene().robot;
    auto near = [&](int x, int y) { return model.distance(vertex(x), vertex(y)) < r; };
    return std::any_of(failedStretches.begin(), failedStretches.end(), [&](const std::pair<int, int>& f) {
      return (near(u, f.first) && near(v, f.second)) || (near(u, f.second) && near(v, f.first));
    });
  }
  void unrepairable(const std::vector<int>& edges, int i, int j) {
    for (int m = i; m < j; ++m) {
      dirty(edges[m]);
      edgeLabel[edges[m]] = EdgeLabel::Unrepairable;
    }
  }
  /// The query's limits on failed repairs (trapped at one end, or of any kind) are reached.
  bool givesUp() const {
    return (query->trappedEndRepairs > 0 && std::max(fromTraps, toTraps) >= query->trappedEndRepairs) ||
           (query->failedRepairs > 0 && failedRepairs >= query->failedRepairs);
  }

  /// The motion a -> b at the path validator's resolution (half the planning step; Full scope):
  /// states a step apart can straddle a finger grazing the object as the hand backs off it, so
  /// every piece of a returned path is re-checked there (issue 4: returned paths are valid at the
  /// validator's resolution). Only the solution's pieces pay for it, not the refuted ones.
  bool fine(const VectorX& a, const VectorX& b) {
    return !query->validatorResolution || segmentValidForValidator(*ctx, motion, a, b, query->object, settings.stepSize);
  }
  bool fine(const std::vector<VectorX>& path) {
    for (std::size_t i = 1; i < path.size(); ++i)
      if (!fine(path[i - 1], path[i])) return false;
    return true;
  }

  /// The retreat - move - approach route through both ends' escape configurations, when all of
  /// it is free: the motion a grasp or a placement calls for, and away from the object.
  bool escapeRoute() {
    const int es = escapeNode(startNode()), eg = escapeNode(goalNode());
    const std::vector<int> vertices{startNode(), es, eg, goalNode()};
    const std::vector<int> edges{queryEdgeBetween(startNode(), es), queryEdgeBetween(es, eg),
                                 queryEdgeBetween(eg, goalNode())};
    if (std::find(edges.begin(), edges.end(), -1) != edges.end() || !labelPath(vertices, edges)) return false;
    // labelPath passes over edges whose labels were known before it; the route needs all free.
    if (std::any_of(edges.begin(), edges.end(), [&](int e) { return edgeLabel[e] != EdgeLabel::Free || blocked(e); }))
      return false;
    result.path = {vertex(startNode()), vertex(es), vertex(eg), vertex(goalNode())};
    result.status = ConnectionStatus::Solved;
    return true;
  }

  ConnectionStatus stopStatus(const StopCondition& stop) const {
    return stop.terminated() ? ConnectionStatus::Aborted : ConnectionStatus::Timeout;
  }

  /// The labelled-roadmap search with local repairs (Figure 8 c, d). Returns false when the
  /// roadmap offers no path at all (Figure 8 b), leaving the fallback to the caller.
  bool solveOnRoadmap(const StopCondition& stop) {
    std::vector<int> vertices, edges;
    while (true) {
      if (stop()) {
        result.status = stopStatus(stop);
        return true;
      }
      if (!search(vertices, edges)) return false;
      if (!labelPath(vertices, edges)) continue;  // a new blocked label: search again
      // Every label on the path is known: free edges are kept, maximal runs of unusable edges
      // (blocked, or through a node the object collides with) are stretches to repair.
      std::vector<VectorX> path{vertex(vertices[0])};
      int repairs = 0;
      bool failed = false;
      const int k = static_cast<int>(edges.size());
      for (int i = 0; i < k && !failed;) {
        if (!blocked(edges[i])) {
          if (!fineEdge(edges[i])) {
            settle(edges[i], false);  // free at the planning step only: repaired like any other
            failed = true;
            break;
          }
          path.push_back(vertex(vertices[i + 1]));
          ++i;
          continue;
        }
        int j = i;  // the stretch covers edges [i, j)
        while (j < k && blocked(edges[j])) ++j;  // an edge into an invalid node is blocked too
        if (nearFailedStretch(vertices[i], vertices[j])) {
          unrepairable(edges, i, j);
          failed = true;
          i = j;
          continue;
        }
        RrtConnectResult r = rrt(vertex(vertices[i]), vertex(vertices[j]), stop);
        trapped(r, i == 0, j == k);
        if (r.solved() && fine(r.path)) {
          path.insert(path.end(), r.path.begin() + 1, r.path.end());
          ++repairs;
        } else if (r.status == RrtConnectStatus::Timeout || r.status == RrtConnectStatus::Aborted) {
          result.status = stopStatus(stop);
          return true;
        } else {
          failedStretches.emplace_back(vertices[i], vertices[j]);
          ++failedRepairs;
          unrepairable(edges, i, j);
          failed = true;
        }
        i = j;
      }
      if (failed && givesUp()) {
        result.status = ConnectionStatus::NoPath;
        return true;
      }
      if (failed) continue;  // route round the stretch that could not be repaired (or the edge found blocked)
      result.repairs = repairs;
      if (repairs > 0) {
        ++stats.dynamicUpdates;
        stats.repairs += repairs;
      }
      result.path = std::move(path);
      result.status = ConnectionStatus::Solved;
      return true;
    }
  }

  ConnectionResult plan(const ConnectionQuery& q, CollisionContext& context, const StopCondition& outer) {
    const Stopwatch clock;
    const std::uint64_t checks0 = context.counters.checks;
    const RobotModel& model = world.scene().robot;
    if (&context.world() != &world)
      throw std::invalid_argument("ConnectionPlanner::plan: the collision context belongs to another world");
    if (q.from.size() != model.dof() || q.to.size() != model.dof())
      throw std::invalid_argument("ConnectionPlanner::plan: from and to need " + std::to_string(model.dof()) +
                                  " values");
    query = &q;
    ctx = &context;
    queryVertices.assign(kQueryVertices, q.from);
    queryVertices[1] = q.to;
    const VectorX& from = q.from;
    const VectorX& to = q.to;
    result = ConnectionResult{};
    const StopCondition stop = outer.withTimeout(q.budgetSeconds);
    ++stats.queries;
    auto finish = [&]() {
      result.checks = context.counters.checks - checks0;
      result.seconds = clock.seconds();
      stats.edgesLabelled += result.edgesLabelled;
      stats.seconds += result.seconds;
      query = nullptr;
      ctx = nullptr;
      return result;
    };
    if (!model.withinBounds(from)) {
      result.status = ConnectionStatus::InvalidStart;
      return finish();
    }
    resetQuery();
    // First the route through the escapes (retreat, move, approach): its middle stays clear of
    // the object, where certificates prove long stretches free, and its short ends are what a
    // grasp or a placement calls for. Then the straight motion: when blocked, bisection usually
    // says so in a few checks. Both keep their labels for the search; only then are the query's
    // vertices linked to the roadmap.
    addQueryEdge(startNode(), goalNode());
    const int direct = roadmap.edgeCount();
    addEscapes();
    if (!endValid(startNode())) {
      result.status = ConnectionStatus::InvalidStart;
      return finish();
    }
    if (!model.withinBounds(to) || !endValid(goalNode())) {
      result.status = ConnectionStatus::InvalidGoal;
      return finish();
    }
    nodeLabel[startNode()] = NodeLabel::Valid;
    nodeLabel[goalNode()] = NodeLabel::Valid;
    if (metric.distance(from, to) < 1e-12) {
      result.path = {from, to};
      result.status = ConnectionStatus::Solved;
      return finish();
    }
    if (escapeRoute()) return finish();
    beginEdge(direct);
    advanceEdge(direct, std::numeric_limits<std::size_t>::max());
    if (edgeLabel[direct] == EdgeLabel::Free) {
      result.path = {from, to};
      result.status = ConnectionStatus::Solved;
      return finish();
    }
    linkToRoadmap();
    if (solveOnRoadmap(stop)) return finish();
    // No path even through blocked edges: the roadmap misses this query, plain RRT-Connect.
    result.fallback = true;
    ++stats.fallbacks;
    RrtConnectResult r = rrt(from, to, stop);
    trapped(r, true, true);
    if (r.solved() && !fine(r.path)) r.status = RrtConnectStatus::IterationLimit;  // no valid path found
    switch (r.status) {
      case RrtConnectStatus::Solved:
        result.status = ConnectionStatus::Solved;
        result.path = std::move(r.path);
        break;
      case RrtConnectStatus::Timeout: result.status = ConnectionStatus::Timeout; break;
      case RrtConnectStatus::Aborted: result.status = ConnectionStatus::Aborted; break;
      case RrtConnectStatus::InvalidStart: result.status = ConnectionStatus::InvalidStart; break;
      case RrtConnectStatus::InvalidGoal: result.status = ConnectionStatus::InvalidGoal; break;
      case RrtConnectStatus::IterationLimit: result.status = ConnectionStatus::NoPath; break;
    }
    return finish();
  }

  void build(CollisionContext& context, const StopCondition& stop) {
    const Stopwatch clock;
    const std::uint64_t checks0 = context.counters.checks;
    StaticRoadmapOptions options;
    options.nodes = settings.staticRoadmapNodes;
    options.neighbours = settings.staticRoadmapNeighbors;
    options.connectIterations = settings.staticRoadmapConnect;
    options.connectRange = settings.rrtRange;
    options.step = settings.stepSize;
    options.lazy = settings.staticRoadmapLazy;
    options.stow = world.scene().stow;
    const Scene& scene = world.scene();
    const std::uint64_t key = staticRoadmapKey(scene, options, metric, seed);
    info = StaticRoadmapInfo{};
    if (!cacheFile.empty()) info.cacheFile = cacheFile == "auto" ? staticRoadmapCachePath(scene, key) : cacheFile;
    std::optional<StaticRoadmap> cached;
    if (!info.cacheFile.empty()) cached = StaticRoadmap::load(info.cacheFile, key, metric, roadmap.bodies());
    if (cached) {
      roadmap = std::move(*cached);
      info.fromCache = true;
    } else {
      std::mt19937_64 buildRng(seed);  // separate stream: queries do not depend on the cache
      roadmap = regrasp::buildStaticRoadmap(context, motion, metric, options, buildRng, stop);
      if (!info.cacheFile.empty() && !stop()) {
        try {
          roadmap.save(info.cacheFile, key);
        } catch (const std::exception& e) {
          info.cacheError = e.what();
        }
      }
    }
    resetAll = true;
    stepsTransit.resize(roadmap.edgeCount());
    stepsCarry.resize(roadmap.edgeCount());
    for (int e = 0; e < roadmap.edgeCount(); ++e) {
      const VectorX &a = roadmap.node(roadmap.edge(e).a), &b = roadmap.node(roadmap.edge(e).b);
      stepsTransit[e] = motion.steps(a, b, settings.stepSize, false);
      stepsCarry[e] = motion.steps(a, b, settings.stepSize, true);
    }
    info.nodes = roadmap.nodeCount();
    info.edges = roadmap.edgeCount();
    info.components = roadmap.componentCount();
    info.checks = context.counters.checks - checks0;
    info.seconds = clock.seconds();
  }
};

ConnectionPlanner::ConnectionPlanner(const CollisionWorld& world, const PlannerSettings& settings, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(world, settings, seed)) {
  if (!(settings.stepSize > 0.0)) throw std::invalid_argument("ConnectionPlanner: step_size must be positive");
  if (!(settings.rrtRange > 0.0)) throw std::invalid_argument("ConnectionPlanner: rrt_range must be positive");
}

ConnectionPlanner::~ConnectionPlanner() = default;

void ConnectionPlanner::setCacheFile(const std::string& file) { impl_->cacheFile = file; }

void ConnectionPlanner::buildStaticRoadmap(CollisionContext& ctx, const StopCondition& stop) {
  if (&ctx.world() != &impl_->world)
    throw std::invalid_argument("ConnectionPlanner::buildStaticRoadmap: the collision context belongs to another world");
  impl_->build(ctx, stop);
}

ConnectionResult ConnectionPlanner::plan(const ConnectionQuery& query, CollisionContext& ctx, const StopCondition& stop) {
  return impl_->plan(query, ctx, stop);
}

const ConnectionStats& ConnectionPlanner::stats() const { return impl_->stats; }
const StaticRoadmapInfo& ConnectionPlanner::roadmapInfo() const { return impl_->info; }
const StaticRoadmap& ConnectionPlanner::roadmap() const { return impl_->roadmap; }
const MotionMetric& ConnectionPlanner::motionMetric() const { return impl_->motion; }
const PlannerSettings& ConnectionPlanner::settings() const { return impl_->settings; }

}  // namespace regrasp
