#pragma once
// The studio's main window: the 3D view in the centre, docks around it, menus and the toolbar.
#include <QMainWindow>
#include <QString>
#include <memory>
#include <unordered_set>

#include "regrasp/gui/path_playback.h"
#include "regrasp/gui/planning_session.h"
#include "regrasp/gui/roadmap_node.h"
#include "regrasp/gui/scene_view.h"
#include "regrasp/gui/settings.h"
#include "regrasp/gui/viewer_widget.h"

class QAction;
class QLabel;
class QMenu;

namespace regrasp::gui {

class EventLog;
class ParameterPanel;
class PathPlayer;
class SceneTree;
class StatsPanel;

/// How the window is used: interactively (message boxes, remembered layout and recent files)
/// or by a script / test (errors go to lastError() and stderr, nothing is written to settings).
struct MainWindowOptions {
  bool interactive = true;
  PlannerFactory plannerFactory = makeManipulationPlanner;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
public:
  explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a scene file. On a bad file shows `file:line: reason` (message box when interactive)
  /// and keeps the current scene; returns false.
  bool openScene(const QString& path);
  /// Writes the last result as JSON (docs/path-format.md). False (and lastError()) on failure.
  bool exportResult(const QString& path);
  const QString& lastError() const { return lastError_; }

  PlanningSession& session() { return *session_; }
  SceneView& sceneView() { return *view_; }
  ViewerWidget* viewer() const { return viewer_; }
  EventLog* eventLog() const { return eventLog_; }
  PathPlayer* player() const { return player_; }
  ParameterPanel* parameters() const { return parameters_; }
  StatsPanel* statistics() const { return stats_; }
  SceneTree* sceneTree() const { return tree_; }
  QMenu* recentMenu() const { return recentMenu_; }
  /// Roadmap nodes currently drawn in the view (counted from the drawing itself).
  int drawnRoadmapNodes() const { return view_->roadmap().drawnNodes(); }
  /// Iteration of the roadmap currently drawn.
  int drawnIteration() const { return drawnIteration_; }
  /// Shows every dock or none (for view-only screenshots).
  void setDocksVisible(bool visible);
  void setRoadmapStyle(const RoadmapStyle& style);
  const RoadmapStyle& roadmapStyle() const { return style_; }

protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

private:
  void buildActions();
  void buildDocks();
  void updateActions();
  void updateRecentMenu();
  void showError(const QString& title, const QString& text);
  void redrawRoadmap();
  void onProgress(int firstNew);
  void onEventSelected(int index);
  void onSolved();
  void applySettings(const PlannerSettings& settings);
  void rebuildView();
  void saveScreenshot();
  void exportResultDialog();
  bool settingsPending() const;

  MainWindowOptions options_;
  StudioSettings settings_;
  std::unique_ptr<SceneView> view_;
  std::shared_ptr<const Scene> scene_;
  PlanningSession* session_ = nullptr;
  ViewerWidget* viewer_ = nullptr;
  SceneTree* tree_ = nullptr;
  ParameterPanel* parameters_ = nullptr;
  StatsPanel* stats_ = nullptr;
  EventLog* eventLog_ = nullptr;
  PathPlayer* player_ = nullptr;
  QList<QDockWidget*> docks_;
  QMenu* recentMenu_ = nullptr;
  QLabel* stateLabel_ = nullptr;
  RoadmapStyle style_;
  std::unordered_set<int> highlight_;
  int selectedEvent_ = -1;
  int drawnIteration_ = 0;
  QString lastError_;
  PathPlayback::Traces traces_;  // of the current solution

  QAction *openAct_, *reloadAct_, *exportAct_, *screenshotAct_, *quitAct_;
  QAction *runAct_, *pauseAct_, *stepAct_, *stopAct_, *resetAct_, *solveAct_;
  QAction *fitAct_, *gridAct_, *goalAct_, *roadmapAct_, *edgesAct_, *objectPointsAct_,
      *toolPointsAct_, *pathAct_, *roleColorsAct_, *collisionAct_;
};

}  // namespace regrasp::gui
