#pragma once
// The planner on a worker thread: commands go in as queued calls, progress comes back as
// immutable snapshots at a steady rate. The GUI thread never runs planner code.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "regrasp/gui/planner_backend.h"
#include "regrasp/gui/roadmap_history.h"

class QThread;

namespace regrasp::gui {

/// What the planner did since the last report, with a fresh snapshot taken on the worker.
struct Progress {
  int generation = 0;                               // reset count of the session that asked
  std::vector<ExpansionEvent> events;
  std::shared_ptr<const RoadmapSnapshot> snapshot;  // never null
  PlannerStats stats;
};

/// Lives on the worker thread and owns the planner. Each command ends with exactly one
/// finished() signal (resetDone() for reset); long loops poll their StopCondition every iteration.
class PlannerWorker : public QObject {
  Q_OBJECT
public:
  PlannerWorker(PlannerFactory factory, double reportInterval);
  ~PlannerWorker() override;

  void reset(int generation, std::shared_ptr<const Scene> scene, PlannerSettings settings);
  /// `count` EXPAND_MANIP_GRAPH iterations; with count < 0, buildGraph until ntry consecutive
  /// failures (Visibility-PRM's coverage criterion), the time limit, or `stop`.
  void expand(int generation, int count, StopCondition stop);
  /// The planner's query (§5.3.4): it first expands the roadmap until start and goal connect,
  /// then transforms and smooths the path. From a fresh planner this is exactly `regrasp plan`.
  void solve(int generation, StopCondition stop);

signals:
  void progress(regrasp::gui::Progress progress);
  void stage(int generation, QString stage);
  void solved(int generation, regrasp::PlanResult result);
  void finished(int generation, QString status);
  void resetDone(int generation);
  void failed(int generation, QString message);

private:
  class Observer;
  /// Makes `stop` (and, with timeLimit > 0, a deadline) the current command's condition.
  void arm(const StopCondition& stop, double timeLimit);
  void disarm();
  bool ensurePlanner(int generation);
  void observed(const ExpansionEvent& event);
  void flush(int generation, bool force);
  PlannerFactory factory_;
  double reportInterval_;
  std::shared_ptr<const Scene> scene_;
  PlannerSettings settings_;
  std::unique_ptr<PlannerBackend> planner_;
  std::unique_ptr<Observer> observer_;
  std::vector<ExpansionEvent> pending_;
  QElapsedTimer sinceReport_;
  int generation_ = 0;
  bool observing_ = false;  // record observer events (buildGraph) but not expand()'s own
  // The condition handed to the planner: the current command's condition (and deadline) while one
  // is armed, "go on" otherwise.
  StopCondition plannerStop_;
  std::optional<StopCondition> armed_;
  std::optional<Stopwatch> armedClock_;
  double armedLimit_ = 0.0;
};

/// The studio's handle on the planner: owns the worker thread, keeps the event log, the latest
/// snapshot, the statistics and the last result, and tells the GUI when they change.
class PlanningSession : public QObject {
  Q_OBJECT
public:
  enum class State { NoScene, Idle, Expanding, Solving };
  Q_ENUM(State)

  explicit PlanningSession(PlannerFactory factory = makeManipulationPlanner,
                           QObject* parent = nullptr);
  ~PlanningSession() override;

  /// New problem: resets the planner. nullptr = no scene.
  void setScene(std::shared_ptr<const Scene> scene);
  std::shared_ptr<const Scene> scene() const { return scene_; }
  /// Parameters used from the next reset on (the planner is built with them).
  void setSettings(const PlannerSettings& settings) { settings_ = settings; }
  const PlannerSettings& settings() const { return settings_; }
  /// Settings the current planner was built with.
  const PlannerSettings& activeSettings() const { return activeSettings_; }

  void run();            // expand until converged, the time limit, pause() or stop()
  void runSteps(int n);  // exactly n EXPAND_MANIP_GRAPH iterations (unless stopped)
  void step();           // exactly one iteration
  void pause();          // ends a run after the current iteration; run() resumes
  void stop();           // ends any command (expansion or query) after the current iteration
  void reset();          // drops roadmap, log and result; a new planner with settings()
  void solve();          // expand until start and goal connect, then the query (`regrasp plan`)

  State state() const { return state_; }
  bool busy() const { return inFlight_ > 0; }
  const std::vector<ExpansionEvent>& events() const { return events_; }
  std::shared_ptr<const RoadmapSnapshot> snapshot() const { return snapshot_; }
  const PlannerStats& stats() const { return stats_; }
  const RoadmapHistory& history() const { return history_; }
  const std::optional<PlanResult>& result() const { return result_; }
  const QString& lastStatus() const { return lastStatus_; }
  /// Milliseconds from the last stop()/pause() to the worker's acknowledgement; < 0 if none.
  double lastStopLatency() const { return stopLatencyMs_; }

signals:
  void stateChanged(regrasp::gui::PlanningSession::State state);
  /// events()[firstNew..] are new; snapshot() and stats() are updated.
  void progressed(int firstNew);
  void stageChanged(const QString& stage);
  void solved();
  void commandFinished(const QString& status);
  void errorOccurred(const QString& message);
  /// The log, snapshot and result were cleared (after reset or a new scene).
  void cleared();

private:
  template <typename F> void submit(State state, bool work, F&& command);
  /// Whether a new expansion or query may start: none is queued or running (a pending reset is
  /// fine, the command runs after it on the worker).
  bool canStart() const { return scene_ && working_ == 0; }
  void onProgress(const Progress& p);
  void onFinished(int generation, const QString& status);
  void setState(State s);
  PlannerFactory factory_;
  QThread* thread_ = nullptr;
  PlannerWorker* worker_ = nullptr;  // owned by thread_ (deleted when it finishes)
  std::shared_ptr<const Scene> scene_;
  PlannerSettings settings_, activeSettings_;
  int generation_ = 0;
  int inFlight_ = 0;  // commands queued or running on the worker, resets included
  int working_ = 0;   // of which expansions and queries
  State state_ = State::NoScene;
  StopCondition current_;
  std::vector<ExpansionEvent> events_;
  std::shared_ptr<const RoadmapSnapshot> snapshot_;
  PlannerStats stats_;
  RoadmapHistory history_;
  std::optional<PlanResult> result_;
  QString lastStatus_;
  QElapsedTimer stopClock_;
  bool stopRequested_ = false;
  double stopLatencyMs_ = -1.0;
};

}  // namespace regrasp::gui

Q_DECLARE_METATYPE(regrasp::gui::Progress)
Q_DECLARE_METATYPE(regrasp::PlanResult)
