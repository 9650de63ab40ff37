#include "regrasp/manip/planner.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/cgcp/type1.h"
#include "regrasp/connect/connection_planner.h"
#include "regrasp/connect/shortcut.h"
#include "regrasp/manip/path_validator.h"

namespace regrasp {

const char* toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::Solved: return "solved";
    case PlannerStatus::Timeout: return "timeout";
    case PlannerStatus::Aborted: return "aborted";
    case PlannerStatus::InvalidStart: return "invalid_start";
    case PlannerStatus::InvalidGoal: return "invalid_goal";
    case PlannerStatus::NotConnected: return "not_connected";
    case PlannerStatus::TransformFailed: return "transform_failed";
    case PlannerStatus::Exhausted: return "exhausted";
  }
  return "?";
}

namespace {

// Tuning constants of the manipulation planner (documented in docs/architecture.md).
constexpr int kNewConfigDraws = 50;        // NEW_CONFIG draws before an expansion gives up
constexpr int kType1PerComponent = 20;     // nearest same-(i,j) nodes tried per component
constexpr int kType2PerComponent = 2;      // nearest nodes tried per component for Type2
constexpr int kMidBranches = 1;            // IK branches of an intermediate node tried
constexpr int kAnchorDraws = 40;           // grasp (or placement) draws per query state (most miss a passage)
constexpr int kAnchorsPerState = 4;        // anchors kept per query state
constexpr int kMaxDichotomyDepth = 12;     // 4096 pieces per Type1 edge at most
// Budget of one transit / transfer query while expanding: settings.queryChecks motion states,
// checked or proven free by a certificate (so certificates make a query cheaper, not longer),
// counted in states, not seconds, so that the same seed gives the same graph on any machine,
// loaded or not (docs/reliability.md, determinism). The clock budget is a safety net only.
constexpr double kQueryBudget = 5.0;
constexpr int kQueryRrtIterations = 400;   // RRT-Connect iterations per repair while expanding
constexpr int kCertifyBudget = 10;         // a route motion re-planned by certify() gets 10 query budgets
constexpr int kTraceSamples = 24;          // points per drawn edge
constexpr int kExtensionTries = 10;        // extension attempts per extension expansion
constexpr double kMinExtension = 0.03;     // m: object displacement an extension must reach to be kept

bool sameClass(const CgcpConfig& a, const CgcpConfig& b) { return a.grasp == b.grasp && a.placement == b.placement; }

}  // namespace

struct ManipulationPlanner::Impl {
  std::shared_ptr<const Scene> scene;
  PlannerSettings settings;
  CollisionWorld world;
  CollisionContext ctx;
  ClosedChainSampler sampler;
  Type1LocalPlanner type1;
  ConnectionPlanner connection;
  MotionMetric metric;
  std::mt19937_64 rng;
  ManipulationGraph graph;
  PlannerObserver* observer = nullptr;
  StopCondition stop;  // of the running public call
  Stopwatch clock;
  double cgcpTime = 0, connectionTime = 0;
  std::uint64_t transitTransferPaths = 0;
  std::uint64_t failedQueries = 0, failedQueryChecks = 0;  // where expansion time goes
  std::uint64_t smoothingChecks = 0;                       // re-grasp removal and shortcuts
  double smoothingTime = 0;
  int iterations = 0, consecutiveFailures = 0;
  int samplesForLastGuard = 1, samplesSinceGuard = 0;  // for the coverage estimate
  bool roadmapReady = false, anchorsReady = false;
  bool validatorResolution = false;  // connection queries re-check their paths at the validator's step
  int replanned = 0;                  // route motions certify() planned again
  int droppedEdges = 0;               // route edges dropped: a motion of theirs the route could not use
  bool certifying = false;            // in certify(): its re-plans get kCertifyBudget query budgets
  // Query ends (configuration and object state) that failed queries left trapped, and whether a
  // query from them ever succeeded (settings.trappedEndFailures).
  struct EndRecord {
    int trapped = 0;
    bool solved = false;
  };
  std::map<std::string, EndRecord> ends;
  std::uint64_t skippedQueries = 0;
  std::vector<int> startAnchors, goalAnchors;
  std::map<int, Segment> anchorLinks;  // anchor node -> its motion from the start / to the goal
  std::string problem;                 // why start or goal is unusable, when it is

  Impl(std::shared_ptr<const Scene> s, const PlannerSettings& p)
      : scene(std::move(s)), settings(p), world(scene), ctx(world), sampler(world, p), type1(world, p),
        connection(world, p, p.seed ^ 0x9e3779b97f4a7c15ULL), metric(*scene), rng(p.seed) {}

  void stage(const std::string& name) {
    if (observer) observer->onStage(name);
  }

  // ---- Object states of the two leaves through a CG∩CP configuration -------------------
  ObjectState held(int grasp, const VectorX& params) const {
    return ObjectState::grasped(scene->grasps[grasp].eeInObject(params).inverse());
  }
  ObjectState resting(int placement, const VectorX& params) const {
    return ObjectState::placed(scene->placements[placement].objectPose(params));
  }
  // A query end: the robot's configuration and the object's state, byte for byte (the same
  // graph node or retreat gives the same key).
  static std::string endKey(const VectorX& q, const ObjectState& object) {
    std::string key(reinterpret_cast<const char*>(q.data()), sizeof(double) * static_cast<std::size_t>(q.size()));
    key.push_back(static_cast<char>(object.kind));
    key.append(reinterpret_cast<const char*>(object.pose.matrix().data()), sizeof(double) * 16);
    return key;
  }

  // ---- Transit and transfer motions -----------------------------------------------------
  // The configuration `approach` metres back along the tool's -z from q, by IK continued from q.
  std::optional<VectorX> retreat(const VectorX& q, double approach) {
    KinematicsData& kin = ctx.kinematics();
    forwardKinematics(scene->robot, scene->robotBase, q, kin);
    IkRequest r;
    r.link = scene->endEffector;
    r.tip = scene->tool;
    Pose back = Pose::Identity();
    back.translation().z() = -approach;
    r.target = kin.linkPoses[scene->endEffector] * scene->tool * back;
    r.variables = scene->passiveVariables;
    r.tolerance = 1e-7;
    VectorX out = q;
    if (!solveIkLocal(scene->robot, scene->robotBase, r, out, kin, nullptr, true)) return std::nullopt;
    if (scene->robot.distance(q, out) > 4 * settings.maxJointStep) return std::nullopt;
    return out;
  }

  bool straight(const VectorX& a, const VectorX& b, const ObjectState& object) {
    // The validator's resolution: a motion accepted here passes its checks too (a hand entering
    // a passage can graze its edge between two states step_size apart).
    return segmentValidForValidator(ctx, metric, a, b, object, settings.stepSize);
  }

  // A motion a -> b with the object fixed by `object`; straight line first, then the
  // connection planner (static roadmap + RRT repair) unless `local`.
  std::optional<std::vector<VectorX>> motion(const VectorX& a, const VectorX& b, const ObjectState& object, bool local) {
    if (straight(a, b, object)) return std::vector<VectorX>{a, b};
    if (local || stop()) return std::nullopt;
    ensureRoadmap();
    // An end where RRT-Connect's tree could not leave its root in trappedEndFailures failed
    // queries, none solved, sits in a pocket of the free space at RRT-Connect's range, and the
    // queries from it that the expansion keeps drawing spend their budget growing the other tree
    // (the Cage, seed 1: each of its 205 failed queries left one tree at its root, after 54-140
    // failed extensions from it). The route's re-planning (certify) still tries them.
    const bool trapLimit = settings.trappedEndFailures > 0;
    const std::string fromKey = trapLimit ? endKey(a, object) : std::string(),
                      toKey = trapLimit ? endKey(b, object) : std::string();
    if (trapLimit && !certifying)
      for (const std::string* key : {&fromKey, &toKey}) {
        const auto it = ends.find(*key);
        if (it != ends.end() && !it->second.solved && it->second.trapped >= settings.trappedEndFailures) {
          ++skippedQueries;
          return std::nullopt;
        }
      }
    const Stopwatch sw;
    ConnectionQuery q;
    q.from = a;
    q.to = b;
    q.object = object;
    q.budgetSeconds = kQueryBudget;
    q.rrtIterations = kQueryRrtIterations;
    q.trappedEndRepairs = certifying ? 0 : settings.queryTrappedRepairs;  // the route's re-plans try on
    q.failedStretchRadius = certifying ? 0.0 : settings.queryRepairRadius;
    // A held object leaves a repair little room: of MobM's transfers that solved (seeds 1-20), 89 %
    // needed no failed repair first, while failed transfers cost 49 % of the query checks, two
    // thirds of that carrying the frame to the far side of the wall, which it cannot pass. Transits
    // keep routing round theirs: the robot crossing the tunnel needs up to 8 failed repairs first.
    q.failedRepairs = certifying || object.kind != ObjectState::Kind::Grasped ? 0 : settings.transferFailedRepairs;
    q.validatorResolution = validatorResolution;
    ++transitTransferPaths;
    const std::uint64_t checksBefore = ctx.counters.checks;
    const std::uint64_t statesBefore = ctx.counters.checks + ctx.counters.certifiedStates;
    const std::uint64_t budget = static_cast<std::uint64_t>(settings.queryChecks) * (certifying ? kCertifyBudget : 1);
    const StopCondition queryStop = stop || StopCondition::predicate([&] {
      return ctx.counters.checks + ctx.counters.certifiedStates - statesBefore >= budget;
    });
    ConnectionResult r = connection.plan(q, ctx, queryStop);
    connectionTime += sw.seconds();
    if (trapLimit) {
      EndRecord &from = ends[fromKey], &to = ends[toKey];
      if (r.solved()) {
        from.solved = to.solved = true;
      } else {
        from.trapped += r.fromTrapped;
        to.trapped += r.toTrapped;
      }
    }
    if (!r.solved()) {
      ++failedQueries;
      failedQueryChecks += ctx.counters.checks - checksBefore;
      return std::nullopt;
    }
    return r.path;
  }

  // Transit at placement p from a to b; `graspA` / `graspB` are the grasps released at a and
  // taken at b (-1: none), whose approach distances add pre-grasp waypoints.
  std::optional<Segment> transit(const VectorX& a, int graspA, const VectorX& b, int graspB, int placement,
                                 const VectorX& params, bool local) {
    const ObjectState object = resting(placement, params);
    Segment seg;
    seg.kind = Segment::Kind::Transit;
    seg.domain = placement;
    seg.params = params;
    VectorX from = a, to = b;
    std::vector<VectorX> head{a}, tail{b};
    if (graspA >= 0 && scene->grasps[graspA].approach > 0) {
      auto r = retreat(a, scene->grasps[graspA].approach);
      if (r && straight(a, *r, object) && ctx.valid(*r, object)) {
        head.push_back(*r);
        from = *r;
      }
    }
    if (graspB >= 0 && scene->grasps[graspB].approach > 0) {
      auto r = retreat(b, scene->grasps[graspB].approach);
      if (r && straight(*r, b, object) && ctx.valid(*r, object)) {
        tail.insert(tail.begin(), *r);
        to = *r;
      }
    }
    auto middle = motion(from, to, object, local);
    if (!middle) return std::nullopt;
    seg.waypoints = head;
    seg.waypoints.insert(seg.waypoints.end(), middle->begin() + 1, middle->end() - 1);
    seg.waypoints.insert(seg.waypoints.end(), tail.begin(), tail.end());
    return seg;
  }

  std::optional<Segment> transfer(const VectorX& a, const VectorX& b, int grasp, const VectorX& params, bool local) {
    auto path = motion(a, b, held(grasp, params), local);
    if (!path) return std::nullopt;
    Segment seg;
    seg.kind = Segment::Kind::Transfer;
    seg.domain = grasp;
    seg.params = params;
    seg.waypoints = std::move(*path);
    return seg;
  }

  void ensureRoadmap() {
    if (roadmapReady) return;
    stage("static roadmap");
    const Stopwatch sw;
    connection.buildStaticRoadmap(ctx, stop);
    connectionTime += sw.seconds();
    roadmapReady = !stop();
  }

  // ---- Type2 adjacency (§4.1): through (g1, p2) or (g2, p1) -----------------------------
  // A robot with active joints in the closed chain (MobM's base) reaches an intermediate node
  // from anywhere in a 3-D family; an arm alone has its few IK branches.
  bool redundant() const { return !scene->activeVariables.empty(); }

  // The configuration near which the intermediate node of a Type2 link a -> mid -> b is closed.
  // A redundant robot closes it near the end its transfer joins: the transfer is the motion
  // that cannot go far (MobM's frame does not pass the wall), the transit to the other end can,
  // and the dichotomic transform chooses its intermediate nodes alike. (On the arm alone, near a
  // for both variants: near the transfer's end cost MulGP 62,746 checks at the median of seeds
  // 1-20, closed from it 94,311, against 48,579.5.)
  const VectorX& midSeed(const VectorX& a, const VectorX& b, bool transferFirst) const {
    return transferFirst || !redundant() ? a : b;
  }

  // The intermediate node at (grasp, placement): a redundant robot's closed from `near` itself
  // when it can be (the base stays where it stands), else the draw's closure nearest `near`.
  std::vector<CgcpConfig> intermediates(int grasp, const VectorX& qg, int placement, const VectorX& qp, const VectorX& near) {
    const Stopwatch sw;
    if (redundant())
      if (auto c = sampler.closeNear(grasp, qg, placement, qp, near, ctx)) {
        cgcpTime += sw.seconds();
        return {*c};
      }
    std::vector<CgcpConfig> mids = sampler.close(grasp, qg, placement, qp, ctx, rng);
    cgcpTime += sw.seconds();
    std::sort(mids.begin(), mids.end(), [&](const CgcpConfig& x, const CgcpConfig& y) {
      return scene->robot.distance(x.q, near) < scene->robot.distance(y.q, near);
    });
    if (mids.size() > static_cast<std::size_t>(kMidBranches)) mids.resize(kMidBranches);
    return mids;
  }

  std::optional<MgEdge> type2(const CgcpConfig& a, const CgcpConfig& b) {
    for (EdgeType t : {EdgeType::Type2a, EdgeType::Type2b}) {
      const bool twoA = t == EdgeType::Type2a;
      const CgcpConfig& g = twoA ? a : b;  // whose grasp the intermediate node keeps
      const CgcpConfig& p = twoA ? b : a;  // whose placement
      for (const CgcpConfig& mid : intermediates(g.grasp, g.qGrasp, p.placement, p.qPlace, midSeed(a.q, b.q, twoA))) {
        if (stop()) return std::nullopt;
        std::optional<Segment> first, second;
        if (twoA) {
          first = transfer(a.q, mid.q, a.grasp, a.qGrasp, false);
          if (first) second = transit(mid.q, a.grasp, b.q, b.grasp, b.placement, b.qPlace, false);
        } else {
          first = transit(a.q, a.grasp, mid.q, b.grasp, a.placement, a.qPlace, false);
          if (first) second = transfer(mid.q, b.q, b.grasp, b.qGrasp, false);
        }
        if (!first || !second) continue;
        MgEdge e;
        e.type = t;
        e.mid = mid;
        e.segments = {std::move(*first), std::move(*second)};
        for (const auto& s : e.segments) e.cost += pathLength(scene->robot, s.waypoints);
        traceSegments(e);
        return e;
      }
    }
    return std::nullopt;
  }

  // ---- Display traces ---------------------------------------------------------------------
  void traceSegments(MgEdge& e) {
    KinematicsData& kin = ctx.kinematics();
    for (const Segment& s : e.segments) {
      for (std::size_t i = 0; i + 1 < s.waypoints.size() || i == 0; ++i) {
        const VectorX& q0 = s.waypoints[i];
        const VectorX& q1 = s.waypoints[std::min(i + 1, s.waypoints.size() - 1)];
        const int n = i + 1 < s.waypoints.size() ? 6 : 1;
        for (int k = 0; k < n; ++k) {
          const VectorX q = scene->robot.interpolate(q0, q1, static_cast<double>(k) / n);
          forwardKinematics(scene->robot, scene->robotBase, q, kin);
          const Pose tool = kin.linkPoses[scene->endEffector] * scene->tool;
          e.toolTrace.push_back(tool.translation());
          e.objectTrace.push_back(s.kind == Segment::Kind::Transit
                                      ? scene->placements[s.domain].objectPose(s.params).translation()
                                      : Pose(tool * scene->grasps[s.domain].eeInObject(s.params).inverse()).translation());
        }
        if (s.waypoints.size() == 1) break;
      }
    }
  }

  void traceType1(MgEdge& e, const std::vector<CgcpConfig>& states) {
    const std::size_t n = states.size();
    const std::size_t stride = std::max<std::size_t>(1, n / kTraceSamples);
    for (std::size_t i = 0; i < n; i += stride) {
      e.objectTrace.push_back(cgcpObjectPose(*scene, states[i]).translation());
      e.toolTrace.push_back(cgcpToolTarget(*scene, states[i]).translation());
    }
    e.objectTrace.push_back(cgcpObjectPose(*scene, states.back()).translation());
    e.toolTrace.push_back(cgcpToolTarget(*scene, states.back()).translation());
  }

  // ---- TEST_CONNECTIONS (§5.3.3) ----------------------------------------------------------
  // Links of q (not yet a node) to each component, at most one per component.
  std::vector<MgEdge> testConnections(const CgcpConfig& q, Adjacency type) {
    std::vector<MgEdge> links;
    const auto members = graph.componentMembers();
    for (std::size_t rep = 0; rep < members.size(); ++rep) {
      if (members[rep].empty() || stop()) continue;
      std::vector<int> nodes;
      for (int n : members[rep])
        if (type == Adjacency::Type2 || sameClass(graph.nodes()[n].config, q)) nodes.push_back(n);
      // Nearest first. For Type2 the distance is that of CS, the robot's and the object's together:
      // both Type2 variants carry the object from q's pose to the target's (on MobM the nodes of a
      // component across the wall nearest in joint space hold the frame where no transfer takes it).
      const Pose objectAtQ = cgcpObjectPose(*scene, q);
      const double radius = scene->object.radius();
      std::vector<double> distance(graph.nodes().size(), 0.0);
      for (int n : nodes) {
        const CgcpConfig& c = graph.nodes()[n].config;
        distance[n] = scene->robot.distance(c.q, q.q);
        if (type == Adjacency::Type2) distance[n] += poseDisplacement(objectAtQ, cgcpObjectPose(*scene, c), radius);
      }
      std::sort(nodes.begin(), nodes.end(), [&](int x, int y) { return distance[x] < distance[y]; });
      const int cap = type == Adjacency::Type1 ? kType1PerComponent : kType2PerComponent;
      for (int k = 0; k < static_cast<int>(nodes.size()) && k < cap && !stop(); ++k) {
        const CgcpConfig& target = graph.nodes()[nodes[k]].config;
        std::optional<MgEdge> e;
        if (type == Adjacency::Type1) {
          const Stopwatch sw;
          std::vector<CgcpConfig> states;
          const bool ok = type1.connect(q, target, ctx, &states);
          cgcpTime += sw.seconds();
          if (ok) {
            e = MgEdge{};
            e->type = EdgeType::Type1;
            for (std::size_t i = 1; i < states.size(); ++i) e->cost += scene->robot.distance(states[i - 1].q, states[i].q);
            traceType1(*e, states);
          }
        } else {
          e = type2(q, target);
        }
        if (e) {
          e->b = nodes[k];
          links.push_back(std::move(*e));
          break;  // "stops checking the component as soon as a valid connection is found"
        }
      }
    }
    return links;
  }

  int addNode(const CgcpConfig& q, MgNode::Role role, std::vector<MgEdge>& links) {
    MgNode n;
    n.config = q;
    n.role = role;
    n.iteration = iterations;
    const int id = graph.addNode(n);
    for (auto& e : links) {
      e.a = id;
      graph.addEdge(std::move(e));
    }
    return id;
  }

  // ---- Query anchors: the start and goal seed CG∩CP nodes at their own placement (grasp) --
  void ensureAnchors() {
    if (anchorsReady) return;
    anchorsReady = true;
    stage("query anchors");
    problem.clear();
    anchorState(scene->start, true, startAnchors);
    if (!stop()) anchorState(scene->goal, false, goalAnchors);
  }

  void anchorState(const ManipulationState& s, bool isStart, std::vector<int>& anchors) {
    const bool placed = s.mode == ManipulationState::Mode::Placed;
    const SamplerCounters before = sampler.counters();
    int draws = 0, closed = 0;  // closed: the chain closed, but no transit/transfer reached it
    std::uniform_int_distribution<int> pickG(0, static_cast<int>(scene->grasps.size()) - 1);
    std::uniform_int_distribution<int> pickP(0, static_cast<int>(scene->placements.size()) - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int draw = 0; draw < kAnchorDraws && static_cast<int>(anchors.size()) < kAnchorsPerState && !stop(); ++draw) {
      ++draws;
      CgcpConfig c;
      if (placed) {
        c.placement = s.domain;
        c.qPlace = s.params;
        c.grasp = pickG(rng);
        const VirtualChain& ch = scene->grasps[c.grasp].chain;
        c.qGrasp = ch.lower() + (ch.upper() - ch.lower()).cwiseProduct(VectorX::NullaryExpr(ch.dimension(), [&] { return unit(rng); }));
      } else {
        c.grasp = s.domain;
        c.qGrasp = s.params;
        c.placement = pickP(rng);
        const VirtualChain& ch = scene->placements[c.placement].chain;
        c.qPlace = ch.lower() + (ch.upper() - ch.lower()).cwiseProduct(VectorX::NullaryExpr(ch.dimension(), [&] { return unit(rng); }));
      }
      for (const CgcpConfig& a : intermediates(c.grasp, c.qGrasp, c.placement, c.qPlace, s.robot)) {
        ++closed;
        std::optional<Segment> link;
        if (placed)
          link = isStart ? transit(s.robot, -1, a.q, a.grasp, s.domain, s.params, false)
                         : transit(a.q, a.grasp, s.robot, -1, s.domain, s.params, false);
        else
          link = isStart ? transfer(s.robot, a.q, s.domain, s.params, false) : transfer(a.q, s.robot, s.domain, s.params, false);
        if (!link) continue;
        std::vector<MgEdge> links = testConnections(a, Adjacency::Type1);
        std::vector<MgEdge> more = testConnections(a, Adjacency::Type2);
        for (auto& e : more) {
          const bool dup = std::any_of(links.begin(), links.end(), [&](const MgEdge& x) { return graph.connected(x.b, e.b); });
          if (!dup) links.push_back(std::move(e));
        }
        const int id = addNode(a, MgNode::Role::Anchor, links);
        anchors.push_back(id);
        anchorLinks[id] = std::move(*link);
        break;
      }
    }
    // Why the query state cannot join the graph, from the sampler's counts over these draws.
    if (anchors.empty() && !stop()) {
      const SamplerCounters& after = sampler.counters();
      std::string classes;
      if (placed)
        for (const auto& g : scene->grasps) classes += (classes.empty() ? "" : ", ") + g.name;
      else
        for (const auto& p : scene->placements) classes += (classes.empty() ? "" : ", ") + p.name;
      const auto reach = (after.unreachable + after.activeRejected) - (before.unreachable + before.activeRejected);
      const auto ik = after.ikFailed - before.ikFailed;
      const auto colliding = after.draws - before.draws - reach - ik - static_cast<std::uint64_t>(closed);
      problem += std::string(problem.empty() ? "" : "; ") + "query anchors: no CG∩CP configuration at the " +
                 (isStart ? "start" : "goal") + " (object " + (placed ? "on placement '" + scene->placements[s.domain].name
                                                                     : "in grasp '" + scene->grasps[s.domain].name) +
                 "') joins the graph: of " + std::to_string(draws) + " " + (placed ? "grasp" : "placement") + " draws (" +
                 classes + "), " + std::to_string(reach) + " out of the arm's reach, " + std::to_string(ik) +
                 " without an IK solution, " + std::to_string(colliding) + " only in collision, " + std::to_string(closed) +
                 " closed without a " + (placed ? "transit" : "transfer") + " path";
    }
  }

  bool queryConnected() const {
    for (int s : startAnchors)
      for (int g : goalAnchors)
        if (graph.connected(s, g)) return true;
    return false;
  }

  // ---- NEW_CONFIG (§5.3.1) --------------------------------------------------------------
  // Uniform draws as in the paper, or, with probability local_sampling, draws whose grasp and
  // placement parameters perturb those of a random node: narrow CG∩CP regions (a bar grasped
  // through a passage) then get samples at a rate uniform draws cannot give them.
  std::vector<CgcpConfig> newConfig() {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    if (graph.nodes().empty() || unit(rng) >= settings.localSampling) return sampler.sample(ctx, rng);
    const auto& base = graph.nodes()[std::uniform_int_distribution<std::size_t>(0, graph.nodes().size() - 1)(rng)].config;
    auto perturb = [&](const VirtualChain& chain, const VectorX& p) {
      VectorX out = p;
      for (int i = 0; i < chain.dimension(); ++i) {
        const double range = chain.joints[i].upper - chain.joints[i].lower;
        out[i] += std::normal_distribution<double>(0.0, settings.localSamplingScale * range)(rng);
      }
      return chain.clamp(out);
    };
    const VectorX qp = perturb(scene->placements[base.placement].chain, base.qPlace);
    VectorX qg = perturb(scene->grasps[base.grasp].chain, base.qGrasp);
    // Half the draws keep the hand where it was and let the object slide in it: the grasp
    // parameters are fitted (Gauss-Newton) so the tool pose over the moved placement stays
    // closest to the node's. These are the CG∩CP neighbours that cross a passage.
    if (unit(rng) < 0.5) qg = holdTool(base, qp);
    return sampler.close(base.grasp, qg, base.placement, qp, ctx, rng);
  }

  // Grasp parameters that keep the tool pose of `base` best over placement parameters qp.
  VectorX holdTool(const CgcpConfig& base, const VectorX& qp) const {
    const VirtualChain& chain = scene->grasps[base.grasp].chain;
    const Pose target = cgcpToolTarget(*scene, base);
    const Pose object = scene->placements[base.placement].objectPose(qp);
    VectorX qg = base.qGrasp;
    const int d = chain.dimension();
    for (int it = 0; it < 8 && d > 0; ++it) {
      const auto e0 = poseError(object * chain.transform(qg), target);
      Eigen::MatrixXd J(6, d);
      for (int i = 0; i < d; ++i) {
        VectorX h = qg;
        h[i] += 1e-6;
        J.col(i) = (e0 - poseError(object * chain.transform(h), target)) / 1e-6;
      }
      const VectorX step = (J.transpose() * J + 1e-9 * Eigen::MatrixXd::Identity(d, d)).ldlt().solve(J.transpose() * e0);
      qg = chain.clamp(qg + step);
    }
    return qg;
  }

  // Placement parameters that keep the tool pose of `base` best under grasp parameters qg: the
  // object slides through the still hand (holdTool's converse).
  VectorX holdToolPlacement(const CgcpConfig& base, const VectorX& qg) const {
    const PlacementDomain& place = scene->placements[base.placement];
    const VirtualChain& chain = place.chain;
    const Pose target = cgcpToolTarget(*scene, base);
    const Pose grip = scene->grasps[base.grasp].chain.transform(qg);
    VectorX qp = base.qPlace;
    const int d = chain.dimension();
    for (int it = 0; it < 8 && d > 0; ++it) {
      const auto e0 = poseError(place.objectPose(qp) * grip, target);
      Eigen::MatrixXd J(6, d);
      for (int i = 0; i < d; ++i) {
        VectorX h = qp;
        h[i] += 1e-6;
        J.col(i) = (e0 - poseError(place.objectPose(h) * grip, target)) / 1e-6;
      }
      const VectorX step = (J.transpose() * J + 1e-9 * Eigen::MatrixXd::Identity(d, d)).ldlt().solve(J.transpose() * e0);
      qp = chain.clamp(qp + step);
    }
    return qp;
  }

  // ---- Component extension (beyond the paper; `extension`) -------------------------------
  // The last state before the first failure (closure, branch jump, collision) of the Type1
  // interpolation a -> b, walked at the checking resolution; a itself when the first step fails.
  CgcpConfig extendToward(const CgcpConfig& a, const CgcpConfig& b) {
    const double radius = scene->object.radius();
    const double objectMove = poseDisplacement(cgcpObjectPose(*scene, a), cgcpObjectPose(*scene, b), radius);
    const double toolMove = poseDisplacement(cgcpToolTarget(*scene, a), cgcpToolTarget(*scene, b), radius);
    const double span = std::max({metric.displacementBound(a.q, b.q, true), objectMove, toolMove});
    const double dt0 = 1.0 / std::max(1, static_cast<int>(std::ceil(span / settings.stepSize)));
    const double dtMin = dt0 / 32;  // the Type1 planner's 5 halvings
    CgcpConfig last = a;
    double t = 0.0, dt = dt0;
    while (t < 1.0 && !stop()) {
      const double t1 = std::min(1.0, t + dt);
      CgcpConfig next;
      bool ok = type1.interpolate(a, b, t1, last.q, next);
      if (ok) {
        const VectorX dq = scene->robot.difference(last.q, next.q);
        double jump = 0.0;
        for (int v : scene->passiveVariables) jump = std::max(jump, std::abs(dq[v]));
        ok = jump <= settings.maxJointStep && metric.displacementBound(last.q, next.q, true) <= settings.stepSize;
      }
      if (!ok) {  // a smaller step may stay on the branch and under the displacement bound
        if (dt <= dtMin) break;
        dt *= 0.5;
        continue;
      }
      if (!ctx.valid(next.q, graspedState(*scene, next))) break;
      last = std::move(next);
      t = t1;
      dt = std::min(dt0, 2 * dt);
    }
    return last;
  }

  // One extension step: a random node of a random component moves one of its grasp or
  // placement parameters toward a random value of its range along a Type1 path (for a
  // placement parameter, half the time with the tool held, the object sliding in the hand),
  // as far as that path stays valid. The reached configuration is tested with Type2 links to
  // the other components: linked, it is a connector (its Type1 edge joins it to the component
  // it grew from) and merges them; unlinked, it stays in its component when the object moved at
  // least kMinExtension, so the component grows toward where its Type2 links may succeed (the
  // Cage: the bar slid out of the cage while the hand stays in the roof's passage, which uniform
  // draws and the visibility rule never keep).
  ExpansionEvent extend(ExpansionEvent ev) {
    ev.adjacency = Adjacency::Type2;
    std::vector<std::vector<int>> comps;
    for (auto& m : graph.componentMembers())
      if (!m.empty()) comps.push_back(std::move(m));
    // Components are picked with weight 1 / size: uniform draws rarely land in a small one,
    // which is where growth along CG∩CP is wanted.
    std::vector<double> weights;
    for (const auto& m : comps) weights.push_back(1.0 / static_cast<double>(m.size()));
    // Extensions that fail cost no Type2 test: up to kExtensionTries of them per expansion.
    int from = -1;
    CgcpConfig reached;
    std::vector<CgcpConfig> states;
    bool grew = false;
    for (int attempt = 0; attempt < kExtensionTries && !grew && !stop(); ++attempt) {
      const auto& members = comps[std::discrete_distribution<std::size_t>(weights.begin(), weights.end())(rng)];
      from = members[std::uniform_int_distribution<std::size_t>(0, members.size() - 1)(rng)];
      const CgcpConfig& seed = graph.nodes()[from].config;
      const VirtualChain& gch = scene->grasps[seed.grasp].chain;
      const VirtualChain& pch = scene->placements[seed.placement].chain;
      const int dims = gch.dimension() + pch.dimension();
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const int k = std::uniform_int_distribution<int>(0, dims - 1)(rng);
      const bool grasp = k < gch.dimension();
      const int i = grasp ? k : k - gch.dimension();
      const VirtualChain& ch = grasp ? gch : pch;
      const double value = ch.lower()[i] + unit(rng) * (ch.upper()[i] - ch.lower()[i]);
      auto param = [&](const CgcpConfig& c) { return grasp ? c.qGrasp[i] : c.qPlace[i]; };
      // Half the time RRT's Voronoi bias: the node of that class nearest to the value along that
      // parameter grows, so the component's frontier moves instead of its middle.
      if (unit(rng) < 0.5) {
        for (int n : members) {
          const CgcpConfig& c = graph.nodes()[n].config;
          if (sameClass(c, seed) && std::abs(param(c) - value) < std::abs(param(graph.nodes()[from].config) - value)) from = n;
        }
      }
      const CgcpConfig base = graph.nodes()[from].config;
      CgcpConfig target = base;
      (grasp ? target.qGrasp[i] : target.qPlace[i]) = value;
      if (unit(rng) < 0.5) {
        // The tool held still, the object sliding in the hand: the other domain's parameters are
        // fitted, and the target is pulled back along the line to the farthest point where the
        // fit still keeps the tool pose (a range ends the slide).
        const Pose tool = cgcpToolTarget(*scene, base);
        const CgcpConfig far = target;
        auto held = [&](double lambda) {
          if (grasp) {
            target.qGrasp = base.qGrasp + lambda * (far.qGrasp - base.qGrasp);
            target.qPlace = holdToolPlacement(base, target.qGrasp);
          } else {
            target.qPlace = base.qPlace + lambda * (far.qPlace - base.qPlace);
            target.qGrasp = holdTool(base, target.qPlace);
          }
          return poseError(cgcpToolTarget(*scene, target), tool).norm() <= 1e-6;
        };
        if (!held(1.0)) {
          double lo = 0.0, hi = 1.0;
          for (int it = 0; it < 20; ++it) {
            const double mid = 0.5 * (lo + hi);
            (held(mid) ? lo : hi) = mid;
          }
          held(lo);
        }
      }
      const Stopwatch sw;
      reached = extendToward(base, target);
      states.clear();
      const double radius = scene->object.radius();
      const double moved = std::max(poseDisplacement(cgcpObjectPose(*scene, base), cgcpObjectPose(*scene, reached), radius),
                                    poseDisplacement(cgcpToolTarget(*scene, base), cgcpToolTarget(*scene, reached), radius));
      grew = moved >= kMinExtension && type1.connect(reached, base, ctx, &states);
      cgcpTime += sw.seconds();
    }
    ev.sample = reached;
    if (!grew || stop()) return finish(ev, ExpansionEvent::Outcome::Rejected);
    MgEdge grow;
    grow.type = EdgeType::Type1;
    grow.b = from;
    for (std::size_t i = 1; i < states.size(); ++i) grow.cost += scene->robot.distance(states[i - 1].q, states[i].q);
    traceType1(grow, states);
    // Type2 links to the other components only: the one it grew from is linked already.
    std::vector<MgEdge> links;
    for (auto& e : testConnections(reached, Adjacency::Type2))
      if (!graph.connected(e.b, from)) links.push_back(std::move(e));
    ev.linkedComponents = static_cast<int>(links.size()) + 1;
    for (const auto& e : links) ev.mergedComponents.push_back(graph.component(e.b));
    if (!links.empty()) ev.mergedComponents.push_back(graph.component(from));
    links.insert(links.begin(), std::move(grow));
    const bool connector = links.size() >= 2;
    ev.node = addNode(reached, MgNode::Role::Connector, links);
    // The graph grew: EXPAND_MANIP_GRAPH's TRUE. The coverage estimate is left to the samples.
    consecutiveFailures = 0;
    return finish(ev, connector ? ExpansionEvent::Outcome::Connector : ExpansionEvent::Outcome::Guard);
  }

  // Completes an expansion's event with the graph after it, and tells the observer.
  ExpansionEvent finish(ExpansionEvent& ev, ExpansionEvent::Outcome o) {
    ev.outcome = o;
    ev.componentsAfter = graph.componentCount();
    ev.nodesAfter = static_cast<int>(graph.nodes().size());
    ev.elapsed = clock.seconds();
    if (observer) observer->onExpansion(ev);
    return ev;
  }

  // ---- EXPAND_MANIP_GRAPH (§5.3) -----------------------------------------------------------
  ExpansionEvent expandOnce() {
    ExpansionEvent ev;
    ev.iteration = ++iterations;
    ensureAnchors();
    if (graph.componentCount() >= 2 && std::uniform_real_distribution<double>(0.0, 1.0)(rng) < settings.extension)
      return extend(ev);
    // NEW_CONFIG
    std::vector<CgcpConfig> draws;
    {
      const Stopwatch sw;
      for (int k = 0; k < kNewConfigDraws && draws.empty() && !stop(); ++k) draws = newConfig();
      cgcpTime += sw.seconds();
    }
    if (draws.empty()) {
      if (!stop()) ++consecutiveFailures;  // a stopped draw says nothing of the coverage
      return finish(ev, ExpansionEvent::Outcome::NoSample);
    }
    const CgcpConfig q = draws[std::uniform_int_distribution<std::size_t>(0, draws.size() - 1)(rng)];
    ev.sample = q;
    // ADJACENCY_CHOICE: Prob(Type1) = alpha (1 - cov). Visibility-PRM's coverage estimate: when
    // the last guard took M samples to find, about 1/M of the space is still unseen by the
    // roadmap; the samples drawn since the last guard count as M once they are more.
    const int tries = std::max(samplesForLastGuard, samplesSinceGuard + 1);
    const double cov = 1.0 - 1.0 / tries;
    const double pType1 = settings.alpha * (1.0 - cov);
    ev.adjacency = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < pType1 ? Adjacency::Type1 : Adjacency::Type2;
    // TEST_CONNECTIONS and the visibility rule.
    std::vector<MgEdge> links = testConnections(q, ev.adjacency);
    ev.linkedComponents = static_cast<int>(links.size());
    if (stop() && links.size() <= 1) {
      return finish(ev, ExpansionEvent::Outcome::Rejected);
    }
    ++samplesSinceGuard;
    if (links.size() == 1) {
      ++consecutiveFailures;
      return finish(ev, ExpansionEvent::Outcome::Rejected);
    }
    for (const auto& e : links) ev.mergedComponents.push_back(graph.component(e.b));
    const bool connector = !links.empty();
    ev.node = addNode(q, connector ? MgNode::Role::Connector : MgNode::Role::Guard, links);
    if (!connector) {
      samplesForLastGuard = samplesSinceGuard;
      samplesSinceGuard = 0;
    }
    consecutiveFailures = 0;
    return finish(ev, connector ? ExpansionEvent::Outcome::Connector : ExpansionEvent::Outcome::Guard);
  }

  // ---- Dichotomic transform of a Type1 path (§5.3.4) -------------------------------------
  bool transform(const CgcpConfig& a, const CgcpConfig& b, int depth, std::vector<Segment>& out) {
    if (stop()) return false;
    // Type2a: transfer a -> (g_a, p_b), transit -> b.   Type2b: transit a -> (g_b, p_a), transfer -> b.
    for (int variant = 0; variant < 2; ++variant) {
      const bool twoA = variant == 0;
      const CgcpConfig& g = twoA ? a : b;
      const CgcpConfig& p = twoA ? b : a;
      const Stopwatch sw;
      auto mid = sampler.closeNear(g.grasp, g.qGrasp, p.placement, p.qPlace, twoA ? a.q : b.q, ctx);
      cgcpTime += sw.seconds();
      if (!mid) continue;
      std::optional<Segment> first, second;
      if (twoA) {
        first = transfer(a.q, mid->q, a.grasp, a.qGrasp, true);
        if (first) second = transit(mid->q, a.grasp, b.q, b.grasp, b.placement, b.qPlace, true);
      } else {
        first = transit(a.q, a.grasp, mid->q, b.grasp, a.placement, a.qPlace, true);
        if (first) second = transfer(mid->q, b.q, b.grasp, b.qGrasp, true);
      }
      if (first && second) {
        out.push_back(std::move(*first));
        out.push_back(std::move(*second));
        return true;
      }
    }
    if (depth >= kMaxDichotomyDepth) return false;
    CgcpConfig mid;
    if (!type1.interpolate(a, b, 0.5, a.q, mid)) return false;
    return transform(a, mid, depth + 1, out) && transform(mid, b, depth + 1, out);
  }

  // The motions of one MG edge walked a -> b (forward) or b -> a.
  bool edgeSegments(const MgEdge& e, bool forward, std::vector<Segment>& out) {
    std::vector<Segment> segs;
    if (e.type == EdgeType::Type1) {
      if (!transform(graph.nodes()[e.a].config, graph.nodes()[e.b].config, 0, segs)) return false;
    } else {
      segs = e.segments;
    }
    if (!forward) {
      std::reverse(segs.begin(), segs.end());
      for (auto& s : segs) std::reverse(s.waypoints.begin(), s.waypoints.end());
    }
    out.insert(out.end(), std::make_move_iterator(segs.begin()), std::make_move_iterator(segs.end()));
    return true;
  }

  // ---- Certification of the route ---------------------------------------------------------
  // Transit and transfer motions found while expanding are valid at the planning step (most are
  // never used, and checking them twice as finely cost MulGP 1.7x its time); the route's motions
  // are checked at the validator's resolution here, and one that fails there (a finger grazing
  // the object between two states a step apart) is planned again at that resolution. From here
  // on every query checks its result that way (smoothing included).
  // On failure, `unplanned` is the motion that could not be re-planned.
  std::optional<std::string> certify(std::vector<Segment>& segs, std::pair<VectorX, VectorX>& unplanned) {
    validatorResolution = true;
    certifying = true;
    const auto done = [this](std::optional<std::string> why) {
      certifying = false;
      return why;
    };
    for (std::size_t k = 0; k < segs.size(); ++k) {
      Segment& seg = segs[k];
      const ObjectState object = seg.kind == Segment::Kind::Transit ? resting(seg.domain, seg.params) : held(seg.domain, seg.params);
      std::vector<VectorX> out{seg.waypoints.front()};
      for (std::size_t w = 1; w < seg.waypoints.size(); ++w) {
        if (stop()) return done("stopped while certifying segment " + std::to_string(k));
        if (straight(seg.waypoints[w - 1], seg.waypoints[w], object)) {
          out.push_back(seg.waypoints[w]);
          continue;
        }
        ++replanned;
        auto m = motion(seg.waypoints[w - 1], seg.waypoints[w], object, false);
        if (!m) {
          unplanned = {seg.waypoints[w - 1], seg.waypoints[w]};
          return done("segment " + std::to_string(k) + ", motion after waypoint " + std::to_string(w - 1) +
                      ": not valid at the validator's resolution and not re-planned there within " +
                      std::to_string(kCertifyBudget * settings.queryChecks) + " motion states");
        }
        out.insert(out.end(), m->begin() + 1, m->end());
      }
      seg.waypoints = std::move(out);
    }
    return done(std::nullopt);
  }

  // ---- Smoothing ---------------------------------------------------------------------------
  static bool sameLeaf(const Segment& x, const Segment& y) {
    return x.kind == y.kind && x.domain == y.domain && (x.params - y.params).norm() <= 1e-12;
  }

  void mergeSegments(std::vector<Segment>& segs) {
    std::vector<Segment> out;
    for (auto& s : segs) {
      if (!out.empty() && sameLeaf(out.back(), s)) {
        out.back().waypoints.insert(out.back().waypoints.end(), s.waypoints.begin() + 1, s.waypoints.end());
      } else {
        out.push_back(std::move(s));
      }
    }
    // A motionless segment between two of the same leaf is a no-op grasp and release.
    for (std::size_t k = 1; k + 1 < out.size();) {
      if (pathLength(scene->robot, out[k].waypoints) < 1e-12 && sameLeaf(out[k - 1], out[k + 1])) {
        out[k - 1].waypoints.insert(out[k - 1].waypoints.end(), out[k + 1].waypoints.begin() + 1, out[k + 1].waypoints.end());
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(k), out.begin() + static_cast<std::ptrdiff_t>(k) + 2);
      } else {
        ++k;
      }
    }
    segs = std::move(out);
  }

  // Replaces segments i..j (j >= i + 2, kinds differ) by one transfer/transit pair through the
  // intermediate node of i's leaf and j's leaf, when that pair exists: re-grasps in between
  // were useless.
  bool removeRegrasps(std::vector<Segment>& segs, const StopCondition& until) {
    bool changed = false;
    for (std::size_t i = 0; i + 2 < segs.size() && !until(); ++i) {
      for (std::size_t j = segs.size() - 1; j >= i + 2 && !until(); --j) {
        if (segs[i].kind == segs[j].kind) continue;
        const VectorX& qa = segs[i].waypoints.front();
        const VectorX& qb = segs[j].waypoints.back();
        const Segment& si = segs[i];
        const Segment& sj = segs[j];
        // The intermediate node holds i's grasp at j's placement, or the reverse.
        const bool transferFirst = si.kind == Segment::Kind::Transfer;
        const int grasp = transferFirst ? si.domain : sj.domain;
        const VectorX& qg = transferFirst ? si.params : sj.params;
        const int placement = transferFirst ? sj.domain : si.domain;
        const VectorX& qp = transferFirst ? sj.params : si.params;
        const int graspBefore = i > 0 && segs[i - 1].kind == Segment::Kind::Transfer ? segs[i - 1].domain : -1;
        const int graspAfter = j + 1 < segs.size() && segs[j + 1].kind == Segment::Kind::Transfer ? segs[j + 1].domain : -1;
        for (const CgcpConfig& mid : intermediates(grasp, qg, placement, qp, midSeed(qa, qb, transferFirst))) {
          std::optional<Segment> first, second;
          if (transferFirst) {
            first = transfer(qa, mid.q, grasp, qg, false);
            if (first) second = transit(mid.q, grasp, qb, graspAfter, placement, qp, false);
          } else {
            first = transit(qa, graspBefore, mid.q, grasp, placement, qp, false);
            if (first) second = transfer(mid.q, qb, grasp, qg, false);
          }
          if (!first || !second) continue;
          segs.erase(segs.begin() + static_cast<std::ptrdiff_t>(i), segs.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          segs.insert(segs.begin() + static_cast<std::ptrdiff_t>(i), {std::move(*first), std::move(*second)});
          changed = true;
          break;
        }
        if (changed) break;
        if (j == i + 2) break;
      }
      if (changed) {
        mergeSegments(segs);
        changed = false;
        i = static_cast<std::size_t>(-1);  // restart: the neighbours changed
      }
    }
    return true;
  }

  void shortcutSegments(std::vector<Segment>& segs, const StopCondition& until) {
    for (std::size_t k = 0; k < segs.size() && !until(); ++k) {
      Segment& s = segs[k];
      if (s.waypoints.size() < 3) continue;
      const ObjectState object = s.kind == Segment::Kind::Transit ? resting(s.domain, s.params) : held(s.domain, s.params);
      StateValidity sv = [&](const VectorX& q) { return ctx.valid(q, object); };
      EdgeValidity ev = [&](const VectorX& a, const VectorX& b) { return straight(a, b, object); };
      s.waypoints = shortcutPath(scene->robot, s.waypoints, sv, ev, rng, until);
    }
  }

  // ---- The query ---------------------------------------------------------------------------
  std::string checkQueryState(const ManipulationState& s) {
    const ObjectState object = s.mode == ManipulationState::Mode::Placed ? resting(s.domain, s.params) : held(s.domain, s.params);
    if (!ctx.valid(s.robot, object)) return "in collision (" + ctx.lastCollision() + ")";
    return {};
  }

  PlannerStatus build(const StopCondition& until, bool untilSolvable) {
    stop = until;
    validatorResolution = false;
    ensureAnchors();
    // Anchors are drawn once per query: without one at the start or the goal, no expansion can
    // connect them.
    // (A stop during the anchors leaves them incomplete: that is an abort, not a finding.)
    if (untilSolvable && !problem.empty() && !stop()) return PlannerStatus::NotConnected;
    while (!stop()) {
      if (untilSolvable && queryConnected()) return PlannerStatus::Solved;
      if (consecutiveFailures >= settings.ntry) return PlannerStatus::Exhausted;
      expandOnce();
    }
    if (untilSolvable && queryConnected()) return PlannerStatus::Solved;
    return stoppedOr(PlannerStatus::Timeout);
  }

  /// Aborted after terminate(), Timeout when the time limit fired, else `otherwise`.
  PlannerStatus stoppedOr(PlannerStatus otherwise) const {
    if (stop.terminated()) return PlannerStatus::Aborted;
    return stop() ? PlannerStatus::Timeout : otherwise;
  }

  // Why the expansion ended without connecting start and goal.
  std::string expansionFailure(PlannerStatus built) const {
    std::string why = built == PlannerStatus::NotConnected ? problem : "";
    if (built == PlannerStatus::Exhausted)
      why += "roadmap expansion: " + std::to_string(settings.ntry) + " consecutive failed expansions (coverage " +
             std::to_string(1.0 - 1.0 / settings.ntry) + ") with start and goal in different components";
    else if (built != PlannerStatus::NotConnected)
      why += std::string("roadmap expansion: ") + (built == PlannerStatus::Aborted ? "stopped" : "time limit reached") +
             " before start and goal were connected (" + std::to_string(graph.componentCount()) + " components, " +
             std::to_string(graph.nodes().size()) + " nodes)";
    if (droppedEdges > 0)
      why += " (" + std::to_string(droppedEdges) + " route edges dropped whose motions the route could not use)";
    return why;
  }

  // The route's motions, anchor links included, into segs, and where each route edge's motions begin
  // (edgeStarts[i]: index in segs of edge i's first segment); -1, or the Type1 edge whose
  // dichotomic transform did not converge.
  int transformRoute(const ManipulationGraph::Route& route, std::vector<Segment>& segs, std::vector<std::size_t>& edgeStarts) {
    segs.assign(1, anchorLinks.at(route.first));
    edgeStarts.clear();
    for (const auto& [eid, forward] : route.edges) {
      edgeStarts.push_back(segs.size());
      if (!edgeSegments(graph.edges()[eid], forward, segs)) return eid;
    }
    edgeStarts.push_back(segs.size());
    segs.push_back(anchorLinks.at(route.last));
    return -1;
  }

  // The route edge whose motions (segs[edgeStarts[i]] up to edgeStarts[i + 1], before merging)
  // hold the motion a -> b; -1 when an anchor link holds it.
  static int edgeHolding(const ManipulationGraph::Route& route, const std::vector<Segment>& segs,
                         const std::vector<std::size_t>& edgeStarts, const VectorX& a, const VectorX& b) {
    for (std::size_t i = 0; i < route.edges.size(); ++i)
      for (std::size_t k = edgeStarts[i]; k < edgeStarts[i + 1]; ++k)
        for (std::size_t w = 1; w < segs[k].waypoints.size(); ++w)
          if (segs[k].waypoints[w - 1] == a && segs[k].waypoints[w] == b) return route.edges[i].first;
    return -1;
  }

  PlanResult solve(const StopCondition& outer) {
    PlanResult result;
    result.start = scene->start;
    result.goal = scene->goal;
    const StopCondition until = outer.withTimeout(settings.timeLimit);
    stop = until;
    auto fail = [&](PlannerStatus s, const std::string& reason) {
      result.solved = false;
      result.status = toString(s);
      result.reason = reason;
      result.stats = statsJson(result);
      return result;
    };
    if (auto p = checkQueryState(scene->start); !p.empty()) return fail(PlannerStatus::InvalidStart, "start state " + p);
    if (auto p = checkQueryState(scene->goal); !p.empty()) return fail(PlannerStatus::InvalidGoal, "goal state " + p);
    stage("expanding");
    std::vector<Segment> segs;
    // A route edge with a motion the route cannot use is dropped, and the graph expands until
    // start and goal connect again without it: a Type1 path with a piece that no transit/transfer
    // pair joins within the dichotomy's depth, or a Type2 motion that is not valid at the
    // validator's resolution and not re-planned there (MobM, seed 67 with
    // transfer_failed_repairs 1). An anchor link that fails so ends the query.
    while (true) {
      const PlannerStatus built = build(until, true);
      if (built != PlannerStatus::Solved)
        return fail(built == PlannerStatus::Exhausted ? PlannerStatus::NotConnected : built, expansionFailure(built));
      stage("query");
      auto route = graph.shortestRoute(startAnchors, goalAnchors);
      if (!route) return fail(PlannerStatus::NotConnected, "graph search found no route");
      stage("transform");
      std::vector<std::size_t> edgeStarts;
      const int unconverged = transformRoute(*route, segs, edgeStarts);
      if (unconverged >= 0 && stop())
        return fail(stoppedOr(PlannerStatus::TransformFailed),
                    "stopped during the dichotomic transform of Type1 edge " + std::to_string(unconverged));
      // Type2 edges carry their motions, so a route of them transforms without polling: Stop is
      // honoured here rather than left to the certification's first failing motion.
      if (stop.terminated()) return fail(PlannerStatus::Aborted, "stopped during the dichotomic transform");
      int drop = unconverged;
      if (drop < 0) {
        const std::vector<Segment> unmerged = segs;
        mergeSegments(segs);
        stage("certification");
        std::pair<VectorX, VectorX> unplanned;
        const auto why = certify(segs, unplanned);
        if (!why) break;
        if (stop()) return fail(stoppedOr(PlannerStatus::TransformFailed), *why);
        drop = edgeHolding(*route, unmerged, edgeStarts, unplanned.first, unplanned.second);
        if (drop < 0) return fail(PlannerStatus::TransformFailed, *why);
      }
      graph.removeEdge(drop);
      ++droppedEdges;
      stage("expanding");
    }
    const int rawSegments = static_cast<int>(segs.size());
    stage("smoothing");
    // Bounded by its attempts (ShortcutOptions, one pass of re-grasp removal), not by a share of
    // the clock, so that a seed gives the same path on any machine; the time limit firing here
    // keeps what is smoothed so far (Stop aborts, at the validation below).
    const std::uint64_t smoothingFrom = ctx.counters.checks;
    const Stopwatch smoothingClock;
    removeRegrasps(segs, until);
    shortcutSegments(segs, until);
    smoothingChecks += ctx.counters.checks - smoothingFrom;
    smoothingTime += smoothingClock.seconds();
    result.path.segments = std::move(segs);
    result.solved = true;
    stage("validation");
    // The time limit does not cut the validation short (a path found is worth its verdict, and
    // the pass is linear in its length); Stop does, and then nothing unvalidated is returned.
    PathValidator validator(scene);
    const ValidationReport report = validator.validate(result, StopCondition::predicate([&] { return until.terminated(); }));
    if (report.stopped) {
      result.path.segments.clear();
      return fail(PlannerStatus::Aborted, "stopped before the path was validated: " + report.first.what);
    }
    if (!report.valid) {
      result.solved = false;
      result.status = "invalid_path";
      result.reason = "path validator: " + report.first.describe();
    } else {
      result.status = toString(PlannerStatus::Solved);
    }
    result.stats = statsJson(result);
    result.stats["segments_before_smoothing"] = rawSegments;
    result.stats["certification_replans"] = replanned;
    return result;
  }

  nlohmann::json statsJson(const PlanResult& r) const {
    const ConnectionStats& cs = connection.stats();
    nlohmann::json j;
    j["total_time_s"] = clock.seconds();
    j["cgcp_time_s"] = cgcpTime;
    j["connection_time_s"] = connectionTime;
    j["collision_checks"] = ctx.counters.checks;
    j["certified_states"] = ctx.counters.certifiedStates;
    j["distance_queries"] = ctx.counters.distanceQueries;
    j["local_cgcp_paths"] = type1.pathsTested();
    j["transit_transfer_paths"] = transitTransferPaths;
    j["dynamic_updates"] = cs.dynamicUpdates;
    j["static_roadmap_time_s"] = connection.roadmapInfo().seconds;
    j["static_roadmap_checks"] = connection.roadmapInfo().checks;
    j["static_roadmap_lazy_edges"] = cs.lazyEdges;
    j["static_roadmap_lazy_checks"] = cs.lazyEdgeChecks;
    j["failed_connection_queries"] = failedQueries;
    j["failed_connection_checks"] = failedQueryChecks;
    j["skipped_queries"] = skippedQueries;
    j["smoothing_time_s"] = smoothingTime;
    j["smoothing_checks"] = smoothingChecks;
    j["manipulation_nodes"] = graph.nodes().size();
    j["manipulation_paths"] = graph.edges().size();
    j["dropped_edges"] = droppedEdges;
    j["components"] = graph.componentCount();
    j["iterations"] = iterations;
    j["regrasps"] = r.path.regrasps();
    j["segments"] = r.path.segments.size();
    j["path_length"] = r.path.length(scene->robot);
    j["seed"] = settings.seed;
    j["alpha"] = settings.alpha;
    j["ntry"] = settings.ntry;
    return j;
  }
};

ManipulationPlanner::ManipulationPlanner(std::shared_ptr<const Scene> scene, const PlannerSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(scene), settings)) {}
ManipulationPlanner::~ManipulationPlanner() = default;

void ManipulationPlanner::setObserver(PlannerObserver* observer) { impl_->observer = observer; }
ExpansionEvent ManipulationPlanner::expand(const StopCondition& stop) {
  impl_->stop = stop;
  return impl_->expandOnce();
}
PlannerStatus ManipulationPlanner::buildGraph(const StopCondition& stop, bool untilSolvable) {
  return impl_->build(stop, untilSolvable);
}
PlanResult ManipulationPlanner::solve(const StopCondition& stop) { return impl_->solve(stop); }
std::optional<std::vector<Segment>> ManipulationPlanner::transformType1(const CgcpConfig& a, const CgcpConfig& b) {
  std::vector<Segment> out;
  impl_->stop = StopCondition::timeout(impl_->settings.timeLimit);
  if (!impl_->transform(a, b, 0, out)) return std::nullopt;
  impl_->mergeSegments(out);
  return out;
}
void ManipulationPlanner::clearQuery() {
  // Anchors stay in the graph as ordinary nodes; the next query seeds its own.
  impl_->startAnchors.clear();
  impl_->goalAnchors.clear();
  impl_->anchorLinks.clear();
  impl_->anchorsReady = false;
}
const Scene& ManipulationPlanner::scene() const { return *impl_->scene; }

PlannerStats ManipulationPlanner::stats() const {
  PlannerStats s;
  const Impl& i = *impl_;
  s.totalTime = i.clock.seconds();
  s.cgcpTime = i.cgcpTime;
  s.connectionTime = i.connectionTime;
  s.collisionChecks = i.ctx.counters.checks;
  s.smoothingChecks = i.smoothingChecks;
  s.smoothingTime = i.smoothingTime;
  s.certifiedStates = i.ctx.counters.certifiedStates;
  s.localCgcpPaths = i.type1.pathsTested();
  s.transitTransferPaths = i.transitTransferPaths;
  s.dynamicUpdates = i.connection.stats().dynamicUpdates;
  s.manipulationNodes = static_cast<int>(i.graph.nodes().size());
  s.manipulationPaths = static_cast<int>(i.graph.edges().size());
  s.components = i.graph.componentCount();
  s.iterations = i.iterations;
  s.consecutiveFailures = i.consecutiveFailures;
  return s;
}

RoadmapSnapshot ManipulationPlanner::snapshot() const {
  const Impl& i = *impl_;
  RoadmapSnapshot snap;
  snap.iteration = i.iterations;
  snap.components = i.graph.componentCount();
  for (std::size_t n = 0; n < i.graph.nodes().size(); ++n) {
    const MgNode& node = i.graph.nodes()[n];
    RoadmapSnapshot::Node sn;
    sn.id = static_cast<int>(n);
    sn.component = i.graph.component(sn.id);
    sn.grasp = node.config.grasp;
    sn.placement = node.config.placement;
    sn.objectPosition = cgcpObjectPose(*i.scene, node.config).translation();
    sn.toolPosition = cgcpToolTarget(*i.scene, node.config).translation();
    sn.q = node.config.q;
    snap.nodes.push_back(std::move(sn));
  }
  for (const MgEdge& e : i.graph.edges()) {
    RoadmapSnapshot::Edge se;
    se.a = e.a;
    se.b = e.b;
    se.type = e.type;
    se.objectTrace = e.objectTrace;
    se.toolTrace = e.toolTrace;
    snap.edges.push_back(std::move(se));
  }
  return snap;
}

}  // namespace regrasp
