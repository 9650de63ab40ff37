#pragma once
// The planner parameter editor, generated from the parameter declarations (regrasp/parameters.h).
#include <QWidget>
#include <functional>
#include <vector>

#include "regrasp/parameters.h"

class QFormLayout;
class QLabel;

namespace regrasp::gui {

/// One editor per declared parameter, in declaration order: a spin box within the declared
/// range (integers get an integer box), with the meaning as tool tip; α also gets a slider.
/// Edits are range-checked through setParameter() before they reach the settings.
class ParameterPanel : public QWidget {
  Q_OBJECT
public:
  explicit ParameterPanel(QWidget* parent = nullptr);
  /// Shows `settings` in the editors (no settingsChanged()).
  void setSettings(const PlannerSettings& settings);
  const PlannerSettings& settings() const { return settings_; }
  /// Marks whether the shown values differ from what the running planner uses.
  void setPendingReset(bool pending);

signals:
  void settingsChanged(const regrasp::PlannerSettings& settings);

private:
  struct Editor {
    const ParameterDecl* decl;
    std::function<void(double)> show;  // puts a value in the editor's widgets
  };
  void edited(const ParameterDecl& decl, double value);
  PlannerSettings settings_;
  std::vector<Editor> editors_;
  QLabel* pending_ = nullptr;
  bool updating_ = false;
};

}  // namespace regrasp::gui

Q_DECLARE_METATYPE(regrasp::PlannerSettings)
