// Cancellation: ManipulationPlanner::solve runs on a worker thread while the test thread calls
// StopCondition::terminate() in each planner stage (the observer says which one is running)
// and measures the time until solve returns. The studio's Stop button does exactly this.
//
// The bound is the 100 ms for an optimised build; sanitizer builds run the same code
// several times slower, so the bound scales with them (kSanitizerSlowdown). These tests are RUN_SERIAL:
// a latency measured beside other CPU-bound tests measures the scheduler. Stage stops bound the
// worker's CPU time after the stop by it, and its wall time by four times it.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include <pthread.h>
#include <time.h>

#include "regrasp/manip/planner.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

constexpr double kBound = 0.100 * kSanitizerSlowdown;  // s from terminate() to solve() returning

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
  double latency = 0.0;         // s of the worker's CPU time from terminate() to solve() returning
  double wallLatency = 0.0;     // s of wall time, the same span (scheduler delays included)
  std::string stageAtStop;      // last stage reported before terminate()
  int eventsAtStop = 0;
  std::optional<ExpansionEvent> interrupted;  // the iteration cut short, if terminate() cut one
  PlanResult result;
};

// Runs solve on a worker thread, waits for `stage` (or, when empty, for `expansions` more
// iterations), lets it run `delay` seconds more, then terminates and times the return.
double cpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

Cancellation cancelDuring(ManipulationPlanner& planner, const std::string& stage, int expansions, double delay) {
  Probe probe;
  planner.setObserver(&probe);
  StopCondition stop;
  Cancellation c;
  double cpuAtReturn = 0.0;
  std::thread worker([&] {
    c.result = planner.solve(stop);
    cpuAtReturn = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    probe.finished();
  });
  clockid_t workerClock{};
  pthread_getcpuclockid(worker.native_handle(), &workerClock);
  c.reached = probe.waitFor(stage, probe.expansions() + expansions, 120.0);
  if (c.reached) std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  c.stageAtStop = probe.lastStage();
  c.eventsAtStop = probe.events();
  const int expansionsAtStop = probe.expansions();
  const Stopwatch clock;
  const double cpuAtStop = cpuSeconds(workerClock);
  stop.terminate();
  worker.join();
  c.wallLatency = clock.seconds();
  // The work the planner did after the stop: what polling often bounds. The wall time adds
  // however long the scheduler kept the worker waiting (once 100 ms under a serial ctest run).
  c.latency = cpuAtReturn - cpuAtStop;
  planner.setObserver(nullptr);
  c.interrupted = probe.expansions() > expansionsAtStop ? probe.lastExpansion() : std::optional<ExpansionEvent>();
  std::cout << "  [cancel] '" << (stage.empty() ? "expansion" : stage) << "': stopped in '" << c.stageAtStop
            << "' after " << c.eventsAtStop << " events";
  if (c.interrupted)
    std::cout << " (interrupted a " << (c.interrupted->adjacency == Adjacency::Type1 ? "Type1" : "Type2") << " iteration: "
              << (c.interrupted->outcome == ExpansionEvent::Outcome::NoSample ? "NEW_CONFIG" : "TEST_CONNECTIONS") << ")";
  std::cout << "; returned in " << c.wallLatency * 1e3 << " ms (" << c.latency * 1e3 << " ms of CPU), status "
            << c.result.status << "\n";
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

// The polls of the stop condition in each iteration of a run. Runs are deterministic (same seed,
// same iterations, same polls), so poll k of iteration i names one point of the planner's work in
// every run with that seed: the test stops there rather than at a wall-clock time.
class PollLog : public PlannerObserver {
public:
  struct Iteration {
    ExpansionEvent event;
    double seconds = 0.0;  // from the previous iteration's end
    int polls = 0;
    int pollBeforeLongestGap = 0;  // 1-based; 0 when the iteration polled fewer than twice
    double longestGap = 0.0;       // s between that poll and the next one of the same iteration
  };
  // The predicate to poll (it never stops by itself) and the observer to register.
  StopCondition counting(int iterations) {
    return StopCondition::predicate([this, iterations] {
      const double now = clock_.seconds();
      ++current_.polls;
      if (current_.polls >= 2 && now - lastPoll_ > current_.longestGap) {
        current_.longestGap = now - lastPoll_;
        current_.pollBeforeLongestGap = current_.polls - 1;
      }
      lastPoll_ = now;
      return static_cast<int>(iterations_.size()) >= iterations;
    });
  }
  void onExpansion(const ExpansionEvent& e) override {
    const double now = clock_.seconds();
    current_.event = e;
    current_.seconds = now - lastEnd_;
    iterations_.push_back(current_);
    current_ = Iteration();
    lastEnd_ = now;
  }
  const std::vector<Iteration>& iterations() const { return iterations_; }

private:
  std::vector<Iteration> iterations_;
  Iteration current_;
  Stopwatch clock_;
  double lastPoll_ = 0.0, lastEnd_ = 0.0;
};

// Holds the worker thread inside poll `poll` of iteration `iteration` (1-based) until the test
// thread has called terminate(): that poll said "go on", so the planner only sees the request
// at its next poll, the full gap later. No sleep, no race with the scheduler.
class PollGate : public PlannerObserver {
public:
  PollGate(int iteration, int poll) : iteration_(iteration), poll_(poll) {}
  StopCondition condition() {
    return StopCondition::predicate([this] {
      std::unique_lock<std::mutex> lock(m_);
      if (expansions_ == iteration_ - 1 && ++polls_ == poll_) {
        held_ = true;
        cv_.notify_all();
        cv_.wait(lock, [&] { return released_; });
      }
      return false;
    });
  }
  void onExpansion(const ExpansionEvent& e) override {
    std::lock_guard<std::mutex> lock(m_);
    ++expansions_;
    if (held_ && !interrupted_) interrupted_ = e;
    if (!held_ && expansions_ >= iteration_) {  // the iteration polled less than in the first run
      missed_ = true;
      cv_.notify_all();
    }
  }
  void finished() {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
    cv_.notify_all();
  }
  /// Waits until the worker is held at the poll; false if solve returned or the iteration ended
  /// first.
  bool waitHeld(double seconds) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return done_ || held_ || missed_; });
    return held_;
  }
  void release() {
    std::lock_guard<std::mutex> lock(m_);
    released_ = true;
    cv_.notify_all();
  }
  int expansions() {
    std::lock_guard<std::mutex> lock(m_);
    return expansions_;
  }
  std::optional<ExpansionEvent> interrupted() {
    std::lock_guard<std::mutex> lock(m_);
    return interrupted_;
  }

private:
  const int iteration_, poll_;
  std::mutex m_;
  std::condition_variable cv_;
  int expansions_ = 0, polls_ = 0;
  bool held_ = false, released_ = false, done_ = false, missed_ = false;
  std::optional<ExpansionEvent> interrupted_;  // the first iteration to end after the hold
};

// Cancels an iteration of a run in the middle of its TEST_CONNECTIONS with `adjacency`. A first
// run on the test thread logs the polls of each iteration; the iteration of that kind with the
// most polls is the target, and in it the poll followed by the longest gap before the next poll
// (the worst moment to ask for a stop). A second run with the same seed, on the worker thread, is held in
// that same poll, terminated, released, and timed until solve returns.
void cancelMidIteration(const std::string& sceneName, double alpha, Adjacency adjacency) {
  auto s = scene(sceneName);
  const PlannerSettings settings = settingsOf(*s, alpha, 60);
  constexpr int kIterations = 12;
  PollLog log;
  {
    ManipulationPlanner first(s, settings);
    first.setObserver(&log);
    (void)first.buildGraph(log.counting(kIterations), true);
    first.setObserver(nullptr);
  }
  const auto& its = log.iterations();
  int target = -1;  // index into its: the iteration of that kind with the most polls (the first of equals)
  for (std::size_t i = 1; i < its.size(); ++i)
    if (its[i].event.adjacency == adjacency && its[i].event.outcome != ExpansionEvent::Outcome::NoSample &&
        its[i].pollBeforeLongestGap > 0 && (target < 0 || its[i].polls > its[target].polls))
      target = static_cast<int>(i);
  ASSERT_GE(target, 1) << "no " << (adjacency == Adjacency::Type1 ? "Type1" : "Type2") << " iteration tested connections in "
                       << its.size() << " iterations";
  const PollLog::Iteration& aim = its[target];
  ASSERT_EQ(aim.event.iteration, target + 1);
  std::cout << "  [cancel] target: iteration " << aim.event.iteration << " (" << aim.seconds * 1e3 << " ms, " << aim.polls
            << " polls), held at poll " << aim.pollBeforeLongestGap << " (next poll " << aim.longestGap * 1e3
            << " ms later in the first run)\n";

  ManipulationPlanner second(s, settings);
  PollGate gate(aim.event.iteration, aim.pollBeforeLongestGap);
  second.setObserver(&gate);
  const StopCondition stop = gate.condition();
  PlanResult result;
  std::thread worker([&] {
    result = second.solve(stop);
    gate.finished();
  });
  const bool held = gate.waitHeld(120.0);
  const Stopwatch clock;
  stop.terminate();
  gate.release();
  worker.join();
  const double latency = clock.seconds();
  second.setObserver(nullptr);
  std::cout << "  [cancel] returned in " << latency * 1e3 << " ms, status " << result.status << "\n";

  ASSERT_TRUE(held) << "solve returned before iteration " << aim.event.iteration << " reached poll "
                    << aim.pollBeforeLongestGap << " (" << gate.expansions() << " iterations): " << result.status;
  EXPECT_EQ(result.status, "aborted") << result.reason;
  EXPECT_LT(latency, kBound) << "iteration " << aim.event.iteration << ", poll " << aim.pollBeforeLongestGap << " of "
                             << aim.polls;
  const std::optional<ExpansionEvent> cut = gate.interrupted();
  ASSERT_TRUE(cut) << "no iteration ended after terminate()";
  // The iteration held is the first run's (the same polls led to it) and the planner began no
  // other after the stop.
  EXPECT_EQ(cut->iteration, aim.event.iteration);
  EXPECT_EQ(cut->adjacency, adjacency);
  EXPECT_EQ(gate.expansions(), aim.event.iteration);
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
  EXPECT_LT(c.wallLatency, 4 * kBound);
}

TEST(Cancellation, DuringTheQueryAnchors) {
  // Transit and transfer queries from the start and to the goal, on a built static roadmap: a
  // first query builds it, clearQuery() drops that query's anchors, the second query re-draws them.
  auto s = scene("cage");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9, 60));
  warmUp(planner, 1);
  planner.clearQuery();
  // The anchors take ~0.1 s here, a fraction of it on a fast machine: stop early in them.
  for (double delay : {0.002, 0.01}) {
    const Cancellation c = cancelDuring(planner, "query anchors", 0, delay);
    ASSERT_TRUE(c.reached) << c.result.status;
    EXPECT_EQ(c.stageAtStop, "query anchors");
    EXPECT_EQ(c.result.status, "aborted") << c.result.reason;
    EXPECT_LT(c.latency, kBound) << "delay " << delay;
    EXPECT_LT(c.wallLatency, 4 * kBound) << "delay " << delay;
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
  // validation are reached (certification too). From the transform on, a Stop returns no path:
  // what is not validated is not returned.
  auto s = scene("wall");
  ManipulationPlanner planner(s, settingsOf(*s, 0.9));
  const Cancellation c = cancelDuring(planner, GetParam(), 0, 0.0);
  if (!c.reached) GTEST_SKIP() << "stage '" << GetParam() << "' not reached: " << c.result.status << " " << c.result.reason;
  EXPECT_LT(c.latency, kBound);
  EXPECT_LT(c.wallLatency, 4 * kBound);
  EXPECT_EQ(c.result.status, "aborted") << c.result.reason;
  EXPECT_FALSE(c.result.solved);
  EXPECT_TRUE(c.result.path.segments.empty());
}

INSTANTIATE_TEST_SUITE_P(Wall, AfterTheGraph, ::testing::Values("transform", "certification", "smoothing", "validation"),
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
