#include "regrasp/gui/planner_backend.h"

namespace regrasp::gui {

namespace {
class ManipulationBackend final : public PlannerBackend {
public:
  ManipulationBackend(std::shared_ptr<const Scene> scene, const PlannerSettings& settings)
      : planner_(std::move(scene), settings) {}
  void setObserver(PlannerObserver* observer) override { planner_.setObserver(observer); }
  ExpansionEvent expand(const StopCondition& stop) override { return planner_.expand(stop); }
  PlannerStatus buildGraph(const StopCondition& stop, bool untilSolvable) override {
    return planner_.buildGraph(stop, untilSolvable);
  }
  PlanResult solve(const StopCondition& stop) override { return planner_.solve(stop); }
  RoadmapSnapshot snapshot() const override { return planner_.snapshot(); }
  PlannerStats stats() const override { return planner_.stats(); }

private:
  ManipulationPlanner planner_;
};
}  // namespace

std::unique_ptr<PlannerBackend> makeManipulationPlanner(std::shared_ptr<const Scene> scene,
                                                        const PlannerSettings& settings) {
  return std::make_unique<ManipulationBackend>(std::move(scene), settings);
}

}  // namespace regrasp::gui
