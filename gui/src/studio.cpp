#include "regrasp/gui/studio.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QImage>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "regrasp/gui/event_log.h"
#include "regrasp/gui/main_window.h"
#include "regrasp/gui/parameter_panel.h"
#include "regrasp/gui/path_player.h"
#include "regrasp/parameters.h"

// Resources compiled into the static library must be registered by name, from the global
// namespace, or the linker drops them.
void regraspInitStudioResources() {
  static std::once_flag once;
  std::call_once(once, [] { Q_INIT_RESOURCE(studio); });
}

namespace regrasp::gui {

void setDefaultSurfaceFormat() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setProfile(QSurfaceFormat::CompatibilityProfile);  // OSG uses the fixed-function pipeline
  f.setDepthBufferSize(24);
  f.setStencilBufferSize(8);
  f.setSamples(4);  // smooth roadmap lines
  QSurfaceFormat::setDefaultFormat(f);
}

namespace {

int fail(const QString& message) {
  std::fprintf(stderr, "error: %s\n", message.toLocal8Bit().constData());
  return 2;
}

void waitUntilIdle(PlanningSession& session) {
  while (session.busy()) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents);
  QCoreApplication::processEvents();
}

void settle() {
  for (int i = 0; i < 5; ++i) QCoreApplication::processEvents();
}

std::optional<ViewPreset> presetNamed(const QString& name) {
  if (name == QLatin1String("iso")) return ViewPreset::Iso;
  if (name == QLatin1String("front")) return ViewPreset::Front;
  if (name == QLatin1String("back")) return ViewPreset::Back;
  if (name == QLatin1String("left")) return ViewPreset::Left;
  if (name == QLatin1String("right")) return ViewPreset::Right;
  if (name == QLatin1String("top")) return ViewPreset::Top;
  return std::nullopt;
}

}  // namespace

int runStudio(int argc, char** argv) {
  setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("Regrasp"));
  QApplication::setApplicationName(QStringLiteral("regrasp-studio"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));
  regraspInitStudioResources();

  QCommandLineParser cli;
  cli.setApplicationDescription(QStringLiteral(
      "Regrasp Studio: manipulation planning with probabilistic roadmaps (Siméon et al. 2004)."));
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument(QStringLiteral("scene"), QStringLiteral("Scene file (YAML) to open."), QStringLiteral("[scene]"));
  const QCommandLineOption screenshot(QStringLiteral("screenshot"), QStringLiteral("Render the 3D view to FILE (PNG) and exit."), QStringLiteral("FILE"));
  const QCommandLineOption screenshotWindow(QStringLiteral("screenshot-window"), QStringLiteral("Render the whole window to FILE (PNG) and exit."), QStringLiteral("FILE"));
  const QCommandLineOption runSteps(QStringLiteral("run-steps"), QStringLiteral("Run N expansion steps on the worker first."), QStringLiteral("N"));
  const QCommandLineOption solve(QStringLiteral("solve"), QStringLiteral("Solve the query (after --run-steps: from that roadmap; alone: exactly `regrasp plan`)."));
  const QCommandLineOption playAt(QStringLiteral("play-at"), QStringLiteral("Show the solution playback at fraction F (0..1)."), QStringLiteral("F"));
  const QCommandLineOption selectEvent(QStringLiteral("select-event"), QStringLiteral("Select expansion event K (0-based) in the log: ghost preview and replay."), QStringLiteral("K"));
  const QCommandLineOption timeline(QStringLiteral("timeline"), QStringLiteral("Replay the roadmap as it was after step K ('most-components': the last step with the most components)."), QStringLiteral("K"));
  const QCommandLineOption param(QStringLiteral("param"), QStringLiteral("Set a planner parameter, e.g. alpha=0.5 (repeatable)."), QStringLiteral("NAME=VALUE"));
  const QCommandLineOption view(QStringLiteral("view"), QStringLiteral("Camera preset: iso, front, back, left, right, top."), QStringLiteral("PRESET"));
  const QCommandLineOption zoom(QStringLiteral("zoom"), QStringLiteral("Move the camera closer by factor F (> 1) after framing."), QStringLiteral("F"));
  const QCommandLineOption size(QStringLiteral("size"), QStringLiteral("Window size WxH."), QStringLiteral("WxH"));
  const QCommandLineOption hideDocks(QStringLiteral("hide-docks"), QStringLiteral("Hide the docks (the 3D view fills the window)."));
  const QCommandLineOption toolPoints(QStringLiteral("tool-points"), QStringLiteral("Also draw the roadmap at the end-effector's position."));
  const QCommandLineOption exportJson(QStringLiteral("export"), QStringLiteral("Write the result JSON to FILE after --solve."), QStringLiteral("FILE"));
  const QCommandLineOption printStats(QStringLiteral("print-stats"), QStringLiteral("Print the planner counters and the drawn node count."));
  for (const auto& o : {screenshot, screenshotWindow, runSteps, solve, playAt, selectEvent, timeline, param,
                        view, zoom, size, hideDocks, toolPoints, exportJson, printStats})
    cli.addOption(o);
  cli.process(app);

  const bool headless = cli.isSet(screenshot) || cli.isSet(screenshotWindow);
  MainWindowOptions options;
  options.interactive = !headless;
  MainWindow window(options);
  if (cli.isSet(size)) {
    const QStringList wh = cli.value(size).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    const int w = wh.size() == 2 ? wh[0].toInt(&okW) : 0, h = wh.size() == 2 ? wh[1].toInt(&okH) : 0;
    if (!okW || !okH || w < 200 || h < 150) return fail(QStringLiteral("--size: expected WxH, got '%1'").arg(cli.value(size)));
    window.resize(w, h);
  }
  if (cli.isSet(hideDocks)) window.setDocksVisible(false);
  window.show();
  settle();

  const QStringList positional = cli.positionalArguments();
  if (!positional.isEmpty() && !window.openScene(positional.first()) && headless) return 2;
  if (positional.isEmpty() && (cli.isSet(runSteps) || cli.isSet(solve)))
    return fail(QStringLiteral("--run-steps and --solve need a scene file"));

  if (cli.isSet(toolPoints)) {
    RoadmapStyle s = window.roadmapStyle();
    s.toolPoints = true;
    window.setRoadmapStyle(s);
  }
  if (cli.isSet(param)) {
    PlannerSettings settings = window.session().settings();
    for (const QString& assignment : cli.values(param)) {
      const int eq = assignment.indexOf(QLatin1Char('='));
      const ParameterDecl* decl = eq > 0 ? findParameter(assignment.left(eq).toStdString()) : nullptr;
      bool ok = false;
      const double value = eq > 0 ? assignment.mid(eq + 1).toDouble(&ok) : 0.0;
      if (!decl || !ok) return fail(QStringLiteral("--param: expected NAME=VALUE with a declared parameter, got '%1'").arg(assignment));
      try {
        setParameter(settings, *decl, value);
      } catch (const std::invalid_argument& e) {
        return fail(QStringLiteral("--param: %1").arg(QString::fromStdString(e.what())));
      }
    }
    window.parameters()->setSettings(settings);
    window.session().setSettings(settings);
    window.session().reset();
  }

  PlanningSession& session = window.session();
  waitUntilIdle(session);
  if (cli.isSet(runSteps)) {
    bool ok = false;
    const int n = cli.value(runSteps).toInt(&ok);
    if (!ok || n < 0) return fail(QStringLiteral("--run-steps: expected a count, got '%1'").arg(cli.value(runSteps)));
    session.runSteps(n);
    waitUntilIdle(session);
  }
  int code = 0;
  if (cli.isSet(solve)) {
    session.solve();
    waitUntilIdle(session);
    if (!session.result() || !session.result()->solved) code = 1;
    std::printf("solve: %s\n", session.result() ? session.result()->status.c_str() : "no result");
  }
  if (cli.isSet(selectEvent)) {
    bool ok = false;
    const int k = cli.value(selectEvent).toInt(&ok);
    if (!ok || k < 0 || k >= static_cast<int>(session.events().size()))
      return fail(QStringLiteral("--select-event: no event %1 (the log has %2)").arg(cli.value(selectEvent)).arg(session.events().size()));
    window.eventLog()->selectEvent(k);
  }
  if (cli.isSet(timeline)) {
    bool ok = false;
    int k = cli.value(timeline).toInt(&ok);
    if (cli.value(timeline) == QLatin1String("most-components")) {
      int most = -1;
      for (const auto& e : session.events())
        if (e.componentsAfter >= most) most = e.componentsAfter, k = e.iteration, ok = true;
    }
    if (!ok || k < 0) return fail(QStringLiteral("--timeline: expected a step, got '%1'").arg(cli.value(timeline)));
    window.eventLog()->setTimeline(k);
  }
  if (cli.isSet(playAt)) {
    bool ok = false;
    const double f = cli.value(playAt).toDouble(&ok);
    if (!ok || f < 0 || f > 1) return fail(QStringLiteral("--play-at: expected a fraction in [0, 1], got '%1'").arg(cli.value(playAt)));
    if (!window.player()->hasPath()) {
      std::fprintf(stderr, "warning: --play-at: no solution to play\n");
      code = 1;
    }
    window.player()->seekFraction(f);
  }
  if (cli.isSet(exportJson) && !window.exportResult(cli.value(exportJson)))
    return fail(QStringLiteral("--export: %1").arg(window.lastError()));
  settle();
  if (cli.isSet(view) || headless) {
    const auto preset = presetNamed(cli.isSet(view) ? cli.value(view) : QStringLiteral("iso"));
    if (!preset) return fail(QStringLiteral("--view: unknown preset '%1'").arg(cli.value(view)));
    window.viewer()->setView(*preset);  // reframe now that the layout is final
  }
  if (cli.isSet(zoom)) {
    bool ok = false;
    const double z = cli.value(zoom).toDouble(&ok);
    if (!ok || z <= 0) return fail(QStringLiteral("--zoom: expected a positive factor, got '%1'").arg(cli.value(zoom)));
    window.viewer()->zoom(z);
  }
  if (cli.isSet(printStats)) {
    const PlannerStats& s = session.stats();
    std::printf("iterations %d\nnodes %d\ncomponents %d\ncollision_checks %llu\ndrawn_nodes %d\nsnapshot_nodes %zu\n",
                s.iterations, s.manipulationNodes, s.components,
                static_cast<unsigned long long>(s.collisionChecks), window.drawnRoadmapNodes(),
                session.snapshot()->nodes.size());
    std::printf("added_events");  // log indices of the steps that added a node (for --select-event)
    for (std::size_t i = 0; i < session.events().size(); ++i)
      if (session.events()[i].node >= 0) std::printf(" %zu", i);
    std::printf("\n");
  }
  if (headless) {
    settle();
    if (cli.isSet(screenshot)) {
      const QImage image = window.viewer()->renderImage();
      if (image.isNull() || !image.save(cli.value(screenshot)))
        return fail(QStringLiteral("%1: cannot write the screenshot").arg(cli.value(screenshot)));
    }
    if (cli.isSet(screenshotWindow)) {
      const QImage image = window.grab().toImage();
      if (image.isNull() || !image.save(cli.value(screenshotWindow)))
        return fail(QStringLiteral("%1: cannot write the screenshot").arg(cli.value(screenshotWindow)));
    }
    return code;
  }
  return app.exec();
}

}  // namespace regrasp::gui
