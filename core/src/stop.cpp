#include "regrasp/stop.h"

#include <cmath>

namespace regrasp {

StopCondition::StopCondition() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

StopCondition StopCondition::timeout(double seconds) { return StopCondition().withTimeout(seconds); }

StopCondition StopCondition::predicate(std::function<bool()> pred) {
  StopCondition c;
  c.pred_ = std::move(pred);
  return c;
}

bool StopCondition::operator()() const {
  if (flag_->load(std::memory_order_relaxed)) return true;
  return pred_ && pred_();
}

StopCondition StopCondition::operator||(const StopCondition& other) const {
  StopCondition c;
  c.flag_ = flag_;
  auto mine = pred_;
  c.pred_ = [mine, other] { return (mine && mine()) || other(); };
  return c;
}

StopCondition StopCondition::withTimeout(double seconds) const {
  StopCondition c;
  c.flag_ = flag_;
  auto mine = pred_;
  // A span past a century (infinity included) never ends: as nanoseconds it would overflow the
  // clock (undefined behaviour, in practice a deadline in the past). NaN has already expired.
  if (std::isnan(seconds)) seconds = 0.0;
  if (seconds >= 3.0e9) {
    c.pred_ = [mine] { return mine && mine(); };
    return c;
  }
  auto deadline = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(seconds));
  c.pred_ = [mine, deadline] {
    return (mine && mine()) || std::chrono::steady_clock::now() >= deadline;
  };
  return c;
}

}  // namespace regrasp
