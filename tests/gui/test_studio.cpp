// The studio end to end under Xvfb (QtTest, label `gl`): the Cage scene loaded and rendered, the
// real planner on the worker thread, the drawing matching the planner's snapshots, Step, Stop,
// responsiveness, event replay, error reporting, drag and drop, remembered layout, and the
// headless hooks of the regrasp-studio executable.
#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QDropEvent>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <set>

#include <fstream>
#include <sstream>

#include "cli.h"
#include "regrasp/gui/event_log.h"
#include "regrasp/gui/main_window.h"
#include "regrasp/gui/path_player.h"
#include "regrasp/gui/stats_panel.h"
#include "regrasp/gui/studio.h"
#include "regrasp/manip/planner.h"

using namespace regrasp;
using namespace regrasp::gui;

namespace {

QString cagePath() { return QStringLiteral(REGRASP_SOURCE_DIR "/scenes/cage/scene.yaml"); }

bool waitIdle(PlanningSession& s, int ms) {
  QElapsedTimer t;
  t.start();
  while (s.busy() && t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  QCoreApplication::processEvents();
  return !s.busy();
}

/// Share of pixels that differ from the corner (background) colour, and how many distinct
/// colours the image has (coarsely quantised): a blank or one-colour frame fails both.
struct ImageFacts {
  double foreground = 0;
  int colours = 0;
};
ImageFacts facts(const QImage& image) {
  ImageFacts f;
  if (image.isNull()) return f;
  const QRgb bg = image.pixel(2, 2);
  std::set<int> colours;
  long differing = 0, total = 0;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2) {
      const QRgb p = image.pixel(x, y);
      ++total;
      if (std::abs(qRed(p) - qRed(bg)) + std::abs(qGreen(p) - qGreen(bg)) + std::abs(qBlue(p) - qBlue(bg)) > 30)
        ++differing;
      colours.insert((qRed(p) / 16) << 8 | (qGreen(p) / 16) << 4 | (qBlue(p) / 16));
    }
  f.foreground = static_cast<double>(differing) / static_cast<double>(total);
  f.colours = static_cast<int>(colours.size());
  return f;
}

}  // namespace

class StudioTest : public QObject {
  Q_OBJECT
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir settingsDir_;

private slots:
  void initTestCase() {
    // Interactive windows below read and write settings: keep them in a scratch directory.
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir_.path());
    MainWindowOptions o;
    o.interactive = false;
    window_ = std::make_unique<MainWindow>(o);
    window_->resize(1400, 900);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  }
  void cleanupTestCase() { window_.reset(); }

  void withoutSceneTheWindowIsUsable() {
    QVERIFY(!window_->session().scene());
    QCOMPARE(window_->session().state(), PlanningSession::State::NoScene);
    const QImage frame = window_->viewer()->renderImage();
    QVERIFY(!frame.isNull());
    QVERIFY(facts(frame).foreground > 0.01);  // the floor grid
  }

  void loadsAndRendersTheCage() {
    QVERIFY2(window_->openScene(cagePath()), qPrintable(window_->lastError()));
    QVERIFY(window_->session().scene());
    QVERIFY(waitIdle(window_->session(), 60000));
    const int before = window_->viewer()->framesRendered();
    const QImage frame = window_->viewer()->renderImage();
    QVERIFY(window_->viewer()->framesRendered() > before);
    const ImageFacts f = facts(frame);
    qInfo("Cage frame %dx%d: %.0f%% foreground, %d colours", frame.width(), frame.height(),
          100 * f.foreground, f.colours);
    QVERIFY2(f.foreground > 0.25, "the framed scene should fill a good part of the view");
    QVERIFY(f.colours > 40);
  }

  void run200StepsOnTheWorkerAndDrawEverySnapshotNode() {
    PlanningSession& s = window_->session();
    QSignalSpy progressed(&s, &PlanningSession::progressed);
    s.runSteps(200);
    QCOMPARE(s.state(), PlanningSession::State::Expanding);
    QVERIFY2(waitIdle(s, 600000), "200 expansion steps did not finish in 10 minutes");
    QCOMPARE(s.lastStatus(), QStringLiteral("done"));
    QCOMPARE(s.stats().iterations, 200);
    QCOMPARE(static_cast<int>(s.events().size()), 200);
    QCOMPARE(s.snapshot()->iteration, 200);
    QVERIFY(progressed.count() >= 1);
    const auto& snap = *s.snapshot();
    qInfo("after 200 steps: %zu nodes, %d components, %zu edges, %llu collision checks", snap.nodes.size(),
          snap.components, snap.edges.size(), static_cast<unsigned long long>(s.stats().collisionChecks));
    QVERIFY(!snap.nodes.empty());
    // The drawing is the snapshot: one marker per node, one polyline per edge.
    QCOMPARE(window_->drawnRoadmapNodes(), static_cast<int>(snap.nodes.size()));
    QCOMPARE(window_->drawnIteration(), 200);
    const auto& roadmap = window_->sceneView().roadmap();
    QCOMPARE(roadmap.drawnEdges(false) + roadmap.drawnEdges(true), static_cast<int>(snap.edges.size()));
    QCOMPARE(s.events().back().nodesAfter, static_cast<int>(snap.nodes.size()));

    // The same seed in a planner of our own gives the same roadmap: the studio shows the planner's
    // real result, not an approximation of it.
    ManipulationPlanner reference(s.scene(), s.activeSettings());
    for (int i = 0; i < 200; ++i) reference.expand();
    const RoadmapSnapshot expected = reference.snapshot();
    QCOMPARE(snap.nodes.size(), expected.nodes.size());
    QCOMPARE(snap.edges.size(), expected.edges.size());
    for (std::size_t i = 0; i < expected.nodes.size(); ++i) {
      QCOMPARE(snap.nodes[i].id, expected.nodes[i].id);
      QVERIFY(snap.nodes[i].objectPosition.isApprox(expected.nodes[i].objectPosition, 1e-12));
    }
    for (std::size_t i = 0; i < expected.edges.size(); ++i) {
      QCOMPARE(snap.edges[i].a, expected.edges[i].a);
      QCOMPARE(snap.edges[i].b, expected.edges[i].b);
      QCOMPARE(snap.edges[i].type, expected.edges[i].type);
    }
    QCOMPARE(s.stats().components, reference.stats().components);
    QCOMPARE(s.stats().localCgcpPaths, reference.stats().localCgcpPaths);
    QCOMPARE(s.stats().transitTransferPaths, reference.stats().transitTransferPaths);
  }

  void stepAdvancesExactlyOneIteration() {
    PlanningSession& s = window_->session();
    const int before = s.stats().iterations;
    const auto events = s.events().size();
    s.step();
    QVERIFY(waitIdle(s, 120000));
    QCOMPARE(s.stats().iterations, before + 1);
    QCOMPARE(s.events().size(), events + 1);
    QCOMPARE(s.events().back().iteration, before + 1);
    QCOMPARE(window_->drawnRoadmapNodes(), static_cast<int>(s.snapshot()->nodes.size()));
  }

  void selectingAnEventShowsItsSampleAndReplaysTheRoadmap() {
    PlanningSession& s = window_->session();
    int added = -1;
    for (std::size_t i = 0; i < s.events().size(); ++i)
      if (s.events()[i].node >= 0 && s.events()[i].iteration > 1) {
        added = static_cast<int>(i);
        break;
      }
    QVERIFY(added >= 0);
    const ExpansionEvent& e = s.events()[static_cast<std::size_t>(added)];
    window_->eventLog()->selectEvent(added);
    QCoreApplication::processEvents();
    QVERIFY(window_->sceneView().previewVisible());
    QCOMPARE(window_->drawnIteration(), e.iteration);
    QCOMPARE(window_->drawnRoadmapNodes(), e.nodesAfter);
    window_->eventLog()->setTimeline(0);
    QCOMPARE(window_->drawnRoadmapNodes(), 0);
    window_->eventLog()->setTimeline(s.snapshot()->iteration);  // back to live
    QVERIFY(window_->eventLog()->live());
    QCOMPARE(window_->drawnRoadmapNodes(), static_cast<int>(s.snapshot()->nodes.size()));
    window_->eventLog()->selectEvent(-1);
    QVERIFY(!window_->sceneView().previewVisible());
  }

  void eventLoopStaysResponsiveAndStopIsPrompt() {
    PlanningSession& s = window_->session();
    // A 10 ms timer on the GUI thread: its longest silence while the planner runs says whether
    // the event loop kept turning. Software GL (llvmpipe) makes each repaint slow, so individual
    // gaps of a frame or two are normal; planning on this thread would silence it throughout.
    int ticks = 0;
    qint64 longestGap = 0;
    QElapsedTimer sinceTick;
    QTimer timer;
    timer.setInterval(10);
    connect(&timer, &QTimer::timeout, [&] {
      if (sinceTick.isValid()) longestGap = std::max(longestGap, sinceTick.elapsed());
      sinceTick.restart();
      ++ticks;
    });
    // A fresh roadmap, so Run (buildGraph until ntry failures) has work to do, with an ntry it
    // cannot reach in the 2 s measured (the Cage converges in about that on a fast machine).
    const PlannerSettings original = s.settings();
    PlannerSettings endless = original;
    endless.ntry = 1000000;
    s.setSettings(endless);
    s.reset();
    QVERIFY(waitIdle(s, 60000));
    s.setSettings(original);  // used from the next reset on
    const int frames = window_->viewer()->framesRendered();
    const int before = s.stats().iterations;
    s.run();
    timer.start();
    sinceTick.start();
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 2000 && s.busy()) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    const bool stillRunning = s.busy();
    const qint64 spent = clock.elapsed();
    s.stop();
    QVERIFY(waitIdle(s, 10000));
    timer.stop();
    qInfo("while planning: %d timer ticks in %lld ms (longest gap %lld ms), %d frames, %d iterations; "
          "stop latency %.1f ms",
          ticks, static_cast<long long>(spent), static_cast<long long>(longestGap),
          window_->viewer()->framesRendered() - frames, s.stats().iterations - before, s.lastStopLatency());
    QVERIFY(stillRunning);  // the planner was still busy, so the measurement covers planning
    QVERIFY2(ticks >= 10, "the event loop was blocked while planning");
    QVERIFY2(longestGap < spent / 2, "the event loop was blocked while planning");
    QCOMPARE(s.lastStatus(), QStringLiteral("stopped"));
    QVERIFY2(s.lastStopLatency() < 1000, "Stop must end the worker promptly");
    QVERIFY(window_->viewer()->framesRendered() > frames);
    QCOMPARE(window_->drawnRoadmapNodes(), static_cast<int>(s.snapshot()->nodes.size()));
  }

  void resetClearsTheRoadmap() {
    PlanningSession& s = window_->session();
    s.reset();
    QVERIFY(waitIdle(s, 60000));
    QCOMPARE(static_cast<int>(s.events().size()), 0);
    QCOMPARE(window_->drawnRoadmapNodes(), 0);
  }

  void stopDuringAStepIsPrompt() {
    // The first Step of a fresh planner builds the static roadmap (seconds), later ones run
    // connection queries: Stop must not wait for either.
    PlanningSession& s = window_->session();
    s.reset();
    QVERIFY(waitIdle(s, 60000));
    int measured = 0;
    double worst = 0;
    for (int k = 0; k < 10 && measured < 3; ++k) {
      s.step();
      QElapsedTimer clock;
      clock.start();
      while (clock.elapsed() < 20) QCoreApplication::processEvents(QEventLoop::AllEvents, 2);
      if (!s.busy()) continue;  // a short step: nothing to stop
      s.stop();
      QVERIFY(waitIdle(s, 10000));
      if (s.lastStatus() == QLatin1String("done")) continue;  // it ended as Stop was pressed
      QCOMPARE(s.lastStatus(), QStringLiteral("stopped"));
      worst = std::max(worst, s.lastStopLatency());
      ++measured;
    }
    qInfo("Stop during a Step: %d measured, worst latency %.1f ms", measured, worst);
    QVERIFY2(measured > 0, "no step lasted 20 ms: nothing was measured");
    QVERIFY2(worst < 100, "Stop must respond in < 100 ms");
    QCOMPARE(window_->drawnRoadmapNodes(), static_cast<int>(s.snapshot()->nodes.size()));
  }

  void solveMatchesTheCliForTheSameSeedAndPlaysTheResult() {
    MainWindowOptions o;
    o.interactive = false;
    MainWindow w(o);
    w.resize(1400, 900);
    w.show();
    QVERIFY(w.openScene(cagePath()));
    PlanningSession& s = w.session();
    // A time limit neither run reaches, so both stop for the same reason, not the clock's.
    PlannerSettings settings = s.settings();
    settings.timeLimit = 900;
    s.setSettings(settings);
    s.reset();
    s.solve();
    QCOMPARE(s.state(), PlanningSession::State::Solving);
    QVERIFY2(waitIdle(s, 1000000), "the query did not finish");
    QVERIFY(s.result().has_value());
    const PlanResult& studio = *s.result();

    QTemporaryDir dir;
    const std::string out = dir.filePath(QStringLiteral("cli.json")).toStdString();
    const std::string scene = cagePath().toStdString();
    const char* argv[] = {"regrasp", "plan", scene.c_str(), "--out", out.c_str(), "--quiet", "--time-limit", "900"};
    std::ostringstream cliOut, cliErr;
    const int code = regrasp::cli::run(8, argv, cliOut, cliErr);
    qInfo("studio: %s; CLI (exit %d): %s", studio.status.c_str(), code, cliOut.str().c_str());
    std::ifstream in(out);
    QVERIFY2(in, "the CLI wrote no result");
    const nlohmann::json cli = nlohmann::json::parse(in);
    QCOMPARE(QString::fromStdString(cli.value("status", std::string())), QString::fromStdString(studio.status));
    // Every statistic but the timings is the same, for the same scene, parameters and seed.
    // Collision checks are the exception for now: the connection planner gives each query a
    // wall-clock budget, so how many checks a failing query makes depends on the machine's load.
    int compared = 0;
    for (const auto& [key, value] : cli["stats"].items()) {
      if (key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0) continue;
      if (key == "collision_checks") {
        if (studio.stats[key] != value)
          qWarning("collision checks differ: studio %s, CLI %s (time-budgeted connection queries)",
                   studio.stats[key].dump().c_str(), value.dump().c_str());
        continue;
      }
      QVERIFY2(studio.stats.contains(key), key.c_str());
      QVERIFY2(studio.stats[key] == value, qPrintable(QStringLiteral("%1: studio %2, CLI %3")
                                                          .arg(QString::fromStdString(key),
                                                               QString::fromStdString(studio.stats[key].dump()),
                                                               QString::fromStdString(value.dump()))));
      ++compared;
    }
    QVERIFY(compared >= 8);
    // The statistics dock shows the studio's result.
    QCOMPARE(w.statistics()->value(QStringLiteral("checks")),
             QString::number(studio.stats["collision_checks"].get<std::uint64_t>()));
    QCOMPARE(w.statistics()->value(QStringLiteral("certified")),
             QString::number(studio.stats["certified_states"].get<std::uint64_t>()));
    QCOMPARE(w.statistics()->value(QStringLiteral("iterations")),
             QString::number(cli["stats"]["iterations"].get<int>()));
    QCOMPARE(w.statistics()->value(QStringLiteral("nodes")),
             QString::number(cli["stats"]["manipulation_nodes"].get<int>()));
    QVERIFY2(w.statistics()->value(QStringLiteral("smoothing"))
                 .startsWith(QString::number(studio.stats["smoothing_checks"].get<std::uint64_t>()) +
                             QStringLiteral(" checks · ")),
             qPrintable(w.statistics()->value(QStringLiteral("smoothing"))));

    // Export writes the same result file the CLI writes (solved or not).
    const QString exported = dir.filePath(QStringLiteral("studio.json"));
    QVERIFY2(w.exportResult(exported), qPrintable(w.lastError()));
    std::ifstream exportedIn(exported.toStdString());
    const nlohmann::json mine = nlohmann::json::parse(exportedIn);
    QCOMPARE(mine.value("status", std::string()), cli.value("status", std::string()));
    QCOMPARE(mine["segments"].size(), cli["segments"].size());

    // The player has the path exactly when there is a solution, and plays it.
    QCOMPARE(w.player()->hasPath(), studio.solved && !studio.path.segments.empty());
    if (w.player()->hasPath()) {
      w.player()->seekFraction(0.5);
      const auto frame = w.player()->playback().at(w.player()->time());
      QVERIFY(frame.segment >= 0);
      w.player()->seek(0.0);
      w.player()->play();
      QTest::qWait(300);
      QVERIFY(w.player()->time() > 0);
      w.player()->pause();
    }
  }

  void infeasibleProblemsSayWhichStageAndWhy() {
    // The reliability suite's infeasible scenes, solved in the studio: each ends on its own with
    // the CLI's status and reason, shown in the path player.
    struct Case {
      const char* file;
      const char* status;
      const char* reason;
    };
    for (const Case& c : {Case{"robot_in_collision.yaml", "invalid_start", "start state in collision"},
                          Case{"unreachable_goal.yaml", "not_connected", "no CG∩CP configuration at the goal"}}) {
      MainWindowOptions o;
      o.interactive = false;
      MainWindow w(o);
      w.show();
      QVERIFY(w.openScene(QStringLiteral(REGRASP_SOURCE_DIR "/tests/data/reliability/") + QLatin1String(c.file)));
      PlanningSession& s = w.session();
      s.solve();
      QVERIFY2(waitIdle(s, 300000), c.file);
      QVERIFY(s.result().has_value());
      QCOMPARE(QString::fromStdString(s.result()->status), QString::fromLatin1(c.status));
      QVERIFY2(s.result()->reason.find(c.reason) != std::string::npos, s.result()->reason.c_str());
      QStringList shown;
      for (const QLabel* l : w.player()->findChildren<QLabel*>()) shown << l->text();
      const QString all = shown.join(QLatin1Char('\n'));
      QVERIFY2(all.contains(QLatin1String(c.status)) && all.contains(QString::fromUtf8(c.reason)), qPrintable(all));
    }
  }

  void badSceneShowsFileLineReasonAndKeepsRunning() {
    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("broken.yaml"));
    {
      QFile f(bad);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("name: broken\nrobot:\n  urdf: [unclosed\n");
    }
    MainWindow w;  // interactive: the error goes to a message box
    w.show();
    QVERIFY(!w.openScene(bad));
    QVERIFY(w.lastError().startsWith(bad + QStringLiteral(":")));
    QRegularExpression fileLine(QRegularExpression::escape(bad) + QStringLiteral(":\\d+: \\S"));
    QVERIFY2(fileLine.match(w.lastError()).hasMatch(), qPrintable(w.lastError()));
    auto* box = w.findChild<QMessageBox*>(QStringLiteral("errorBox"));
    QVERIFY(box);
    QVERIFY(box->isVisible());
    QCOMPARE(box->text(), w.lastError());
    box->close();
    QVERIFY(!w.openScene(dir.filePath(QStringLiteral("missing.yaml"))));
    QVERIFY(w.lastError().contains(QStringLiteral("missing.yaml")));
    for (auto* b : w.findChildren<QMessageBox*>()) b->close();
    QVERIFY(!w.session().scene());  // nothing half-loaded
  }

  void droppingASceneFileOpensIt() {
    MainWindowOptions o;
    o.interactive = false;
    MainWindow w(o);
    w.show();
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(cagePath())});
    QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop);
    QVERIFY2(w.session().scene(), qPrintable(w.lastError()));
    QCOMPARE(QString::fromStdString(w.session().scene()->name), QStringLiteral("Cage"));
    QMimeData text;
    text.setUrls({QUrl::fromLocalFile(QStringLiteral("/tmp/notes.txt"))});
    QDragEnterEvent refused(QPoint(50, 50), Qt::CopyAction, &text, Qt::LeftButton, Qt::NoModifier);
    refused.setAccepted(false);
    QApplication::sendEvent(&w, &refused);
    QVERIFY(!refused.isAccepted());
    waitIdle(w.session(), 60000);
  }

  void layoutAndRecentFilesAreRemembered() {
    QSize size;
    {
      MainWindow first;
      first.show();
      QVERIFY(QTest::qWaitForWindowExposed(&first));
      QVERIFY2(first.openScene(cagePath()), qPrintable(first.lastError()));
      auto* stats = first.findChild<QDockWidget*>(QStringLiteral("statsDock"));
      QVERIFY(stats);
      stats->hide();
      first.resize(1234, 777);
      QCoreApplication::processEvents();
      size = first.size();  // what the window allowed (docks have minimum heights)
      first.close();
      waitIdle(first.session(), 60000);
    }
    MainWindow second;
    second.show();
    QVERIFY(QTest::qWaitForWindowExposed(&second));
    QVERIFY(second.findChild<QDockWidget*>(QStringLiteral("statsDock"))->isHidden());
    QVERIFY(!second.findChild<QDockWidget*>(QStringLiteral("eventDock"))->isHidden());
    QCOMPARE(second.size(), size);
    bool listed = false;
    for (QAction* a : second.recentMenu()->actions())
      if (a->data().toString() == QFileInfo(cagePath()).absoluteFilePath()) listed = true;
    QVERIFY2(listed, "the opened scene is in File > Open Recent");
  }

  void headlessHooksRenderAndExit() {
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("cage.png"));
    QProcess p;
    p.start(QStringLiteral(REGRASP_STUDIO_EXE),
            {cagePath(), QStringLiteral("--run-steps"), QStringLiteral("20"), QStringLiteral("--print-stats"),
             QStringLiteral("--screenshot"), png, QStringLiteral("--size"), QStringLiteral("1000x700"),
             QStringLiteral("--hide-docks")});
    QVERIFY(p.waitForFinished(600000));
    const QString out = QString::fromLocal8Bit(p.readAllStandardOutput());
    QVERIFY2(p.exitCode() == 0, qPrintable(QStringLiteral("exit %1: %2").arg(p.exitCode()).arg(QString::fromLocal8Bit(p.readAllStandardError()))));
    QVERIFY(out.contains(QStringLiteral("iterations 20")));
    // The drawn node count printed by the studio equals the snapshot's.
    QRegularExpression drawn(QStringLiteral("drawn_nodes (\\d+)\\nsnapshot_nodes (\\d+)"));
    const auto m = drawn.match(out);
    QVERIFY2(m.hasMatch(), qPrintable(out));
    QCOMPARE(m.captured(1), m.captured(2));
    const QImage image(png);
    QVERIFY(!image.isNull());
    QVERIFY(facts(image).foreground > 0.25);

    // A bad scene: exit 2 and one `error: FILE:LINE: reason` line, no crash.
    const QString bad = dir.filePath(QStringLiteral("bad.yaml"));
    {
      QFile f(bad);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("name: x\nobstacles: {\n");
    }
    QProcess q;
    q.start(QStringLiteral(REGRASP_STUDIO_EXE), {bad, QStringLiteral("--screenshot"), dir.filePath(QStringLiteral("x.png"))});
    QVERIFY(q.waitForFinished(60000));
    QCOMPARE(q.exitStatus(), QProcess::NormalExit);
    QCOMPARE(q.exitCode(), 2);
    const QString err = QString::fromLocal8Bit(q.readAllStandardError());
    QVERIFY2(err.contains(QStringLiteral("error: ") + bad + QStringLiteral(":")), qPrintable(err));
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("x.png"))));
  }
};

int main(int argc, char** argv) {
  regrasp::gui::setDefaultSurfaceFormat();  // before the QApplication, as the studio does
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("Regrasp"));
  QApplication::setApplicationName(QStringLiteral("regrasp-studio-test"));
  StudioTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_studio.moc"
