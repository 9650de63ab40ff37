#pragma once
// Composable stop conditions (after OMPL's PlannerTerminationCondition, with an atomic flag).
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>

namespace regrasp {

/// A cheap, copyable predicate saying when a planner must return. Copies share the
/// terminate() flag, so another thread (the studio's Stop button) may end a running loop.
class StopCondition {
public:
  /// Never stops by itself; only terminate() ends it.
  StopCondition();
  /// Stops once `seconds` have elapsed from now (or on terminate()).
  static StopCondition timeout(double seconds);
  /// Stops when `pred` returns true (or on terminate()).
  static StopCondition predicate(std::function<bool()> pred);

  /// True when the loop must end. Cheap: call it every iteration.
  bool operator()() const;
  /// Ask every copy to stop; thread-safe.
  void terminate() const { flag_->store(true, std::memory_order_relaxed); }
  bool terminated() const { return flag_->load(std::memory_order_relaxed); }
  /// A condition that stops when this one or `other` does; terminate() reaches this one's flag.
  StopCondition operator||(const StopCondition& other) const;
  /// A condition that also stops after `seconds` from now; shares this one's flag.
  StopCondition withTimeout(double seconds) const;

private:
  std::shared_ptr<std::atomic<bool>> flag_;
  std::function<bool()> pred_;
};

/// Wall-clock stopwatch (steady clock).
class Stopwatch {
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace regrasp
