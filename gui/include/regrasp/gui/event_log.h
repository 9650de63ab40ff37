#pragma once
// The event log dock: every EXPAND_MANIP_GRAPH step, and the timeline that replays the roadmap.
#include <QAbstractTableModel>
#include <QWidget>
#include <vector>

#include "regrasp/manip/planner.h"

class QCheckBox;
class QLabel;
class QSlider;
class QSortFilterProxyModel;
class QTableView;

namespace regrasp::gui {

/// Table over the session's event list (which it does not own): one row per expansion step.
class EventLogModel : public QAbstractTableModel {
  Q_OBJECT
public:
  enum Column { Step, Adjacency, Outcome, Node, Linked, Merged, Nodes, Components, Time, ColumnCount };
  explicit EventLogModel(const std::vector<ExpansionEvent>& events, QObject* parent = nullptr);
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;
  /// The event list grew (rows from `shown` to its size are new) or was cleared.
  void refresh();

private:
  const std::vector<ExpansionEvent>& events_;
  int shown_ = 0;
};

/// Words for an outcome / adjacency, as the log and the status bar print them.
QString outcomeText(ExpansionEvent::Outcome o);
QString adjacencyText(Adjacency a);

/// The log table, a filter for steps that added a node, and the timeline slider. The slider at
/// its right end follows the live roadmap; anywhere else it replays the roadmap after that step.
class EventLog : public QWidget {
  Q_OBJECT
public:
  explicit EventLog(const std::vector<ExpansionEvent>& events, QWidget* parent = nullptr);
  /// New events (or a cleared list): updates the table and the timeline range.
  void refresh();
  /// Selects the row of event `index` (into the event list); -1 clears the selection.
  void selectEvent(int index);
  int selectedEvent() const;
  /// Moves the timeline (to the end = live).
  void setTimeline(int iteration);
  int timeline() const;
  bool live() const;
  EventLogModel* model() const { return model_; }

signals:
  /// Index into the event list, or -1.
  void eventSelected(int index);
  /// The roadmap to show: after `iteration`, or the live one.
  void timelineChanged(int iteration, bool live);

private:
  void updateTimelineLabel();
  const std::vector<ExpansionEvent>& events_;
  EventLogModel* model_;
  QSortFilterProxyModel* proxy_;
  QTableView* table_;
  QCheckBox* addedOnly_;
  QCheckBox* follow_;
  QSlider* timeline_;
  QLabel* timelineLabel_;
};

}  // namespace regrasp::gui
