#include "regrasp/gui/stats_panel.h"

#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>

using namespace QtCharts;

namespace regrasp::gui {

StatsPanel::StatsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  form_ = new QFormLayout;
  form_->setLabelAlignment(Qt::AlignLeft);
  layout->addLayout(form_);
  row("status", tr("Status"));
  row("iterations", tr("Iterations"), tr("EXPAND_MANIP_GRAPH steps"));
  row("nodes", tr("Nodes"), tr("Manipulation-graph nodes in CG∩CP (guards and connectors)"));
  row("components", tr("Components"), tr("Connected components of the manipulation graph"));
  row("coverage", tr("Coverage"), tr("Visibility-PRM estimate cov = 1 − 1/(consecutive failures); "
                                     "the planner converges after ntry failures"));
  row("type1", tr("Prob(Type1)"), tr("α·(1 − cov): chance the next step tries CG∩CP paths"));
  row("checks", tr("Collision checks"));
  row("certified", tr("Certified free"), tr("Motion states a checked state's certificate proved free, not checked"));
  row("cgcpPaths", tr("Local CG∩CP paths"), tr("Type1 local planner calls"));
  row("ttPaths", tr("Transit/transfer paths"), tr("Connection planner queries (Type2)"));
  row("updates", tr("Dynamic updates"), tr("Static roadmap edges relabelled for the object"));
  row("elapsed", tr("Elapsed"), tr("total · in CG∩CP · in transit/transfer"));
  row("smoothing", tr("Smoothing"),
      tr("Re-grasp removal and shortcuts after a Solve found the path: its collision checks and time, "
         "part of the totals above (the paper's Table 1 has no such stage)"));

  nodes_ = new QLineSeries;
  nodes_->setName(tr("nodes"));
  components_ = new QLineSeries;
  components_->setName(tr("components"));
  auto* chart = new QChart;
  chart->addSeries(nodes_);
  chart->addSeries(components_);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->legend()->setAlignment(Qt::AlignTop);
  time_ = new QValueAxis;
  time_->setTitleText(tr("time (s)"));
  time_->setLabelFormat(QStringLiteral("%.1f"));
  count_ = new QValueAxis;
  count_->setLabelFormat(QStringLiteral("%d"));
  count_->setTitleText(tr("nodes"));
  compAxis_ = new QValueAxis;
  compAxis_->setLabelFormat(QStringLiteral("%d"));
  compAxis_->setTitleText(tr("components"));
  chart->addAxis(time_, Qt::AlignBottom);
  chart->addAxis(count_, Qt::AlignLeft);
  chart->addAxis(compAxis_, Qt::AlignRight);
  nodes_->attachAxis(time_);
  nodes_->attachAxis(count_);
  components_->attachAxis(time_);
  components_->attachAxis(compAxis_);
  chart_ = new QChartView(chart, this);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(180);
  layout->addWidget(chart_, 1);
  clear();
}

void StatsPanel::row(const QString& key, const QString& label, const QString& tip) {
  auto* l = new QLabel(label, this);
  auto* v = new QLabel(QStringLiteral("–"), this);
  v->setObjectName(QStringLiteral("stat_") + key);
  v->setTextInteractionFlags(Qt::TextSelectableByMouse);
  if (!tip.isEmpty()) {
    l->setToolTip(tip);
    v->setToolTip(tip);
  }
  form_->addRow(l, v);
  values_[key] = v;
}

QString StatsPanel::value(const QString& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? QString() : it->second->text();
}

void StatsPanel::clear() {
  for (auto& [key, label] : values_)
    if (key != QLatin1String("status")) label->setText(QStringLiteral("–"));
  nodePoints_.clear();
  componentPoints_.clear();
  nodes_->clear();
  components_->clear();
  maxTime_ = 1.0;
  maxNodes_ = maxComponents_ = 1;
  time_->setRange(0, maxTime_);
  count_->setRange(0, 5);
  compAxis_->setRange(0, 5);
}

void StatsPanel::setStatus(const QString& status) { values_["status"]->setText(status); }

void StatsPanel::update(const PlannerStats& s, const std::vector<ExpansionEvent>& events, int first,
                        double alpha, int ntry) {
  values_["iterations"]->setText(QString::number(s.iterations));
  values_["nodes"]->setText(QString::number(s.manipulationNodes));
  values_["components"]->setText(QString::number(s.components));
  const double cov = s.consecutiveFailures > 0 ? 1.0 - 1.0 / s.consecutiveFailures : 0.0;
  values_["coverage"]->setText(tr("%1  (%2 / %3 failures)")
                                   .arg(cov, 0, 'f', 3)
                                   .arg(s.consecutiveFailures)
                                   .arg(ntry));
  values_["type1"]->setText(QString::number(alpha * (1.0 - cov), 'f', 3));
  values_["checks"]->setText(QString::number(s.collisionChecks));
  values_["certified"]->setText(QString::number(s.certifiedStates));
  values_["cgcpPaths"]->setText(QString::number(s.localCgcpPaths));
  values_["ttPaths"]->setText(QString::number(s.transitTransferPaths));
  values_["updates"]->setText(QString::number(s.dynamicUpdates));
  values_["elapsed"]->setText(tr("%1 s · %2 s · %3 s")
                                  .arg(s.totalTime, 0, 'f', 2)
                                  .arg(s.cgcpTime, 0, 'f', 2)
                                  .arg(s.connectionTime, 0, 'f', 2));
  // Until a Solve has smoothed a path there is nothing to report: a dash, as before any update.
  values_["smoothing"]->setText(s.smoothingTime > 0.0 ? tr("%1 checks · %2 s").arg(s.smoothingChecks).arg(s.smoothingTime, 0, 'f', 2)
                                                      : QStringLiteral("–"));
  const int before = nodePoints_.size();
  for (std::size_t i = static_cast<std::size_t>(std::max(0, first)); i < events.size(); ++i) {
    const auto& e = events[i];
    nodePoints_.append(QPointF(e.elapsed, e.nodesAfter));
    componentPoints_.append(QPointF(e.elapsed, e.componentsAfter));
    maxTime_ = std::max(maxTime_, e.elapsed);
    maxNodes_ = std::max(maxNodes_, e.nodesAfter);
    maxComponents_ = std::max(maxComponents_, e.componentsAfter);
  }
  if (nodePoints_.size() > before) {
    nodes_->replace(nodePoints_);
    components_->replace(componentPoints_);
    time_->setRange(0, maxTime_ * 1.05);
    count_->setRange(0, std::max(5, static_cast<int>(maxNodes_ * 1.1) + 1));
    compAxis_->setRange(0, std::max(5, maxComponents_ + 1));
  }
}

}  // namespace regrasp::gui
