#include "regrasp/gui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScrollArea>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>
#include <cstdio>
#include <fstream>

#include "regrasp/cgcp/closed_chain.h"
#include "regrasp/error.h"
#include "regrasp/gui/event_log.h"
#include "regrasp/gui/parameter_panel.h"
#include "regrasp/gui/path_player.h"
#include "regrasp/gui/scene_tree.h"
#include "regrasp/gui/stats_panel.h"
#include "regrasp/manip/manipulation_path.h"
#include "regrasp/parameters.h"

namespace regrasp::gui {

namespace {
QIcon icon(const char* name) { return QIcon(QStringLiteral(":/icons/%1.svg").arg(QLatin1String(name))); }

bool isSceneFile(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  return suffix == QLatin1String("yaml") || suffix == QLatin1String("yml");
}

bool sameSettings(const PlannerSettings& a, const PlannerSettings& b) {
  for (const ParameterDecl& d : plannerParameters())
    if (d.get(a) != d.get(b)) return false;
  return true;
}

QString stateText(PlanningSession::State s) {
  switch (s) {
    case PlanningSession::State::NoScene: return QObject::tr("no scene");
    case PlanningSession::State::Idle: return QObject::tr("idle");
    case PlanningSession::State::Expanding: return QObject::tr("expanding roadmap…");
    case PlanningSession::State::Solving: return QObject::tr("solving…");
  }
  return {};
}
}  // namespace

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)), settings_(options_.interactive) {
  setObjectName(QStringLiteral("RegraspStudio"));
  setWindowIcon(icon("regrasp-studio"));
  setAcceptDrops(true);
  setDockNestingEnabled(true);

  view_ = std::make_unique<SceneView>();
  viewer_ = new ViewerWidget(this);
  viewer_->setObjectName(QStringLiteral("viewer"));
  viewer_->setSceneData(view_->root());
  viewer_->setBackground(view_->options().palette.background);
  viewer_->setContentBounds(view_->contentBounds());
  viewer_->setView(ViewPreset::Iso);
  viewer_->setHint(tr("<b>No scene loaded</b><br><br>File ▸ Open… (Ctrl+O), a recent file, or drop "
                      "a scene .yaml file here.<br><br>Left drag: orbit · middle drag or Shift+left: "
                      "pan · wheel or right drag: zoom · double click: fit"));
  setCentralWidget(viewer_);

  session_ = new PlanningSession(options_.plannerFactory, this);
  style_.objectPoints = settings_.value(QStringLiteral("roadmap/objectPoints")).toBool();
  style_.toolPoints = settings_.value(QStringLiteral("roadmap/toolPoints")).toBool();
  style_.edges = settings_.value(QStringLiteral("roadmap/edges")).toBool();

  buildDocks();
  buildActions();

  stateLabel_ = new QLabel(this);
  statusBar()->addPermanentWidget(stateLabel_);
  connect(session_, &PlanningSession::stateChanged, this, [this](PlanningSession::State s) {
    stateLabel_->setText(stateText(s));
    updateActions();
  });
  connect(session_, &PlanningSession::progressed, this, &MainWindow::onProgress);
  connect(session_, &PlanningSession::stageChanged, this,
          [this](const QString& s) { statusBar()->showMessage(s, 4000); });
  connect(session_, &PlanningSession::commandFinished, this, [this](const QString& status) {
    stats_->setStatus(status);
    QString msg = tr("Planner: %1").arg(status);
    if (session_->lastStopLatency() >= 0 && status == QLatin1String("stopped"))
      msg += tr(" (stopped in %1 ms)").arg(session_->lastStopLatency(), 0, 'f', 1);
    statusBar()->showMessage(msg, 6000);
    updateActions();
  });
  connect(session_, &PlanningSession::errorOccurred, this,
          [this](const QString& m) { showError(tr("Planner error"), m); });
  connect(session_, &PlanningSession::solved, this, &MainWindow::onSolved);
  connect(session_, &PlanningSession::cleared, this, [this] {
    eventLog_->refresh();
    stats_->clear();
    selectedEvent_ = -1;
    highlight_.clear();
    view_->clearPreview();
    player_->clear(tr("No solution yet: grow a roadmap (Run, Step) and Solve (F6)."));
    traces_ = {};
    view_->setPathTrace({}, {});
    view_->showStart();
    redrawRoadmap();
    parameters_->setPendingReset(false);
    updateActions();
  });

  const QSize size(settings_.value(QStringLiteral("window/width")).toInt(),
                   settings_.value(QStringLiteral("window/height")).toInt());
  resize(size.isValid() ? size : QSize(1560, 960));
  if (options_.interactive) {
    restoreGeometry(settings_.windowGeometry());
    restoreState(settings_.windowState());
  }
  tree_->setScene(nullptr);
  stateLabel_->setText(stateText(session_->state()));
  setWindowTitle(tr("Regrasp Studio"));
  updateActions();
}

MainWindow::~MainWindow() {
  session_->stop();
}

void MainWindow::buildDocks() {
  auto dock = [this](const QString& title, const QString& name, QWidget* w, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(area, d);
    docks_ << d;
    return d;
  };
  tree_ = new SceneTree(this);
  auto* treeDock = dock(tr("Scene"), QStringLiteral("sceneDock"), tree_, Qt::LeftDockWidgetArea);
  parameters_ = new ParameterPanel(this);
  auto* paramScroll = new QScrollArea(this);
  paramScroll->setWidget(parameters_);
  paramScroll->setWidgetResizable(true);
  paramScroll->setFrameShape(QFrame::NoFrame);
  paramScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* paramDock = dock(tr("Planner"), QStringLiteral("plannerDock"), paramScroll, Qt::LeftDockWidgetArea);
  splitDockWidget(treeDock, paramDock, Qt::Vertical);
  stats_ = new StatsPanel(this);
  auto* statsDock = dock(tr("Statistics"), QStringLiteral("statsDock"), stats_, Qt::RightDockWidgetArea);
  player_ = new PathPlayer(this);
  auto* playerDock = dock(tr("Path player"), QStringLiteral("playerDock"), player_, Qt::RightDockWidgetArea);
  eventLog_ = new EventLog(session_->events(), this);
  auto* eventDock = dock(tr("Event log"), QStringLiteral("eventDock"), eventLog_, Qt::BottomDockWidgetArea);
  // Side docks run the full height; the event log sits under the 3D view only.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  resizeDocks({treeDock, paramDock}, {330, 570}, Qt::Vertical);
  resizeDocks({statsDock, playerDock}, {500, 400}, Qt::Vertical);
  resizeDocks({treeDock, playerDock}, {360, 390}, Qt::Horizontal);
  resizeDocks({eventDock}, {230}, Qt::Vertical);

  connect(tree_, &SceneTree::layerToggled, this, [this](Layer l, bool on) {
    view_->setLayerVisible(l, on);
    if (l == Layer::Goal) goalAct_->setChecked(on);
    viewer_->update();
  });
  connect(tree_, &SceneTree::obstacleToggled, this, [this](int i, bool on) {
    view_->setObstacleVisible(i, on);
    viewer_->update();
  });
  connect(parameters_, &ParameterPanel::settingsChanged, this, &MainWindow::applySettings);
  connect(eventLog_, &EventLog::eventSelected, this, &MainWindow::onEventSelected);
  connect(eventLog_, &EventLog::timelineChanged, this, [this](int, bool) { redrawRoadmap(); });
  connect(player_, &PathPlayer::frameChanged, this, [this](const PathPlayback::Frame& f) {
    view_->showState(f.q, f.object);
    viewer_->update();
  });
  connect(player_, &PathPlayer::exportRequested, this, &MainWindow::exportResultDialog);
}

void MainWindow::buildActions() {
  auto action = [this](const QString& text, const char* iconName, const QKeySequence& key,
                       const QString& tip = {}) {
    auto* a = new QAction(text, this);
    if (iconName) a->setIcon(icon(iconName));
    if (!key.isEmpty()) a->setShortcut(key);
    a->setToolTip(tip.isEmpty() ? text : tip);
    a->setStatusTip(tip);
    return a;
  };
  auto toggle = [this](const QString& text, bool on) {
    auto* a = new QAction(text, this);
    a->setCheckable(true);
    a->setChecked(on);
    return a;
  };

  // File
  openAct_ = action(tr("&Open Scene…"), "open", QKeySequence::Open, tr("Open a scene file (YAML)"));
  reloadAct_ = action(tr("&Reload Scene"), nullptr, QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  exportAct_ = action(tr("&Export Result JSON…"), "export", QKeySequence(Qt::CTRL | Qt::Key_E),
                      tr("Write the last solution and statistics as JSON"));
  screenshotAct_ = action(tr("Save &Screenshot…"), "camera", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  quitAct_ = action(tr("&Quit"), nullptr, QKeySequence::Quit);
  auto* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openAct_);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  file->addAction(reloadAct_);
  file->addSeparator();
  file->addAction(exportAct_);
  file->addAction(screenshotAct_);
  file->addSeparator();
  file->addAction(quitAct_);
  connect(openAct_, &QAction::triggered, this, [this] {
    const QString start = scene_ ? QFileInfo(QString::fromStdString(scene_->path)).absolutePath() : QString();
    const QString path = QFileDialog::getOpenFileName(this, tr("Open scene"), start,
                                                      tr("Scene files (*.yaml *.yml);;All files (*)"));
    if (!path.isEmpty()) openScene(path);
  });
  connect(reloadAct_, &QAction::triggered, this, [this] {
    if (scene_) openScene(QString::fromStdString(scene_->path));
  });
  connect(exportAct_, &QAction::triggered, this, &MainWindow::exportResultDialog);
  connect(screenshotAct_, &QAction::triggered, this, &MainWindow::saveScreenshot);
  connect(quitAct_, &QAction::triggered, this, &QWidget::close);
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::updateRecentMenu);
  updateRecentMenu();

  // Planner
  runAct_ = action(tr("&Run"), "play", QKeySequence(Qt::Key_F5),
                   tr("Expand the manipulation graph until ntry consecutive failures, the time limit, "
                      "Pause or Stop"));
  pauseAct_ = action(tr("&Pause"), "pause", QKeySequence(Qt::Key_F8), tr("Pause after the current step"));
  stepAct_ = action(tr("S&tep"), "step", QKeySequence(Qt::Key_F10), tr("One EXPAND_MANIP_GRAPH iteration"));
  stopAct_ = action(tr("&Stop"), "stop", QKeySequence(Qt::SHIFT | Qt::Key_F5),
                    tr("Stop expansion or the query after the current step"));
  resetAct_ = action(tr("R&eset"), "reset", QKeySequence(Qt::CTRL | Qt::Key_R),
                     tr("Discard the roadmap; a new planner with the panel's parameters"));
  solveAct_ = action(tr("S&olve"), "solve", QKeySequence(Qt::Key_F6),
                     tr("Expand until start and goal connect, then the query: search, dichotomic "
                        "transform, smoothing (from a fresh planner: what `regrasp plan` does)"));
  auto* planner = menuBar()->addMenu(tr("&Planner"));
  for (QAction* a : {runAct_, pauseAct_, stepAct_, stopAct_, resetAct_}) planner->addAction(a);
  planner->addSeparator();
  planner->addAction(solveAct_);
  connect(runAct_, &QAction::triggered, session_, &PlanningSession::run);
  connect(pauseAct_, &QAction::triggered, session_, &PlanningSession::pause);
  connect(stepAct_, &QAction::triggered, session_, &PlanningSession::step);
  connect(stopAct_, &QAction::triggered, session_, &PlanningSession::stop);
  connect(resetAct_, &QAction::triggered, session_, &PlanningSession::reset);
  connect(solveAct_, &QAction::triggered, session_, &PlanningSession::solve);

  // View
  auto* viewMenu = menuBar()->addMenu(tr("&View"));
  fitAct_ = action(tr("&Fit to Scene"), "fit", QKeySequence(Qt::Key_Home));
  connect(fitAct_, &QAction::triggered, viewer_, &ViewerWidget::fitToScene);
  viewMenu->addAction(fitAct_);
  auto* presets = viewMenu->addMenu(tr("View &Presets"));
  const std::pair<QString, ViewPreset> presetList[] = {
      {tr("&Isometric"), ViewPreset::Iso}, {tr("&Front"), ViewPreset::Front},
      {tr("&Back"), ViewPreset::Back},     {tr("&Left"), ViewPreset::Left},
      {tr("&Right"), ViewPreset::Right},   {tr("&Top"), ViewPreset::Top}};
  int key = Qt::Key_1;
  for (const auto& [name, preset] : presetList) {
    auto* a = presets->addAction(name);
    a->setShortcut(QKeySequence(Qt::CTRL | key++));
    const ViewPreset p = preset;
    connect(a, &QAction::triggered, this, [this, p] { viewer_->setView(p); });
  }
  viewMenu->addSeparator();
  gridAct_ = toggle(tr("Floor &Grid"), settings_.value(QStringLiteral("view/grid")).toBool());
  goalAct_ = toggle(tr("&Goal Ghost"), settings_.value(QStringLiteral("view/goalGhost")).toBool());
  roadmapAct_ = toggle(tr("&Roadmap"), true);
  pathAct_ = toggle(tr("Solution &Path"), true);
  pathAct_->setToolTip(tr("The solution's traces: the object while carried, the tool while the gripper is empty"));
  edgesAct_ = toggle(tr("Roadmap &Edges"), style_.edges);
  objectPointsAct_ = toggle(tr("Roadmap at &Object Position"), style_.objectPoints);
  toolPointsAct_ = toggle(tr("Roadmap at &Tool Position"), style_.toolPoints);
  roleColorsAct_ = toggle(tr("&Colour by Role"), settings_.value(QStringLiteral("view/roleColors")).toBool());
  roleColorsAct_->setToolTip(tr("Robot, obstacles and object in the studio's colours instead of the files'"));
  collisionAct_ = toggle(tr("Co&llision Geometry"), settings_.value(QStringLiteral("view/collisionGeometry")).toBool());
  for (QAction* a : {gridAct_, goalAct_, roadmapAct_, edgesAct_, objectPointsAct_, toolPointsAct_, pathAct_})
    viewMenu->addAction(a);
  viewMenu->addSeparator();
  viewMenu->addAction(roleColorsAct_);
  viewMenu->addAction(collisionAct_);
  view_->setLayerVisible(Layer::Grid, gridAct_->isChecked());
  view_->setLayerVisible(Layer::Goal, goalAct_->isChecked());
  connect(gridAct_, &QAction::toggled, this, [this](bool on) {
    view_->setLayerVisible(Layer::Grid, on);
    settings_.setValue(QStringLiteral("view/grid"), on);
    viewer_->update();
  });
  connect(goalAct_, &QAction::toggled, this, [this](bool on) {
    view_->setLayerVisible(Layer::Goal, on);
    settings_.setValue(QStringLiteral("view/goalGhost"), on);
    viewer_->update();
  });
  connect(pathAct_, &QAction::toggled, this, [this](bool on) {
    view_->setLayerVisible(Layer::Path, on);
    viewer_->update();
  });
  connect(roadmapAct_, &QAction::toggled, this, [this](bool on) {
    view_->setLayerVisible(Layer::Roadmap, on);
    viewer_->update();
  });
  auto styleChanged = [this] {
    RoadmapStyle s = style_;
    s.edges = edgesAct_->isChecked();
    s.objectPoints = objectPointsAct_->isChecked();
    s.toolPoints = toolPointsAct_->isChecked();
    settings_.setValue(QStringLiteral("roadmap/edges"), s.edges);
    settings_.setValue(QStringLiteral("roadmap/objectPoints"), s.objectPoints);
    settings_.setValue(QStringLiteral("roadmap/toolPoints"), s.toolPoints);
    setRoadmapStyle(s);
  };
  for (QAction* a : {edgesAct_, objectPointsAct_, toolPointsAct_}) connect(a, &QAction::toggled, this, styleChanged);
  connect(roleColorsAct_, &QAction::toggled, this, [this](bool on) {
    settings_.setValue(QStringLiteral("view/roleColors"), on);
    rebuildView();
  });
  connect(collisionAct_, &QAction::toggled, this, [this](bool on) {
    settings_.setValue(QStringLiteral("view/collisionGeometry"), on);
    rebuildView();
  });
  viewMenu->addSeparator();
  auto* panels = viewMenu->addMenu(tr("&Panels"));
  for (QDockWidget* d : docks_) panels->addAction(d->toggleViewAction());

  // Help
  auto* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Mouse and Keys"), this, [this] {
    QMessageBox::information(
        this, tr("Mouse and keys"),
        tr("Left drag: orbit about the vertical axis\nMiddle drag or Shift + left drag: pan\n"
           "Wheel or right drag: zoom\nDouble click or Home: fit to scene\nCtrl+1…6: view presets\n\n"
           "F5 run · F8 pause · F10 step · Shift+F5 stop · Ctrl+R reset · F6 solve"));
  });
  help->addAction(tr("&About Regrasp Studio"), this, [this] {
    QMessageBox::about(this, tr("About Regrasp Studio"),
                       tr("<b>Regrasp Studio</b><br>Manipulation planning with probabilistic roadmaps "
                          "(Siméon, Laumond, Cortés &amp; Sahbani, IJRR 2004).<br>Qt %1, OpenSceneGraph.")
                           .arg(QLatin1String(qVersion())));
  });

  // Toolbars
  auto* fileBar = addToolBar(tr("File"));
  fileBar->setObjectName(QStringLiteral("fileToolbar"));
  fileBar->addAction(openAct_);
  fileBar->addAction(exportAct_);
  fileBar->addAction(screenshotAct_);
  auto* plannerBar = addToolBar(tr("Planner"));
  plannerBar->setObjectName(QStringLiteral("plannerToolbar"));
  plannerBar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  for (QAction* a : {runAct_, pauseAct_, stepAct_, stopAct_, resetAct_, solveAct_})
    plannerBar->addAction(a);
  auto* viewBar = addToolBar(tr("View"));
  viewBar->setObjectName(QStringLiteral("viewToolbar"));
  viewBar->addAction(fitAct_);
}

void MainWindow::updateActions() {
  const auto s = session_->state();
  const bool scene = scene_ != nullptr;
  const bool idle = s == PlanningSession::State::Idle;
  runAct_->setEnabled(scene && idle);
  stepAct_->setEnabled(scene && idle);
  pauseAct_->setEnabled(s == PlanningSession::State::Expanding);
  stopAct_->setEnabled(session_->busy());
  resetAct_->setEnabled(scene);
  solveAct_->setEnabled(scene && idle);
  reloadAct_->setEnabled(scene && !session_->busy());
  exportAct_->setEnabled(session_->result().has_value());
}

void MainWindow::updateRecentMenu() {
  recentMenu_->clear();
  const QStringList files = settings_.recentFiles();
  for (const QString& f : files) {
    auto* a = recentMenu_->addAction(QFileInfo(f).fileName() + QStringLiteral("  —  ") + f);
    a->setData(f);
    connect(a, &QAction::triggered, this, [this, f] { openScene(f); });
  }
  if (files.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
  recentMenu_->addSeparator();
  auto* clear = recentMenu_->addAction(tr("Clear List"));
  clear->setEnabled(!files.isEmpty());
  connect(clear, &QAction::triggered, this, [this] {
    settings_.clearRecentFiles();
    updateRecentMenu();
  });
}

void MainWindow::showError(const QString& title, const QString& text) {
  lastError_ = text;
  std::fprintf(stderr, "error: %s\n", text.toLocal8Bit().constData());
  if (!options_.interactive) return;
  // Window-modal and non-blocking: the planner's progress keeps flowing behind it.
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName(QStringLiteral("errorBox"));
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setTextInteractionFlags(Qt::TextSelectableByMouse);
  box->open();
}

bool MainWindow::openScene(const QString& path) {
  std::shared_ptr<const Scene> scene;
  QApplication::setOverrideCursor(Qt::WaitCursor);
  try {
    scene = loadScene(QFileInfo(path).absoluteFilePath().toStdString());
  } catch (const LoadError& e) {
    QApplication::restoreOverrideCursor();
    showError(tr("Cannot open scene"), QString::fromStdString(e.what()));
    return false;
  } catch (const std::exception& e) {
    QApplication::restoreOverrideCursor();
    showError(tr("Cannot open scene"), QStringLiteral("%1: %2").arg(path, QString::fromStdString(e.what())));
    return false;
  }
  QApplication::restoreOverrideCursor();
  session_->stop();
  scene_ = scene;
  selectedEvent_ = -1;  // indices into the old scene's log
  highlight_.clear();
  rebuildView();
  const osg::BoundingBox box = view_->contentBounds();
  viewer_->setContentBounds(box);
  const QString preset = settings_.value(QStringLiteral("view/preset")).toString();
  viewer_->setView(preset == QLatin1String("top") ? ViewPreset::Top
                   : preset == QLatin1String("front") ? ViewPreset::Front
                                                      : ViewPreset::Iso);
  viewer_->setHint({});
  tree_->setScene(scene_.get());
  parameters_->setSettings(scene_->planner);
  session_->setScene(scene_);
  settings_.addRecentFile(path);
  updateRecentMenu();
  setWindowTitle(tr("%1 — Regrasp Studio").arg(QString::fromStdString(scene_->name.empty() ? scene_->path : scene_->name)));
  setWindowFilePath(QFileInfo(path).absoluteFilePath());
  statusBar()->showMessage(tr("Loaded %1").arg(path), 5000);
  for (const auto& w : scene_->warnings) statusBar()->showMessage(QString::fromStdString(w), 8000);
  updateActions();
  return true;
}

void MainWindow::rebuildView() {
  SceneViewOptions o;
  o.roleColors = roleColorsAct_->isChecked();
  o.collisionGeometry = collisionAct_->isChecked();
  view_->setScene(scene_, o);
  if (scene_) style_.nodeRadius = view_->suggestedNodeRadius();
  view_->setLayerVisible(Layer::Grid, gridAct_->isChecked());
  view_->setLayerVisible(Layer::Goal, goalAct_->isChecked());
  view_->setLayerVisible(Layer::Roadmap, roadmapAct_->isChecked());
  view_->setLayerVisible(Layer::Path, pathAct_->isChecked());
  view_->setPathTrace(traces_.transfer, traces_.transit);
  onEventSelected(selectedEvent_);
  redrawRoadmap();
  if (player_->hasPath()) player_->seek(player_->time());
}

void MainWindow::applySettings(const PlannerSettings& settings) {
  session_->setSettings(settings);
  // Nothing built yet: apply at once. Otherwise the roadmap stays until the user resets.
  if (!session_->busy() && session_->stats().iterations == 0 && session_->events().empty() && scene_)
    session_->reset();
  parameters_->setPendingReset(settingsPending());
}

bool MainWindow::settingsPending() const {
  return !sameSettings(session_->settings(), session_->activeSettings());
}

void MainWindow::setRoadmapStyle(const RoadmapStyle& style) {
  style_ = style;
  if (scene_) style_.nodeRadius = view_->suggestedNodeRadius();
  redrawRoadmap();
}

void MainWindow::redrawRoadmap() {
  const auto latest = session_->snapshot();
  if (eventLog_->live()) {
    view_->setRoadmap(*latest, style_, highlight_);
    drawnIteration_ = latest->iteration;
  } else {
    const RoadmapSnapshot past = session_->history().at(*latest, eventLog_->timeline());
    view_->setRoadmap(past, style_, highlight_);
    drawnIteration_ = past.iteration;
  }
  viewer_->update();
}

void MainWindow::onProgress(int firstNew) {
  eventLog_->refresh();
  stats_->update(session_->stats(), session_->events(), firstNew, session_->activeSettings().alpha,
                 session_->activeSettings().ntry);
  redrawRoadmap();
  updateActions();
}

void MainWindow::onEventSelected(int index) {
  selectedEvent_ = index;
  highlight_.clear();
  const auto& events = session_->events();
  if (!scene_ || index < 0 || index >= static_cast<int>(events.size())) {
    view_->clearPreview();
    redrawRoadmap();
    return;
  }
  const ExpansionEvent& e = events[static_cast<std::size_t>(index)];
  if (e.outcome != ExpansionEvent::Outcome::NoSample && e.sample.q.size() == scene_->robot.dof()) {
    view_->setPreview(e.sample.q, cgcpObjectPose(*scene_, e.sample));
  } else {
    view_->clearPreview();
  }
  // The roadmap as it was after this step, with the component the step grew or merged lit up.
  eventLog_->setTimeline(e.iteration);
  if (e.node >= 0) {
    const RoadmapSnapshot past = session_->history().at(*session_->snapshot(), e.iteration);
    for (const auto& n : past.nodes)
      if (n.id == e.node) highlight_.insert(n.component);
  }
  redrawRoadmap();
  statusBar()->showMessage(tr("Step %1: %2 sample, %3; %4 component(s) linked")
                               .arg(e.iteration)
                               .arg(adjacencyText(e.adjacency), outcomeText(e.outcome))
                               .arg(e.linkedComponents),
                           6000);
}

void MainWindow::onSolved() {
  const auto& r = session_->result();
  if (!r || !scene_) return;
  QString status = r->solved ? tr("Solved: %1 segments, %2 re-grasps")
                                   .arg(r->path.segments.size())
                                   .arg(r->path.regrasps())
                             : tr("Not solved: %1").arg(QString::fromStdString(r->status));
  if (!r->solved && !r->reason.empty()) status += QStringLiteral(" — ") + QString::fromStdString(r->reason);
  stats_->setStatus(QString::fromStdString(r->status));
  if (r->solved && !r->path.segments.empty()) {
    view_->clearPreview();
    player_->setPath(*scene_, r->path, status);
    traces_ = player_->playback().traces();
  } else {
    player_->clear(status);
    traces_ = {};
  }
  view_->setPathTrace(traces_.transfer, traces_.transit);
  viewer_->update();
  updateActions();
}

bool MainWindow::exportResult(const QString& path) {
  const auto& r = session_->result();
  if (!r || !scene_) {
    lastError_ = tr("no result to export");
    return false;
  }
  std::ofstream out(path.toStdString());
  if (!out) {
    lastError_ = tr("%1: cannot write").arg(path);
    return false;
  }
  out << toJson(*scene_, *r).dump(2) << '\n';
  return static_cast<bool>(out);
}

void MainWindow::exportResultDialog() {
  if (!session_->result()) return;
  const QString path = QFileDialog::getSaveFileName(this, tr("Export result"), QStringLiteral("result.json"),
                                                    tr("JSON (*.json)"));
  if (path.isEmpty()) return;
  if (!exportResult(path)) showError(tr("Export failed"), lastError_);
  else statusBar()->showMessage(tr("Wrote %1").arg(path), 5000);
}

void MainWindow::saveScreenshot() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save screenshot"), QStringLiteral("regrasp.png"),
                                                    tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  if (!viewer_->renderImage().save(path)) showError(tr("Screenshot failed"), tr("%1: cannot write").arg(path));
}

void MainWindow::setDocksVisible(bool visible) {
  for (QDockWidget* d : docks_) d->setVisible(visible);
}

void MainWindow::closeEvent(QCloseEvent* e) {
  session_->stop();
  settings_.saveWindow(saveGeometry(), saveState());
  QMainWindow::closeEvent(e);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  for (const QUrl& url : e->mimeData()->urls())
    if (url.isLocalFile() && isSceneFile(url.toLocalFile())) {
      e->acceptProposedAction();
      return;
    }
}

void MainWindow::dropEvent(QDropEvent* e) {
  for (const QUrl& url : e->mimeData()->urls())
    if (url.isLocalFile() && isSceneFile(url.toLocalFile())) {
      e->acceptProposedAction();
      openScene(url.toLocalFile());
      return;
    }
}

}  // namespace regrasp::gui
