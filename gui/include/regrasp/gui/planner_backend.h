#pragma once
// What the studio's worker thread drives: the manipulation planner behind a small interface, so
// the thread machinery is testable with a scripted planner and the GUI never sees internals.
#include <functional>
#include <memory>

#include "regrasp/manip/planner.h"

namespace regrasp::gui {

/// A steppable, stoppable planner as the worker sees it (mirrors ManipulationPlanner).
class PlannerBackend {
public:
  virtual ~PlannerBackend() = default;
  virtual void setObserver(PlannerObserver* observer) = 0;
  virtual ExpansionEvent expand(const StopCondition& stop) = 0;
  virtual PlannerStatus buildGraph(const StopCondition& stop, bool untilSolvable) = 0;
  virtual PlanResult solve(const StopCondition& stop) = 0;
  virtual RoadmapSnapshot snapshot() const = 0;
  virtual PlannerStats stats() const = 0;
};

/// Creates a planner for a scene; called on the worker thread (construction may be slow).
using PlannerFactory = std::function<std::unique_ptr<PlannerBackend>(
    std::shared_ptr<const Scene> scene, const PlannerSettings& settings)>;

/// The real thing: regrasp::ManipulationPlanner (Siméon et al. 2004).
std::unique_ptr<PlannerBackend> makeManipulationPlanner(std::shared_ptr<const Scene> scene,
                                                        const PlannerSettings& settings);

}  // namespace regrasp::gui
