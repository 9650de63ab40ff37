#include "regrasp/connect/connection_planner.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "regrasp/connect/validity.h"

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

// A blocked edge costs kBlockedFactor times its length plus kBlockedExtra mean edge lengths:
// checking a detour edge against the object is far cheaper (object pairs only) than an
// RRT-Connect repair (full checks), so the search prefers detours it has not yet refuted and
// repairs only where the object leaves it no way round.
constexpr double kBlockedFactor = 5.0;
constexpr double kBlockedExtra = 2.0;

enum class NodeLabel : signed char { Unknown, Valid, Invalid };
enum class EdgeLabel : signed char { Unknown, Free, Blocked, Unrepairable };
enum class CarryCheck : signed char { Unknown, Valid, Invalid };

/// Lever arms as metric weights: a joint-space distance then approximates how far the robot's
/// points travel, so nearest neighbours are near in the workspace too.
VectorX roadmapWeights(const MotionMetric& motion) {
  VectorX w = motion.leverArms(false);
  const double floor = std::max(1e-3, 0.01 * w.maxCoeff());
  for (int i = 0; i < w.size(); ++i) w[i] = std::max(w[i], floor);
  return w;
}

/// States a + (i / n)(b - a), 0 < i < n, valid under `scope` (the states segmentValid visits for
/// the same n), checked in bisection order.
bool interiorStatesValid(CollisionContext& ctx, const VectorX& a, const VectorX& b, int n,
                         const ObjectState& object, CheckScope scope) {
  const RobotModel& model = ctx.scene().robot;
  std::vector<std::pair<int, int>> intervals{{0, n}};
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const auto [lo, hi] = intervals[k];
    if (hi - lo < 2) continue;
    const int mid = (lo + hi) / 2;
    if (!stateValid(ctx, model.interpolate(a, b, static_cast<double>(mid) / n), object, scope)) return false;
    intervals.emplace_back(lo, mid);
    intervals.emplace_back(mid, hi);
  }
  return true;
}

}  // namespace

struct ConnectionPlanner::Impl {
  Impl(const CollisionWorld& w, const PlannerSettings& s, std::uint64_t seed)
      : world(w), settings(s), seed(seed), motion(w.scene()),
        metric(w.scene().robot, roadmapWeights(motion)), roadmap(metric), rng(seed ^ 0x9e3779b97f4a7c15ULL) {}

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
  double meanEdgeLength = 0.0;
  // Robot-only validity of each roadmap edge at the carrying resolution: a static fact, found
  // lazily by the first transfer query that wants the edge, then kept.
  std::vector<CarryCheck> carry;

  // ---- per query ----
  struct QueryEdge {
    int a, b;
    double length;
  };
  const ConnectionQuery* query = nullptr;
  CollisionContext* ctx = nullptr;
  VectorX from, to;
  std::vector<QueryEdge> queryEdges;                        // edge id = roadmap.edgeCount() + k
  std::vector<std::vector<std::pair<int, int>>> extraAdj;   // query edges by node (size N + 2)
  std::vector<int> touched;                                 // nodes with query edges
  std::vector<NodeLabel> nodeLabel;
  std::vector<EdgeLabel> edgeLabel;
  ConnectionResult result;

  int startNode() const { return roadmap.nodeCount(); }
  int goalNode() const { return roadmap.nodeCount() + 1; }
  const VectorX& vertex(int v) const {
    return v < roadmap.nodeCount() ? roadmap.node(v) : (v == startNode() ? from : to);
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
    queryEdges.push_back({a, b, metric.distance(vertex(a), vertex(b))});
    for (int v : {a, b}) {
      if (extraAdj[v].empty()) touched.push_back(v);
      extraAdj[v].emplace_back(v == a ? b : a, id);
    }
  }

  void resetQuery() {
    for (int v : touched) extraAdj[v].clear();
    touched.clear();
    queryEdges.clear();
    extraAdj.resize(roadmap.nodeCount() + 2);
    nodeLabel.assign(roadmap.nodeCount() + 2, NodeLabel::Unknown);
    edgeLabel.assign(roadmap.edgeCount(), EdgeLabel::Unknown);
  }

  // Start and goal are linked to their k nearest roadmap nodes and to each other; the links
  // are checked only when the search wants them, like every other edge.
  void connectQuery() {
    const int k = std::max(1, settings.staticRoadmapNeighbors);
    for (int v : {startNode(), goalNode()})
      for (const auto& [d, n] : roadmap.index().kNearest(vertex(v), k)) addQueryEdge(v, n);
    addQueryEdge(startNode(), goalNode());
    edgeLabel.resize(roadmap.edgeCount() + queryEdges.size(), EdgeLabel::Unknown);
  }

  bool blocked(int e) const {
    const auto [a, b] = ends(e);
    return edgeLabel[e] == EdgeLabel::Blocked || nodeLabel[a] == NodeLabel::Invalid ||
           nodeLabel[b] == NodeLabel::Invalid;
  }
  double cost(int e) const {
    if (edgeLabel[e] == EdgeLabel::Unrepairable) return std::numeric_limits<double>::infinity();
    return blocked(e) ? kBlockedFactor * length(e) + kBlockedExtra * meanEdgeLength : length(e);
  }

  /// A* from start to goal over labelled costs (unknown labels count as free: lazy labelling).
  /// Fills vertices and edges of the cheapest path; false when none exists.
  bool search(std::vector<int>& vertices, std::vector<int>& edges) {
    ++result.searches;
    const int n = roadmap.nodeCount() + 2;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> g(n, inf);
    std::vector<int> parentEdge(n, -1);
    std::vector<char> closed(n, 0);
    const VectorX& goal = vertex(goalNode());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    g[startNode()] = 0.0;
    open.emplace(metric.distance(vertex(startNode()), goal), startNode());
    auto relax = [&](int u, int v, int e) {
      const double c = cost(e);
      if (c == inf || g[u] + c >= g[v]) return;
      g[v] = g[u] + c;
      parentEdge[v] = e;
      open.emplace(g[v] + metric.distance(vertex(v), goal), v);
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

  bool nodeValid(int v) {
    NodeLabel& l = nodeLabel[v];
    if (l == NodeLabel::Unknown)
      l = ctx->objectValid(roadmap.node(v), query->object) ? NodeLabel::Valid : NodeLabel::Invalid;
    return l == NodeLabel::Valid;
  }

  /// Labels edge e (its end nodes known valid) for the current object state.
  bool edgeFree(int e) {
    EdgeLabel& l = edgeLabel[e];
    if (l != EdgeLabel::Unknown) return l == EdgeLabel::Free;
    ++result.edgesLabelled;
    const auto [a, b] = ends(e);
    const VectorX &qa = vertex(a), &qb = vertex(b);
    const ObjectState& object = query->object;
    SegmentCheck check;
    check.step = settings.stepSize;
    bool ok = true;
    if (isQueryEdge(e)) {
      check.scope = CheckScope::Full;  // new motion: robot and object
      ok = segmentValid(*ctx, motion, qa, qb, object, check);
    } else if (object.kind != ObjectState::Kind::Absent) {
      if (object.kind == ObjectState::Kind::Grasped) {
        // The carried object moves farther than the robot, so a transfer checks more states
        // than the roadmap build did; the robot must be valid at those states as well.
        const int nCarry = segmentSteps(motion, qa, qb, object, settings.stepSize);
        const int nRobot = motion.steps(qa, qb, settings.stepSize, false);
        if (nCarry != nRobot) {
          if (carry[e] == CarryCheck::Unknown)
            carry[e] = interiorStatesValid(*ctx, qa, qb, nCarry, object, CheckScope::RobotOnly) ? CarryCheck::Valid
                                                                                                 : CarryCheck::Invalid;
          ok = carry[e] == CarryCheck::Valid;
        }
      }
      check.scope = CheckScope::ObjectOnly;
      ok = ok && segmentValid(*ctx, motion, qa, qb, object, check);
    }
    l = ok ? EdgeLabel::Free : EdgeLabel::Blocked;
    if (!ok) ++result.blockedEdges;
    return ok;
  }

  /// Checks the unknown labels along a path, ends first (the object sits near the start and
  /// goal of transit and transfer queries). Returns false as soon as one is found blocked.
  bool labelPath(const std::vector<int>& vertices, const std::vector<int>& edges) {
    const int k = static_cast<int>(edges.size());
    for (int i = 1; i < k; ++i) {
      const int v = vertices[(i % 2) ? (i + 1) / 2 : k - i / 2];
      if (nodeLabel[v] == NodeLabel::Unknown && !nodeValid(v)) return false;
    }
    for (int i = 0; i < k; ++i) {
      const int e = edges[(i % 2) ? k - 1 - i / 2 : i / 2];
      const auto [a, b] = ends(e);
      if (nodeLabel[a] == NodeLabel::Invalid || nodeLabel[b] == NodeLabel::Invalid) continue;
      if (edgeLabel[e] == EdgeLabel::Unknown && !edgeFree(e)) return false;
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
          path.push_back(vertex(vertices[i + 1]));
          ++i;
          continue;
        }
        int j = i;  // the stretch covers edges [i, j)
        while (j < k && blocked(edges[j])) ++j;  // an edge into an invalid node is blocked too
        RrtConnectResult r = rrt(vertex(vertices[i]), vertex(vertices[j]), stop);
        if (r.solved()) {
          path.insert(path.end(), r.path.begin() + 1, r.path.end());
          ++repairs;
        } else if (r.status == RrtConnectStatus::Timeout || r.status == RrtConnectStatus::Aborted) {
          result.status = stopStatus(stop);
          return true;
        } else {
          for (int m = i; m < j; ++m) edgeLabel[edges[m]] = EdgeLabel::Unrepairable;
          failed = true;
        }
        i = j;
      }
      if (failed) continue;  // route round the stretch that could not be repaired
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
    from = q.from;
    to = q.to;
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
    if (!model.withinBounds(from) || !context.valid(from, q.object)) {
      result.status = ConnectionStatus::InvalidStart;
      return finish();
    }
    if (!model.withinBounds(to) || !context.valid(to, q.object)) {
      result.status = ConnectionStatus::InvalidGoal;
      return finish();
    }
    if (metric.distance(from, to) < 1e-12) {
      result.path = {from, to};
      result.status = ConnectionStatus::Solved;
      return finish();
    }
    resetQuery();
    nodeLabel[startNode()] = NodeLabel::Valid;
    nodeLabel[goalNode()] = NodeLabel::Valid;
    connectQuery();
    if (solveOnRoadmap(stop)) return finish();
    // No path even through blocked edges: the roadmap misses this query, plain RRT-Connect.
    result.fallback = true;
    ++stats.fallbacks;
    RrtConnectResult r = rrt(from, to, stop);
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
    options.step = settings.stepSize;
    const Scene& scene = world.scene();
    const std::uint64_t key = staticRoadmapKey(scene, options, metric, seed);
    info = StaticRoadmapInfo{};
    if (!cacheFile.empty()) info.cacheFile = cacheFile == "auto" ? staticRoadmapCachePath(scene, key) : cacheFile;
    std::optional<StaticRoadmap> cached;
    if (!info.cacheFile.empty()) cached = StaticRoadmap::load(info.cacheFile, key, metric);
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
    carry.assign(roadmap.edgeCount(), CarryCheck::Unknown);
    meanEdgeLength = 0.0;
    for (int e = 0; e < roadmap.edgeCount(); ++e) meanEdgeLength += roadmap.edge(e).length;
    if (roadmap.edgeCount() > 0) meanEdgeLength /= roadmap.edgeCount();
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
