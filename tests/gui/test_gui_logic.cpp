// Studio logic without OpenGL (QtTest, offscreen platform): roadmap replay, path playback, the
// parameter panel, settings, the event log, and the worker-thread machinery driven by a scripted
// planner (so thread behaviour is tested independently of the real planner's speed).
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSlider>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QTableView>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <thread>

#include "regrasp/gui/event_log.h"
#include "regrasp/gui/parameter_panel.h"
#include "regrasp/gui/path_playback.h"
#include "regrasp/gui/planning_session.h"
#include "regrasp/gui/roadmap_history.h"
#include "regrasp/gui/settings.h"
#include "regrasp/kinematics.h"
#include "regrasp/parameters.h"

using namespace regrasp;
using namespace regrasp::gui;

namespace {

std::string cagePath() { return std::string(REGRASP_SOURCE_DIR) + "/scenes/cage/scene.yaml"; }

RoadmapSnapshot::Node node(int id, int component) {
  RoadmapSnapshot::Node n;
  n.id = id;
  n.component = component;
  n.objectPosition = Vec3(id, 0, 0);
  return n;
}

RoadmapSnapshot::Edge edge(int a, int b, EdgeType t = EdgeType::Type1) {
  RoadmapSnapshot::Edge e;
  e.a = a;
  e.b = b;
  e.type = t;
  return e;
}

ExpansionEvent added(int iteration, int node) {
  ExpansionEvent e;
  e.iteration = iteration;
  e.node = node;
  e.nodesAfter = node + 1;
  e.outcome = ExpansionEvent::Outcome::Guard;
  return e;
}

/// A planner whose every step takes `stepMs` of (simulated) work and adds a node every other step:
/// odd nodes link to the previous node, so components are known in advance. Records the thread
/// it runs on. Like the real planner, expand() polls the condition it is given during its work
/// (every millisecond) and adds nothing when that condition says stop.
class ScriptedPlanner final : public PlannerBackend {
public:
  ScriptedPlanner(int stepMs, int ntry, std::atomic<int>* constructed, std::atomic<bool>* ranOnGuiThread,
                  QThread* guiThread)
      : stepMs_(stepMs), ntry_(ntry), ranOnGuiThread_(ranOnGuiThread), guiThread_(guiThread) {
    if (constructed) ++*constructed;
    note();
  }
  void setObserver(PlannerObserver* o) override { observer_ = o; }
  ExpansionEvent expand(const StopCondition& stop) override {
    note();
    for (int ms = 0; ms < stepMs_ && !stop(); ++ms) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ExpansionEvent e;
    e.iteration = ++iterations_;
    if (stop()) {
      e.outcome = ExpansionEvent::Outcome::NoSample;
      ++failures_;
    } else if (e.iteration % 2 == 0) {
      const int id = static_cast<int>(nodes_.size());
      nodes_.push_back(node(id, id % 2 == 1 ? id - 1 : id));
      if (id % 2 == 1) edges_.push_back(edge(id - 1, id));
      e.node = id;
      e.outcome = id % 2 == 1 ? ExpansionEvent::Outcome::Connector : ExpansionEvent::Outcome::Guard;
      failures_ = 0;
    } else {
      e.outcome = ExpansionEvent::Outcome::Rejected;
      ++failures_;
    }
    e.nodesAfter = static_cast<int>(nodes_.size());
    e.componentsAfter = (e.nodesAfter + 1) / 2;
    e.elapsed = iterations_ * stepMs_ / 1000.0;
    return e;
  }
  /// Like the real one: until stop, ntry consecutive failures, or (untilSolvable) 3 nodes.
  PlannerStatus buildGraph(const StopCondition& stop, bool untilSolvable) override {
    while (!stop()) {
      if (untilSolvable && nodes_.size() >= 3) return PlannerStatus::Solved;
      if (failures_ >= ntry_) return PlannerStatus::Exhausted;
      const ExpansionEvent e = expand(stop);
      if (observer_) observer_->onExpansion(e);
    }
    return stop.terminated() ? PlannerStatus::Aborted : PlannerStatus::Timeout;
  }
  PlanResult solve(const StopCondition& stop) override {
    note();
    PlanResult r;
    r.solved = buildGraph(stop, true) == PlannerStatus::Solved;
    r.status = r.solved ? "solved" : "not_connected";
    return r;
  }
  RoadmapSnapshot snapshot() const override {
    RoadmapSnapshot s;
    s.iteration = iterations_;
    s.nodes = nodes_;
    s.edges = edges_;
    s.components = (static_cast<int>(nodes_.size()) + 1) / 2;
    return s;
  }
  PlannerStats stats() const override {
    PlannerStats s;
    s.iterations = iterations_;
    s.manipulationNodes = static_cast<int>(nodes_.size());
    s.components = (s.manipulationNodes + 1) / 2;
    s.consecutiveFailures = failures_;
    return s;
  }

private:
  void note() {
    if (QThread::currentThread() == guiThread_ && ranOnGuiThread_) *ranOnGuiThread_ = true;
  }
  int stepMs_, ntry_;
  std::atomic<bool>* ranOnGuiThread_;
  QThread* guiThread_;
  PlannerObserver* observer_ = nullptr;
  int iterations_ = 0, failures_ = 0;
  std::vector<RoadmapSnapshot::Node> nodes_;
  std::vector<RoadmapSnapshot::Edge> edges_;
};

bool waitIdle(PlanningSession& s, int ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (s.busy() && t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  QCoreApplication::processEvents();
  return !s.busy();
}

}  // namespace

class GuiLogicTest : public QObject {
  Q_OBJECT
  std::shared_ptr<const Scene> cage_;
  std::atomic<int> constructed_{0};
  std::atomic<bool> ranOnGui_{false};

  PlannerFactory scripted(int stepMs) {
    QThread* gui = QThread::currentThread();
    return [this, stepMs, gui](std::shared_ptr<const Scene>, const PlannerSettings& s) {
      return std::make_unique<ScriptedPlanner>(stepMs, s.ntry, &constructed_, &ranOnGui_, gui);
    };
  }

private slots:
  void initTestCase() { cage_ = loadScene(cagePath()); }

  // --- roadmap replay -------------------------------------------------------------------------
  void componentKeysAreSmallestNodeIds() {
    RoadmapSnapshot s;
    s.nodes = {node(4, 77), node(2, 77), node(9, 5), node(7, 77)};
    const auto keys = componentKeys(s);
    QCOMPARE(keys.at(4), 2);
    QCOMPARE(keys.at(7), 2);
    QCOMPARE(keys.at(2), 2);
    QCOMPARE(keys.at(9), 9);
  }

  void historyReplaysTheGraphAfterEachStep() {
    // Nodes 0,1 at steps 1,2 (joined at 2); node 2 at step 5 alone; node 3 at step 7 joins 1-3
    // and 2-3 (a connector merging both components); node 4 has no expansion event (a query node).
    RoadmapSnapshot latest;
    latest.iteration = 9;
    latest.nodes = {node(0, 0), node(1, 0), node(2, 0), node(3, 0), node(4, 0)};
    latest.edges = {edge(0, 1), edge(1, 3), edge(2, 3, EdgeType::Type2a), edge(3, 4)};
    RoadmapHistory h;
    for (const auto& e : {added(1, 0), added(2, 1), added(5, 2), added(7, 3)}) h.record(e);
    ExpansionEvent rejected;
    rejected.iteration = 6;
    rejected.nodesAfter = 3;
    h.record(rejected);  // no node: changes nothing

    const RoadmapSnapshot at1 = h.at(latest, 1);
    QCOMPARE(at1.nodes.size(), std::size_t(1));
    QCOMPARE(at1.edges.size(), std::size_t(0));
    QCOMPARE(at1.components, 1);

    const RoadmapSnapshot at6 = h.at(latest, 6);
    QCOMPARE(at6.nodes.size(), std::size_t(3));
    QCOMPARE(at6.edges.size(), std::size_t(1));
    QCOMPARE(at6.components, 2);
    QCOMPARE(at6.nodes[2].component, 2);  // node 2 alone, keyed by itself
    QCOMPARE(at6.nodes[1].component, 0);

    const RoadmapSnapshot at7 = h.at(latest, 7);
    QCOMPARE(at7.nodes.size(), std::size_t(4));
    QCOMPARE(at7.edges.size(), std::size_t(3));
    QCOMPARE(at7.components, 1);
    for (const auto& n : at7.nodes) QCOMPARE(n.component, 0);  // merged: the older colour survives

    QCOMPARE(h.at(latest, 8).nodes.size(), std::size_t(4));  // query node not yet there
    QCOMPARE(h.at(latest, 9).nodes.size(), std::size_t(5));
    QCOMPARE(h.birth(3), 7);
    QCOMPARE(h.birth(4), -1);
  }

  void historyDatesNodesAddedTogetherInOneStep() {
    // Step 3 adds nodes 1, 2 and 3 (three IK branches of one draw); the event names node 1 only.
    RoadmapSnapshot latest;
    latest.iteration = 4;
    latest.nodes = {node(0, 0), node(1, 1), node(2, 1), node(3, 1)};
    latest.edges = {edge(1, 2), edge(2, 3)};
    RoadmapHistory h;
    ExpansionEvent first = added(1, 0), multi = added(3, 1), none;
    multi.nodesAfter = 4;
    none.iteration = 4;
    none.nodesAfter = 4;
    for (const auto& e : {first, multi, none}) h.record(e);
    QCOMPARE(h.birth(2), 3);
    QCOMPARE(h.birth(3), 3);
    QCOMPARE(h.at(latest, 2).nodes.size(), std::size_t(1));
    const RoadmapSnapshot at3 = h.at(latest, 3);
    QCOMPARE(at3.nodes.size(), std::size_t(4));
    QCOMPARE(at3.components, 2);
  }

  // --- path playback --------------------------------------------------------------------------
  void playbackMovesRobotAndCarriesObjectInTransfer() {
    const Scene& s = *cage_;
    QVERIFY(!s.grasps.empty());
    VectorX q1 = s.start.robot, q2 = s.start.robot, q3 = s.start.robot;
    q1[0] += 0.5;
    q2[0] += 1.0;
    q2[1] += 0.3;
    q3[2] += 0.4;
    ManipulationPath path;
    Segment transit;
    transit.kind = Segment::Kind::Transit;
    transit.domain = s.start.domain;
    transit.params = s.start.params;
    transit.waypoints = {s.start.robot, q1};
    Segment transfer;
    transfer.kind = Segment::Kind::Transfer;
    transfer.domain = 0;
    transfer.params = VectorX::Constant(s.grasps[0].chain.dimension(), 0.1);
    transfer.waypoints = {q1, q2, q3};
    path.segments = {transit, transfer};

    PathPlayback::Options o;
    PathPlayback play(s, path, o);
    QVERIFY(play.duration() > 0);
    const auto first = play.at(0.0);
    QCOMPARE(first.segment, 0);
    QVERIFY(first.q.isApprox(s.start.robot));
    const Pose resting = s.placements[static_cast<std::size_t>(s.start.domain)].objectPose(s.start.params);
    QVERIFY(first.object.isApprox(resting));
    // Mid-transit: the robot moves, the object does not.
    const auto mid = play.at(play.segmentStart(1) / 2.0);
    QVERIFY(!mid.q.isApprox(s.start.robot));
    QVERIFY(mid.object.isApprox(resting));
    // Transfer: the object follows the tool: object * Tg(params) == FK(q) * tool.
    KinematicsData kin(s.robot);
    for (double f : {0.0, 0.3, 0.7, 1.0}) {
      const double t = play.segmentStart(1) + f * (play.duration() - play.segmentStart(1));
      const auto frame = play.at(t);
      QCOMPARE(frame.segment, 1);
      QCOMPARE(frame.kind, Segment::Kind::Transfer);
      forwardKinematics(s.robot, s.robotBase, frame.q, kin);
      const Pose tool = kin.linkPoses[static_cast<std::size_t>(s.endEffector)] * s.tool;
      QVERIFY((frame.object * s.grasps[0].eeInObject(transfer.params)).isApprox(tool, 1e-9));
    }
    QVERIFY(play.at(play.duration()).q.isApprox(q3));
    QVERIFY(play.at(1e9).q.isApprox(q3));  // clamped
    // The grasp event pause separates the two segments.
    QVERIFY(play.segmentStart(1) >= o.minSegment + o.eventPause - 1e-12);
  }

  // --- parameter panel ------------------------------------------------------------------------
  void parameterPanelIsGeneratedFromTheDeclarations() {
    ParameterPanel panel;
    for (const ParameterDecl& d : plannerParameters()) {
      const QString name = QStringLiteral("param_%1").arg(QString::fromStdString(d.name));
      QWidget* w = panel.findChild<QWidget*>(name);
      QVERIFY2(w, qPrintable(name));
      QVERIFY(!w->toolTip().isEmpty());
    }
    auto* slider = panel.findChild<QSlider*>(QStringLiteral("param_alpha_slider"));
    auto* alpha = panel.findChild<QDoubleSpinBox*>(QStringLiteral("param_alpha"));
    QVERIFY(slider && alpha);
    PlannerSettings s;
    s.alpha = 0.9;
    panel.setSettings(s);
    QCOMPARE(alpha->value(), 0.9);
    QCOMPARE(slider->value(), 900);

    QSignalSpy changed(&panel, &ParameterPanel::settingsChanged);
    slider->setValue(250);
    QCOMPARE(alpha->value(), 0.25);
    QCOMPARE(panel.settings().alpha, 0.25);
    QCOMPARE(changed.count(), 1);
    alpha->setValue(0.6);
    QCOMPARE(slider->value(), 600);
    QCOMPARE(panel.settings().alpha, 0.6);
    // The editor enforces the declared range.
    alpha->setValue(7.0);
    QCOMPARE(panel.settings().alpha, findParameter("alpha")->max);
    auto* ntry = panel.findChild<QSpinBox*>(QStringLiteral("param_ntry"));
    QVERIFY(ntry);
    ntry->setValue(55);
    QCOMPARE(panel.settings().ntry, 55);
    // A switch is a check box.
    auto* lazy = panel.findChild<QCheckBox*>(QStringLiteral("param_static_roadmap_lazy"));
    QVERIFY(lazy);
    QVERIFY(lazy->toolTip().endsWith(QStringLiteral("on or off")));
    QVERIFY(!lazy->isChecked());
    lazy->setChecked(true);
    QVERIFY(panel.settings().staticRoadmapLazy);
    s.staticRoadmapLazy = false;
    panel.setSettings(s);
    QVERIFY(!lazy->isChecked());
  }

  // --- settings -------------------------------------------------------------------------------
  void recentFilesAreDedupedOrderedAndBounded() {
    QTemporaryDir dir;
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
    StudioSettings settings(true);
    settings.clearRecentFiles();
    QStringList files;
    for (int i = 0; i < StudioSettings::kMaxRecent + 3; ++i) {
      files << dir.filePath(QStringLiteral("s%1.yaml").arg(i));
      QFile f(files.back());
      QVERIFY(f.open(QIODevice::WriteOnly));
    }
    for (const QString& f : files) settings.addRecentFile(f);
    settings.addRecentFile(files[5]);  // again: moves to the front, no duplicate
    const QStringList recent = StudioSettings(true).recentFiles();  // a fresh reader: persisted
    QCOMPARE(recent.size(), StudioSettings::kMaxRecent);
    QCOMPARE(recent.front(), files[5]);
    QCOMPARE(recent.count(files[5]), 1);
    QCOMPARE(recent[1], files.back());
    QFile::remove(files.back());  // vanished files drop out
    QVERIFY(!StudioSettings(true).recentFiles().contains(files.back()));
    // Shipped defaults are visible through value().
    QCOMPARE(settings.value(QStringLiteral("view/preset")).toString(), QStringLiteral("iso"));
    // A non-persistent instance never writes.
    StudioSettings scratch(false);
    scratch.setValue(QStringLiteral("view/preset"), QStringLiteral("top"));
    QCOMPARE(StudioSettings(true).value(QStringLiteral("view/preset")).toString(), QStringLiteral("iso"));
  }

  // --- event log ------------------------------------------------------------------------------
  void eventLogShowsStepsAndFiltersAddedNodes() {
    std::vector<ExpansionEvent> events;
    EventLog log(events);
    for (int i = 1; i <= 10; ++i) {
      ExpansionEvent e;
      e.iteration = i;
      e.outcome = i % 3 == 0 ? ExpansionEvent::Outcome::Guard : ExpansionEvent::Outcome::Rejected;
      e.node = i % 3 == 0 ? i / 3 : -1;
      events.push_back(e);
    }
    log.refresh();
    QCOMPARE(log.model()->rowCount(), 10);
    QCOMPARE(log.model()->index(2, EventLogModel::Outcome).data().toString(), QStringLiteral("guard"));
    QVERIFY(log.live());
    QSignalSpy timeline(&log, &EventLog::timelineChanged);
    log.setTimeline(4);
    QVERIFY(!log.live());
    QCOMPARE(timeline.count(), 1);
    QCOMPARE(timeline.takeFirst().at(0).toInt(), 4);
    auto* filter = log.findChild<QCheckBox*>();
    QVERIFY(filter);
    filter->setChecked(true);
    auto* table = log.findChild<QTableView*>(QStringLiteral("eventTable"));
    QCOMPARE(table->model()->rowCount(), 3);
    QSignalSpy selected(&log, &EventLog::eventSelected);
    log.selectEvent(5);  // the second guard
    QCOMPARE(log.selectedEvent(), 5);
    QVERIFY(selected.count() >= 1);
    QCOMPARE(selected.last().at(0).toInt(), 5);
    events.clear();
    log.refresh();
    QCOMPARE(log.model()->rowCount(), 0);
  }

  // --- worker thread --------------------------------------------------------------------------
  void stepAdvancesExactlyOneIterationOffTheGuiThread() {
    ranOnGui_ = false;
    PlanningSession session(scripted(1));
    session.setScene(cage_);
    QVERIFY(waitIdle(session));
    for (int k = 1; k <= 3; ++k) {
      session.step();
      QVERIFY(session.busy());
      QVERIFY(waitIdle(session));
      QCOMPARE(session.stats().iterations, k);
      QCOMPARE(static_cast<int>(session.events().size()), k);
      QCOMPARE(session.events().back().iteration, k);
      QCOMPARE(session.snapshot()->iteration, k);
    }
    QVERIFY(!ranOnGui_);
  }

  void runStepsDeliversEveryEventAndTheFinalSnapshot() {
    PlanningSession session(scripted(0));
    session.setScene(cage_);
    QSignalSpy progressed(&session, &PlanningSession::progressed);
    session.runSteps(200);
    QVERIFY(waitIdle(session));
    QCOMPARE(static_cast<int>(session.events().size()), 200);
    for (int i = 0; i < 200; ++i) QCOMPARE(session.events()[static_cast<std::size_t>(i)].iteration, i + 1);
    QCOMPARE(session.snapshot()->iteration, 200);
    QCOMPARE(session.snapshot()->nodes.size(), std::size_t(100));
    QCOMPARE(session.lastStatus(), QStringLiteral("done"));
    // Reports are batched (a steady rate), not one signal per step.
    QVERIFY(progressed.count() >= 1);
    QVERIFY(progressed.count() < 200);
  }

  void stopEndsTheWorkerPromptlyAndTheEventLoopKeepsTurning() {
    ranOnGui_ = false;
    PlanningSession session(scripted(20));  // 20 ms of work per step
    session.setScene(cage_);
    QVERIFY(waitIdle(session));
    int ticks = 0;
    QTimer timer;
    timer.setInterval(10);
    connect(&timer, &QTimer::timeout, [&] { ++ticks; });
    timer.start();
    session.run();
    QCOMPARE(session.state(), PlanningSession::State::Expanding);
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 800) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QVERIFY(session.busy());
    // The GUI thread was free the whole time: ~80 ticks of 10 ms; a blocked loop gives ~0.
    QVERIFY2(ticks >= 20, qPrintable(QStringLiteral("only %1 timer ticks in 800 ms").arg(ticks)));
    QVERIFY(session.stats().iterations > 5);
    session.stop();
    QVERIFY(waitIdle(session, 5000));
    qInfo("stop latency: %.1f ms (one step = 20 ms)", session.lastStopLatency());
    QVERIFY(session.lastStopLatency() >= 0);
    QVERIFY2(session.lastStopLatency() < 250, "Stop must end the worker within a step or two");
    QCOMPARE(session.lastStatus(), QStringLiteral("stopped"));
    QVERIFY(!ranOnGui_);
    // Run resumes the same roadmap after a stop.
    const int before = session.stats().iterations;
    session.runSteps(2);
    QVERIFY(waitIdle(session));
    QCOMPARE(session.stats().iterations, before + 2);
  }

  void stopDuringASingleLongStepEndsItPromptly() {
    // One step of 3 s of work: Stop must not wait for it (the planner polls the step's condition).
    PlanningSession session(scripted(3000));
    session.setScene(cage_);
    QVERIFY(waitIdle(session));
    session.step();
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 100) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QVERIFY(session.busy());
    session.stop();
    QVERIFY(waitIdle(session, 5000));
    qInfo("stop latency during a 3 s step: %.1f ms", session.lastStopLatency());
    QVERIFY2(session.lastStopLatency() >= 0 && session.lastStopLatency() < 100, "Stop must respond in < 100 ms");
    QCOMPARE(session.lastStatus(), QStringLiteral("stopped"));
    QCOMPARE(session.stats().iterations, 1);
    QCOMPARE(session.snapshot()->nodes.size(), std::size_t(0));  // the stopped step added nothing
    // The next Step is not stopped by the last command's condition.
    session.step();
    QVERIFY(waitIdle(session, 10000));
    QCOMPARE(session.lastStatus(), QStringLiteral("done"));
    QCOMPARE(session.stats().iterations, 2);
  }

  void runConvergesAfterNtryFailuresAndResetStartsOver() {
    // The scripted planner fails every odd step only: with ntry = 1 the first failure converges.
    PlanningSession session(scripted(0));
    PlannerSettings s = cage_->planner;
    s.ntry = 1;
    session.setScene(cage_);
    session.setSettings(s);
    session.reset();
    session.run();
    QVERIFY(waitIdle(session));
    QCOMPARE(session.stats().iterations, 1);
    QVERIFY(session.lastStatus().startsWith(QStringLiteral("converged")));

    const int built = constructed_;
    QSignalSpy cleared(&session, &PlanningSession::cleared);
    session.runSteps(50);
    session.reset();  // while running: the old roadmap's late reports must not come back
    QVERIFY(waitIdle(session));
    QCOMPARE(cleared.count(), 1);
    QCOMPARE(static_cast<int>(session.events().size()), 0);
    QCOMPARE(session.snapshot()->nodes.size(), std::size_t(0));
    session.step();
    QVERIFY(waitIdle(session));
    QCOMPARE(session.stats().iterations, 1);  // a fresh planner
    QCOMPARE(constructed_.load(), built + 1);
  }

  void solveExpandsThroughTheObserverThenAnswersTheQuery() {
    PlanningSession session(scripted(0));
    session.setScene(cage_);
    QSignalSpy solved(&session, &PlanningSession::solved);
    session.solve();
    QCOMPARE(session.state(), PlanningSession::State::Solving);
    QVERIFY(waitIdle(session));
    QCOMPARE(solved.count(), 1);
    QVERIFY(session.result() && session.result()->solved);
    QCOMPARE(static_cast<int>(session.events().size()), 6);  // its expansion steps, via the observer
    QCOMPARE(session.snapshot()->iteration, 6);
    // Steps after a query still expand: the query's expired deadline must not stay in charge.
    session.runSteps(2);
    QVERIFY(waitIdle(session));
    QCOMPARE(session.stats().iterations, 8);
    QCOMPARE(session.events().back().outcome, ExpansionEvent::Outcome::Connector);  // step 8 adds node 3
    QCOMPARE(session.snapshot()->nodes.size(), std::size_t(4));
  }
};

QTEST_MAIN(GuiLogicTest)
#include "test_gui_logic.moc"
