#include "regrasp/gui/event_log.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QSlider>
#include <QSortFilterProxyModel>
#include <QStringList>
#include <QTableView>
#include <QVBoxLayout>
#include <algorithm>

namespace regrasp::gui {

QString outcomeText(ExpansionEvent::Outcome o) {
  switch (o) {
    case ExpansionEvent::Outcome::NoSample: return QObject::tr("no sample");
    case ExpansionEvent::Outcome::Guard: return QObject::tr("guard");
    case ExpansionEvent::Outcome::Connector: return QObject::tr("connector");
    case ExpansionEvent::Outcome::Rejected: return QObject::tr("rejected");
  }
  return {};
}

QString adjacencyText(Adjacency a) { return a == Adjacency::Type1 ? QStringLiteral("Type1") : QStringLiteral("Type2"); }

EventLogModel::EventLogModel(const std::vector<ExpansionEvent>& events, QObject* parent)
    : QAbstractTableModel(parent), events_(events) {}

int EventLogModel::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : shown_; }
int EventLogModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant EventLogModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= shown_) return {};
  const ExpansionEvent& e = events_[static_cast<std::size_t>(index.row())];
  if (role == Qt::DisplayRole) {
    switch (index.column()) {
      case Step: return e.iteration;
      case Adjacency: return adjacencyText(e.adjacency);
      case Outcome: return outcomeText(e.outcome);
      case Node: return e.node >= 0 ? QVariant(e.node) : QVariant(QStringLiteral("–"));
      case Linked: return e.linkedComponents;
      case Merged: {
        QStringList ids;
        for (int c : e.mergedComponents) ids << QString::number(c);
        return ids.join(QStringLiteral(" + "));
      }
      case Nodes: return e.nodesAfter;
      case Components: return e.componentsAfter;
      case Time: return QString::number(e.elapsed, 'f', 3);
      default: return {};
    }
  }
  if (role == Qt::ForegroundRole && index.column() == Outcome) {
    switch (e.outcome) {
      case ExpansionEvent::Outcome::Guard: return QColor(60, 170, 80);
      case ExpansionEvent::Outcome::Connector: return QColor(40, 120, 220);
      default: return QColor(140, 140, 140);
    }
  }
  if (role == Qt::UserRole) return static_cast<int>(e.outcome);
  if (role == Qt::TextAlignmentRole && index.column() != Merged && index.column() != Outcome &&
      index.column() != Adjacency)
    return int(Qt::AlignRight | Qt::AlignVCenter);
  return {};
}

QVariant EventLogModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* names[] = {"Step", "Adjacency", "Outcome", "Node", "Linked", "Merged",
                                "Nodes", "Comp.", "Time (s)"};
  return section >= 0 && section < ColumnCount ? tr(names[section]) : QVariant();
}

void EventLogModel::refresh() {
  const int size = static_cast<int>(events_.size());
  if (size < shown_) {
    beginResetModel();
    shown_ = size;
    endResetModel();
  } else if (size > shown_) {
    beginInsertRows({}, shown_, size - 1);
    shown_ = size;
    endInsertRows();
  }
}

namespace {
/// Keeps only the steps that added a node (guards and connectors) when enabled.
class AddedOnlyFilter : public QSortFilterProxyModel {
public:
  using QSortFilterProxyModel::QSortFilterProxyModel;
  void setEnabled(bool on) {
    enabled_ = on;
    invalidateFilter();
  }

protected:
  bool filterAcceptsRow(int row, const QModelIndex& parent) const override {
    if (!enabled_) return true;
    const int o = sourceModel()->index(row, 0, parent).data(Qt::UserRole).toInt();
    return o == static_cast<int>(ExpansionEvent::Outcome::Guard) ||
           o == static_cast<int>(ExpansionEvent::Outcome::Connector);
  }

private:
  bool enabled_ = false;
};
}  // namespace

EventLog::EventLog(const std::vector<ExpansionEvent>& events, QWidget* parent)
    : QWidget(parent), events_(events) {
  model_ = new EventLogModel(events, this);
  auto* filter = new AddedOnlyFilter(this);
  proxy_ = filter;
  proxy_->setSourceModel(model_);
  table_ = new QTableView(this);
  table_->setObjectName(QStringLiteral("eventTable"));
  table_->setModel(proxy_);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(20);
  // Columns as wide as their widest likely content (measuring every row would not scale to
  // long runs); the merged-components list takes the rest.
  const QFontMetrics fm(table_->font());
  const char* widest[] = {"99999", "Type2", "connector", "9999", "99", "", "9999", "999", "9999.999"};
  for (int c = 0; c < EventLogModel::ColumnCount; ++c) {
    const QString header = model_->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
    table_->setColumnWidth(c, std::max(fm.horizontalAdvance(header), fm.horizontalAdvance(QLatin1String(widest[c]))) + 24);
  }
  table_->horizontalHeader()->setSectionResizeMode(EventLogModel::Merged, QHeaderView::Stretch);
  table_->setAlternatingRowColors(true);
  addedOnly_ = new QCheckBox(tr("Only steps that added a node"), this);
  follow_ = new QCheckBox(tr("Follow"), this);
  follow_->setToolTip(tr("Scroll to the newest step as the planner runs"));
  follow_->setChecked(true);
  timeline_ = new QSlider(Qt::Horizontal, this);
  timeline_->setObjectName(QStringLiteral("timeline"));
  timeline_->setToolTip(tr("Replay the roadmap as it was after any step (right end: live)"));
  timeline_->setRange(0, 0);
  timelineLabel_ = new QLabel(this);
  timelineLabel_->setMinimumWidth(110);

  auto* top = new QHBoxLayout;
  top->addWidget(addedOnly_);
  top->addStretch(1);
  top->addWidget(follow_);
  auto* bottom = new QHBoxLayout;
  bottom->addWidget(new QLabel(tr("Timeline"), this));
  bottom->addWidget(timeline_, 1);
  bottom->addWidget(timelineLabel_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(top);
  layout->addWidget(table_, 1);
  layout->addLayout(bottom);

  connect(addedOnly_, &QCheckBox::toggled, this, [filter](bool on) { filter->setEnabled(on); });
  connect(table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& current) {
            emit eventSelected(current.isValid() ? proxy_->mapToSource(current).row() : -1);
          });
  connect(timeline_, &QSlider::valueChanged, this, [this](int v) {
    updateTimelineLabel();
    emit timelineChanged(v, v >= timeline_->maximum());
  });
  updateTimelineLabel();
}

void EventLog::refresh() {
  const bool wasLive = live();
  model_->refresh();
  const int last = events_.empty() ? 0 : events_.back().iteration;
  {
    const QSignalBlocker block(timeline_);
    timeline_->setRange(0, last);
    if (wasLive) timeline_->setValue(last);
  }
  updateTimelineLabel();
  if (follow_->isChecked() && !events_.empty()) table_->scrollToBottom();
}

void EventLog::selectEvent(int index) {
  if (index < 0) {
    table_->clearSelection();
    table_->setCurrentIndex({});
    return;
  }
  const QModelIndex src = model_->index(index, 0);
  const QModelIndex row = proxy_->mapFromSource(src);
  if (row.isValid()) {
    table_->setCurrentIndex(row);
    table_->scrollTo(row);
  }
}

int EventLog::selectedEvent() const {
  const QModelIndex current = table_->currentIndex();
  return current.isValid() ? proxy_->mapToSource(current).row() : -1;
}

void EventLog::setTimeline(int iteration) { timeline_->setValue(iteration); }
int EventLog::timeline() const { return timeline_->value(); }
bool EventLog::live() const { return timeline_->value() >= timeline_->maximum(); }

void EventLog::updateTimelineLabel() {
  timelineLabel_->setText(live() ? tr("live (step %1)").arg(timeline_->maximum())
                                 : tr("after step %1").arg(timeline_->value()));
}

}  // namespace regrasp::gui
