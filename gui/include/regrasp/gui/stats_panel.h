#pragma once
// The statistics dock: the paper's Table-1 counters, live, and nodes / components over time.
#include <QPointF>
#include <QVector>
#include <QWidget>
#include <map>
#include <vector>

#include "regrasp/manip/planner.h"

class QFormLayout;
class QLabel;
namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace regrasp::gui {

/// Counters polled from the planner's snapshots and a QtCharts plot of the graph's growth.
class StatsPanel : public QWidget {
  Q_OBJECT
public:
  explicit StatsPanel(QWidget* parent = nullptr);
  /// New counters, and the events (from `first` on) that extend the chart.
  void update(const PlannerStats& stats, const std::vector<ExpansionEvent>& events, int first,
              double alpha, int ntry);
  void setStatus(const QString& status);
  void clear();
  /// Text of one counter row, by its key ("iterations", "nodes", ...), for tests.
  QString value(const QString& key) const;

private:
  void row(const QString& key, const QString& label, const QString& tip = {});
  QFormLayout* form_ = nullptr;
  std::map<QString, QLabel*> values_;
  QtCharts::QChartView* chart_ = nullptr;
  QtCharts::QLineSeries* nodes_ = nullptr;
  QtCharts::QLineSeries* components_ = nullptr;
  // The series' points, handed over whole: QXYSeries::append(list) redraws the line once per point
  // added, which a fast planner's thousands of expansions turned into minutes on the GUI thread.
  QVector<QPointF> nodePoints_, componentPoints_;
  QtCharts::QValueAxis *time_ = nullptr, *count_ = nullptr, *compAxis_ = nullptr;
  double maxTime_ = 0;
  int maxNodes_ = 0, maxComponents_ = 0;
};

}  // namespace regrasp::gui
