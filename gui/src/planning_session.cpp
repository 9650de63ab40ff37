#include "regrasp/gui/planning_session.h"

#include <QMetaObject>
#include <QThread>
#include <exception>

namespace regrasp::gui {

// ---------------------------------------------------------------------------------------------
// Worker (worker thread)

class PlannerWorker::Observer final : public PlannerObserver {
public:
  explicit Observer(PlannerWorker& worker) : worker_(worker) {}
  void onExpansion(const ExpansionEvent& event) override { worker_.observed(event); }
  void onStage(const std::string& stage) override {
    emit worker_.stage(worker_.generation_, QString::fromStdString(stage));
  }

private:
  PlannerWorker& worker_;
};

PlannerWorker::PlannerWorker(PlannerFactory factory, double reportInterval)
    : factory_(std::move(factory)), reportInterval_(reportInterval),
      observer_(std::make_unique<Observer>(*this)) {
  // Evaluated on the worker thread only (the planner runs there), so armed_ needs no lock; the
  // commands' own conditions carry the atomic flag the GUI thread sets.
  plannerStop_ = StopCondition::predicate([this] {
    if (!armed_) return false;
    if ((*armed_)()) return true;
    return armedLimit_ > 0 && armedClock_ && armedClock_->seconds() > armedLimit_;
  });
}

PlannerWorker::~PlannerWorker() = default;

void PlannerWorker::arm(const StopCondition& stop, double timeLimit) {
  armed_ = stop;
  armedClock_.emplace();
  armedLimit_ = timeLimit;
}

void PlannerWorker::disarm() {
  armed_.reset();
  armedClock_.reset();
  armedLimit_ = 0.0;
  observing_ = false;
}

void PlannerWorker::reset(int generation, std::shared_ptr<const Scene> scene,
                          PlannerSettings settings) {
  generation_ = generation;
  planner_.reset();
  pending_.clear();
  scene_ = std::move(scene);
  settings_ = settings;
  emit resetDone(generation);
}

bool PlannerWorker::ensurePlanner(int generation) {
  generation_ = generation;
  if (planner_) return true;
  if (!scene_) {
    emit failed(generation, QStringLiteral("no scene loaded"));
    return false;
  }
  emit stage(generation, QStringLiteral("preparing planner"));
  planner_ = factory_(scene_, settings_);
  planner_->setObserver(observer_.get());
  sinceReport_.start();
  return true;
}

void PlannerWorker::observed(const ExpansionEvent& event) {
  if (!observing_) return;
  pending_.push_back(event);
  // Called at the end of an iteration, where the graph is consistent: safe to snapshot.
  flush(generation_, false);
}

void PlannerWorker::flush(int generation, bool force) {
  if (!planner_) return;
  if (!force && sinceReport_.isValid() && sinceReport_.elapsed() < reportInterval_ * 1000.0) return;
  Progress p;
  p.generation = generation;
  p.events.swap(pending_);
  p.snapshot = std::make_shared<const RoadmapSnapshot>(planner_->snapshot());
  p.stats = planner_->stats();
  sinceReport_.restart();
  emit progress(p);
}

void PlannerWorker::expand(int generation, int count, StopCondition stop) {
  try {
    if (!ensurePlanner(generation)) return emit finished(generation, QStringLiteral("failed"));
    QString status;
    if (count < 0) {
      // Run: the planner's own loop, which polls the condition inside each iteration too.
      arm(stop, settings_.timeLimit);
      observing_ = true;
      const PlannerStatus built = planner_->buildGraph(plannerStop_, false);
      status = built == PlannerStatus::Exhausted
                   ? QStringLiteral("converged (%1 consecutive failures)").arg(settings_.ntry)
               : stop.terminated() ? QStringLiteral("stopped")
                                   : QStringLiteral("time limit");
    } else {
      // Exactly `count` iterations (Step, --run-steps), whatever the coverage; each polls the
      // command's condition inside it, so Stop does not wait for a long iteration to end.
      arm(stop, 0.0);
      for (int i = 0; i < count && !stop(); ++i) {
        pending_.push_back(planner_->expand(plannerStop_));
        flush(generation, false);
      }
      status = stop.terminated() ? QStringLiteral("stopped") : QStringLiteral("done");
    }
    disarm();
    flush(generation, true);
    emit finished(generation, status);
  } catch (const std::exception& e) {
    disarm();
    emit failed(generation, QString::fromStdString(e.what()));
    emit finished(generation, QStringLiteral("failed"));
  }
}

void PlannerWorker::solve(int generation, StopCondition stop) {
  try {
    if (!ensurePlanner(generation)) return emit finished(generation, QStringLiteral("failed"));
    arm(stop, 0.0);  // the planner applies its own time limit to a query
    observing_ = true;
    PlanResult result = planner_->solve(plannerStop_);
    disarm();
    flush(generation, true);
    const QString status = QString::fromStdString(result.status);
    emit solved(generation, std::move(result));
    emit finished(generation, status);
  } catch (const std::exception& e) {
    disarm();
    emit failed(generation, QString::fromStdString(e.what()));
    emit finished(generation, QStringLiteral("failed"));
  }
}

// ---------------------------------------------------------------------------------------------
// Session (GUI thread)

PlanningSession::PlanningSession(PlannerFactory factory, QObject* parent)
    : QObject(parent), factory_(std::move(factory)) {
  qRegisterMetaType<regrasp::gui::Progress>();
  qRegisterMetaType<regrasp::PlanResult>();
  qRegisterMetaType<regrasp::gui::PlanningSession::State>();
  thread_ = new QThread(this);
  thread_->setObjectName(QStringLiteral("planner"));
  worker_ = new PlannerWorker(factory_, 0.05);  // 20 reports per second at most
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &PlannerWorker::progress, this, &PlanningSession::onProgress);
  connect(worker_, &PlannerWorker::finished, this, &PlanningSession::onFinished);
  connect(worker_, &PlannerWorker::resetDone, this, [this](int) {
    --inFlight_;
    if (inFlight_ == 0) setState(scene_ ? State::Idle : State::NoScene);
  });
  connect(worker_, &PlannerWorker::stage, this, [this](int generation, const QString& s) {
    if (generation == generation_) emit stageChanged(s);
  });
  connect(worker_, &PlannerWorker::failed, this, [this](int generation, const QString& m) {
    if (generation == generation_) emit errorOccurred(m);
  });
  connect(worker_, &PlannerWorker::solved, this, [this](int generation, const PlanResult& r) {
    if (generation != generation_) return;
    result_ = r;
    emit solved();
  });
  thread_->start();
  snapshot_ = std::make_shared<const RoadmapSnapshot>();
}

PlanningSession::~PlanningSession() {
  current_.terminate();
  thread_->quit();
  thread_->wait();
}

void PlanningSession::setState(State s) {
  if (s == state_) return;
  state_ = s;
  emit stateChanged(s);
}

template <typename F>
void PlanningSession::submit(State state, bool work, F&& command) {
  ++inFlight_;
  if (work) ++working_;
  setState(state);
  QMetaObject::invokeMethod(worker_, std::forward<F>(command), Qt::QueuedConnection);
}

void PlanningSession::setScene(std::shared_ptr<const Scene> scene) {
  scene_ = std::move(scene);
  if (scene_) settings_ = scene_->planner;
  reset();
}

void PlanningSession::reset() {
  current_.terminate();
  ++generation_;
  events_.clear();
  history_.clear();
  snapshot_ = std::make_shared<const RoadmapSnapshot>();
  stats_ = PlannerStats{};
  result_.reset();
  activeSettings_ = settings_;
  current_ = StopCondition();
  stopRequested_ = false;
  emit cleared();
  if (!scene_) {
    setState(State::NoScene);
    return;
  }
  const int g = generation_;
  auto worker = worker_;
  submit(working_ > 0 ? state_ : State::Idle, false, [worker, g, scene = scene_, s = settings_] { worker->reset(g, scene, s); });
}

void PlanningSession::run() {
  if (!canStart()) return;
  current_ = StopCondition();
  const int g = generation_;
  auto worker = worker_;
  submit(State::Expanding, true, [worker, g, stop = current_] { worker->expand(g, -1, stop); });
}

void PlanningSession::runSteps(int n) {
  if (!canStart() || n < 0) return;
  current_ = StopCondition();
  const int g = generation_;
  auto worker = worker_;
  submit(State::Expanding, true, [worker, g, n, stop = current_] { worker->expand(g, n, stop); });
}

void PlanningSession::step() { runSteps(1); }

void PlanningSession::pause() {
  if (state_ == State::Expanding) stop();
}

void PlanningSession::stop() {
  if (!busy()) return;
  stopRequested_ = true;
  stopClock_.start();
  current_.terminate();
}

void PlanningSession::solve() {
  if (!canStart()) return;
  current_ = StopCondition();
  const int g = generation_;
  auto worker = worker_;
  submit(State::Solving, true, [worker, g, stop = current_] { worker->solve(g, stop); });
}

void PlanningSession::onProgress(const Progress& p) {
  if (p.generation != generation_) return;  // from before a reset
  const int first = static_cast<int>(events_.size());
  for (const auto& e : p.events) {
    events_.push_back(e);
    history_.record(e);
  }
  snapshot_ = p.snapshot;
  stats_ = p.stats;
  emit progressed(first);
}

void PlanningSession::onFinished(int generation, const QString& status) {
  --inFlight_;
  --working_;
  if (generation == generation_) {
    if (stopRequested_) {
      stopLatencyMs_ = static_cast<double>(stopClock_.nsecsElapsed()) / 1e6;
      stopRequested_ = false;
    }
    lastStatus_ = status;
  }
  if (inFlight_ == 0) setState(scene_ ? State::Idle : State::NoScene);
  if (generation == generation_) emit commandFinished(status);
}

}  // namespace regrasp::gui
