#include "regrasp/gui/parameter_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QSpinBox>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace regrasp::gui {

namespace {
constexpr int kSliderSteps = 1000;
bool fitsInt(const ParameterDecl& d) { return d.min >= INT_MIN && d.max <= INT_MAX; }
}  // namespace

ParameterPanel::ParameterPanel(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<regrasp::PlannerSettings>();
  auto* form = new QFormLayout(this);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  for (const ParameterDecl& decl : plannerParameters()) {
    auto* label = new QLabel(QString::fromStdString(decl.name), this);
    const QString meaning = QString::fromStdString(decl.meaning);
    const QString tip = decl.kind == ParameterDecl::Kind::Switch
                            ? QStringLiteral("%1\non or off").arg(meaning)
                            : QStringLiteral("%1\nrange [%2, %3]").arg(meaning).arg(decl.min).arg(decl.max);
    label->setToolTip(tip);
    Editor editor{&decl, {}};
    if (decl.kind == ParameterDecl::Kind::Switch) {
      auto* box = new QCheckBox(this);
      box->setObjectName(QStringLiteral("param_%1").arg(QString::fromStdString(decl.name)));
      box->setToolTip(tip);
      connect(box, &QCheckBox::toggled, this, [this, &decl](bool on) { edited(decl, on ? 1.0 : 0.0); });
      editor.show = [box](double v) { box->setChecked(v != 0.0); };
      form->addRow(label, box);
    } else if (decl.kind == ParameterDecl::Kind::Integer && fitsInt(decl)) {
      auto* box = new QSpinBox(this);
      box->setObjectName(QStringLiteral("param_%1").arg(QString::fromStdString(decl.name)));
      box->setRange(static_cast<int>(decl.min), static_cast<int>(decl.max));
      box->setToolTip(tip);
      box->setKeyboardTracking(false);
      connect(box, qOverload<int>(&QSpinBox::valueChanged), this,
              [this, &decl](int v) { edited(decl, v); });
      editor.show = [box](double v) { box->setValue(static_cast<int>(std::lround(v))); };
      form->addRow(label, box);
    } else {
      auto* box = new QDoubleSpinBox(this);
      box->setObjectName(QStringLiteral("param_%1").arg(QString::fromStdString(decl.name)));
      const bool integer = decl.kind == ParameterDecl::Kind::Integer;
      box->setDecimals(integer ? 0 : 4);
      box->setRange(decl.min, decl.max);
      box->setSingleStep(integer ? 1.0 : std::max(1e-4, (decl.max - decl.min) / 200.0));
      box->setToolTip(tip);
      box->setKeyboardTracking(false);
      connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
              [this, &decl](double v) { edited(decl, v); });
      editor.show = [box](double v) { box->setValue(v); };
      if (decl.name == "alpha") {
        // α, the paper's main knob (Prob(Type1) = α(1 - cov)): slider and spin box together.
        auto* row = new QWidget(this);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        auto* slider = new QSlider(Qt::Horizontal, row);
        slider->setObjectName(QStringLiteral("param_alpha_slider"));
        slider->setRange(0, kSliderSteps);
        slider->setToolTip(tip);
        box->setSingleStep(0.05);
        box->setDecimals(3);
        const double lo = decl.min, hi = decl.max;
        connect(slider, &QSlider::valueChanged, box,
                [box, lo, hi](int s) { box->setValue(lo + (hi - lo) * s / kSliderSteps); });
        connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), slider, [slider, lo, hi](double v) {
          const QSignalBlocker block(slider);
          slider->setValue(static_cast<int>(std::lround((v - lo) / (hi - lo) * kSliderSteps)));
        });
        h->addWidget(slider, 1);
        h->addWidget(box);
        editor.show = [box, slider, lo, hi](double v) {
          box->setValue(v);
          const QSignalBlocker block(slider);
          slider->setValue(static_cast<int>(std::lround((v - lo) / (hi - lo) * kSliderSteps)));
        };
        form->addRow(label, row);
      } else {
        form->addRow(label, box);
      }
    }
    editors_.push_back(std::move(editor));
  }
  pending_ = new QLabel(tr("Changed: press Reset to rebuild the planner with these values."), this);
  pending_->setObjectName(QStringLiteral("pendingReset"));
  pending_->setWordWrap(true);
  pending_->setStyleSheet(QStringLiteral("color: #d08a20;"));
  pending_->hide();
  form->addRow(pending_);
  setSettings(PlannerSettings{});
}

void ParameterPanel::setSettings(const PlannerSettings& settings) {
  settings_ = settings;
  updating_ = true;
  for (const Editor& e : editors_) e.show(e.decl->get(settings_));
  updating_ = false;
}

void ParameterPanel::setPendingReset(bool pending) { pending_->setVisible(pending); }

void ParameterPanel::edited(const ParameterDecl& decl, double value) {
  if (updating_) return;
  try {
    setParameter(settings_, decl, value);
  } catch (const std::invalid_argument&) {
    // The editor's range is the declared range, so this only happens on rounding at a bound:
    // show the stored value again.
    updating_ = true;
    for (const Editor& e : editors_)
      if (e.decl == &decl) e.show(decl.get(settings_));
    updating_ = false;
    return;
  }
  emit settingsChanged(settings_);
}

}  // namespace regrasp::gui
