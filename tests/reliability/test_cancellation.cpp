// Cancellation: ManipulationPlanner::solve runs on a worker thread while the test thread calls
// StopCondition::terminate() in each planner stage (the observer says which one is running)
// and measures the time until solve returns. The studio's Stop button does exactly this.
//
// The bound is the 100 ms for an optimised build; sanitizer builds run the same code
// several times slower, so the bound scales with them (kSlowdown). These tests are RUN_SERIAL:
// a latency measured beside other CPU-bound tests measures the scheduler.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "regrasp/manip/planner.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

#if defined(__SANITIZE_THREAD__)
constexpr double kSlowdown = 10.0;
#elif defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 4.0;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr double kSlowdown = 10.0;
#elif __has_feature(address_sanitizer)
constexpr double kSlowdown = 4.0;
#else
constexpr double kSlowdown = 1.0;
#endif
#else
constexpr double kSlowdown = 1.0;
#endif
constexpr double kBound = 0.100 * kSlowdown;  // s from terminate() to solve() returning

// What the planner reported, in order, with the adjacency of each expansion.
class Probe : public PlannerObserver {
public:
  void onStage(const std::string& stage) override {
    std::lock_guard<std::mutex> lock(m_);
    stages_.push_back(stage);
    ++events_;
    cv_.notify_all();
  }
  void onExpansion(const ExpansionEvent& e) override {
    std::lock_guard<std::mutex> lock(m_);
    lastExpansion_ = e;
    ++expansions_;
    ++events_;
    cv_.notify_all();
  }
  void finished() {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
    cv_.notify_all();
  }
  /// Waits until `stage` was reported (or `expansions` iterations ran); false if solve returned
  /// first or `seconds` passed.
  bool waitFor(const std::string& stage, int expansions, double seconds) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, std::chrono::duration<double>(seconds), [&] {
      return done_ || (stage.empty() ? expansions_ >= expansions
                                     : std::find(stages_.begin(), stages_.end(), stage) != stages_.end());
    }) && !done_;
  }
  std::string lastStage() {
    std::lock_guard<std::mutex> lock(m_);
    return stages_.empty() ? "" : stages_.back();
  }
  int events() {
    std::lock_guard<std::mutex> lock(m_);
    return events_;
  }
  int expansions() {
    std::lock_guard<std::mutex> lock(m_);
    return expansions_;
  }
  ExpansionEvent lastExpansion() {
    std::lock_guard<std::mutex> lock(m_);
    return lastExpansion_;
  }

private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::string> stages_;
  ExpansionEvent lastExpansion_;
  int events_ = 0, expansions_ = 0;
  bool done_ = false;
};

struct Cancellation {
  bool reached = false;         // the trigger happened before solve returned
  double latency = 0.0;         // s from terminate() to solve() returning
  std::string stageAtStop;      // last stage reported before terminate()
  int eventsAtStop = 0;
  std::optional<ExpansionEvent> interrupted;  // the iteration cut short, if terminate() cut one
  PlanResult result;
};

// Runs solve on a worker thread, waits for `stage` (or, when empty, for `expansions` more
// iterations), lets it run `delay` seconds more, then terminates and times the return.
Cancellation cancelDuring(ManipulationPlanner& planner, const std::string& stage, int expansions, double delay) {
  Probe probe;
  planner.setObserver(&probe);
  StopCondition stop;
  Cancellation c;
  std::thread worker([&] {
    c.result = planner.solve(stop);
    probe.finished();
  });
  c.reached = probe.waitFor(stage, probe.expansions() + expansions, 120.0);
  if (c.reached) std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  c.stageAtStop = probe.lastStage();
  c.eventsAtStop = probe.events();
  const int expansionsAtStop = probe.expansions();
  const Stopwatch clock;
  stop.terminate();
  worker.join();
  c.latency = clock.seconds();
  planner.setObserver(nullptr);
  c.interrupted = probe.expansions() > expansionsAtStop ? probe.lastExpansion() : std::optional<ExpansionEvent>();
  std::cout << "  [cancel] '" << (stage.empty() ? "expansion" : stage) << "': stopped in '" << c.stageAtStop
            << "' after " << c.eventsAtStop << " events";
  if (c.interrupted)
    std::cout << " (interrupted a " << (c.interrupted->adjacency == Adjacency::Type1 ? "Type1" : "Type2") << " iteration: "
              << (c.interrupted->outcome == ExpansionEvent::Outcome::NoSample ? "NEW_CONFIG" : "TEST_CONNECTIONS") << ")";
  std::cout << "; returned in " << c.latency * 1e3 << " ms, status " << c.result.status << "\n";
  return c;
}

std::shared_ptr<const Scene> scene(const std::string& name) { return loadScene(sourcePath("scenes/" + name + "/scene.yaml")); }

PlannerSettings settingsOf(const Scene& s, double alpha, int roadmapNodes = -1) {
  PlannerSettings p = s.planner;
  p.alpha = alpha;
  p.timeLimit = 300;  // terminate() ends each run, long before this
  if (roadmapNodes >= 0) p.staticRoadmapNodes = roadmapNodes;  // a quicker warm-up
  return p;
}

// Expands the graph on the test thread first (the roadmap and the query anchors then exist),
// so that the measured expansion is one in the middle of a run.
void warmUp(ManipulationPlanner& planner, int iterations) {
  int n = 0;
  struct Count : PlannerObserver {
    int* n;
    void onExpansion(const ExpansionEvent&) override { ++*n; }
  } count;
  count.n = &n;
  planner.setObserver(&count);
  (void)planner.buildGraph(StopCondition::predicate([&] { return n >= iterations; }), true);
  planner.setObserver(nullptr);
}

// The iterations of a run, with the time each ended (s since the first began).
class IterationLog : public PlannerObserver {
public:
  void onExpansion(const ExpansionEvent& e) override {
    events.push_back(e);
    ends.push_back(clock.seconds());
  }
  std::vector<ExpansionEvent> events;
  std::vector<double> ends;
  Stopwatch clock;
};

// Cancels iteration `target` of a run in the middle of its TEST_CONNECTIONS with `adjacency`.
// Runs are deterministic (same seed, same iterations), so a first run on the test thread finds
// an iteration of that kind and how long it takes; a second run, on the worker thread, is
// terminated halfway through the same iteration.
void cancelMidIteration(const std::string& sceneName, double alpha, Adjacency adjacency) {
  auto s = scene(sceneName);
  const PlannerSettings settings = settingsOf(*s, alpha, 60);
  constexpr int kIterations = 12;
  IterationLog log;
  {
    ManipulationPlanner first(s, settings);
    first.setObserver(&log);
    (void)first.buildGraph(StopCondition::predicate([&] { return log.events.size() >= kIterations; }), true);
    first.setObserver(nullptr);
  }
  int target = -1;  // index into log.events of the longest iteration of that kind
  double longest = 0.0;
  for (std::size_t i = 1; i < log.events.size(); ++i) {
    const double d = log.ends[i] - log.ends[i - 1];
    if (log.events[i].adjacency == adjacency && log.events[i].outcome != ExpansionEvent::Outcome::NoSample && d > longest) {
      longest = d;
      target = static_cast<int>(i);
    }
  }
  ASSERT_GE(target, 1) << "no " << (adjacency == Adjacency::Type1 ? "Type1" : "Type2") << " iteration tested connections in "
                       << log.events.size() << " iterations";
  ManipulationPlanner second(s, settings);
  const Cancellation c = cancelDuring(second, "", target, 0.5 * longest);
  ASSERT_TRUE(c.reached) << c.result.status;
  EXPECT_EQ(c.result.status, "aborted") << c.result.reason;
  EXPECT_LT(c.latency, kBound) << "iteration " << target + 1 << " of " << longest * 1e3 << " ms";
  ASSERT_TRUE(c.interrupted) << "terminate() fell between iterations";
  EXPECT_EQ(c.interrupted->iteration, target + 1);  // the same iteration as in the first run
  EXPECT_EQ(c.interrupted->adjacency, adjacency);
}

}  // namespace

TEST(Cancellation, DuringTheStaticRoadmapBuild) {
  auto s = scene("cage");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9));
  const Cancellation c = cancelDuring(planner, "static roadmap", 0, 0.005);
  ASSERT_TRUE(c.reached) << "the planner returned before building its static roadmap: " << c.result.status;
  EXPECT_EQ(c.stageAtStop, "static roadmap");
  EXPECT_EQ(c.result.status, "aborted") << c.result.reason;
  EXPECT_LT(c.latency, kBound);
}

TEST(Cancellation, DuringTheQueryAnchors) {
  // Transit and transfer queries from the start and to the goal, on a built static roadmap: a
  // first query builds it, clearQuery() drops that query's anchors, the second query re-draws them.
  auto s = scene("cage");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9, 60));
  warmUp(planner, 1);
  planner.clearQuery();
  for (double delay : {0.005, 0.05}) {
    const Cancellation c = cancelDuring(planner, "query anchors", 0, delay);
    ASSERT_TRUE(c.reached) << c.result.status;
    EXPECT_EQ(c.stageAtStop, "query anchors");
    EXPECT_EQ(c.result.status, "aborted") << c.result.reason;
    EXPECT_LT(c.latency, kBound) << "delay " << delay;
    planner.clearQuery();
  }
}


TEST(Cancellation, DuringCgcpExpansion) {
  // NEW_CONFIG in CG∩CP, then Type1 (CG∩CP) local paths to the components.
  cancelMidIteration("cage", 1.0, Adjacency::Type1);
}

TEST(Cancellation, DuringType2ConnectionQueries) {
  // alpha = 0: every iteration tests Type2 adjacency, i.e. transit and transfer queries.
  cancelMidIteration("cage", 0.0, Adjacency::Type2);
}

class AfterTheGraph : public ::testing::TestWithParam<const char*> {};

TEST_P(AfterTheGraph, CancelsWithinTheBound) {
  // The Wall scene solves in seconds: the query, the dichotomic transform, smoothing and
  // validation are reached.
  auto s = scene("wall");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9));
  const Cancellation c = cancelDuring(planner, GetParam(), 0, 0.0);
  if (!c.reached) GTEST_SKIP() << "stage '" << GetParam() << "' not reached: " << c.result.status << " " << c.result.reason;
  EXPECT_LT(c.latency, kBound);
  EXPECT_NE(c.result.status, "timeout") << c.result.reason;
}

INSTANTIATE_TEST_SUITE_P(Wall, AfterTheGraph, ::testing::Values("transform", "smoothing", "validation"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(Cancellation, TerminateBeforeSolveReturnsAtOnce) {
  auto s = scene("wall");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9));
  StopCondition stop;
  stop.terminate();
  const Stopwatch clock;
  const PlanResult r = planner.solve(stop);
  EXPECT_EQ(r.status, "aborted") << r.reason;
  EXPECT_LT(clock.seconds(), kBound);
}
