#pragma once
// Planner parameters declared once; the scene's `planner:` section, the CLI flags and the
// studio's parameter panel are all generated from this table.
#include <optional>
#include <string>
#include <vector>

#include "regrasp/scene.h"

namespace regrasp {

/// One tunable planner parameter: name, kind, range, one-line meaning, and its field.
struct ParameterDecl {
  enum class Kind { Real, Integer, Switch };  // Switch: 0 (off) or 1 (on); also `true`/`false` in a scene or flag
  std::string name;      // scene key and CLI flag (--name), e.g. "alpha"
  Kind kind = Kind::Real;
  double min = 0.0, max = 0.0;
  std::string meaning;
  double (*get)(const PlannerSettings&);
  void (*set)(PlannerSettings&, double);
};

/// Every declared parameter, in display order.
const std::vector<ParameterDecl>& plannerParameters();
/// The declaration named `name`, or nullptr.
const ParameterDecl* findParameter(const std::string& name);
/// The value of a Switch written `text`: "true" or "1" is 1, "false" or "0" is 0, else nullopt.
std::optional<double> parseSwitch(const std::string& text);
/// Sets a parameter after checking kind and range; throws std::invalid_argument with a
/// message naming the parameter and its range.
void setParameter(PlannerSettings& settings, const ParameterDecl& decl, double value);

}  // namespace regrasp
