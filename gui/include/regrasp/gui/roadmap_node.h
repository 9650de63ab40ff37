#pragma once
// The manipulation graph drawn in the 3D view (paper Figure 4 conventions).
#include <osg/Geometry>
#include <osg/Group>
#include <unordered_set>

#include "regrasp/manip/planner.h"

namespace regrasp::gui {

/// What the roadmap drawing shows.
struct RoadmapStyle {
  bool objectPoints = true;  // nodes and edge traces at the object's origin
  bool toolPoints = false;   // ... and / or at the end-effector's
  bool edges = true;
  float nodeRadius = 0.02f;  // m
};

/// Nodes as small spheres and edges as the traced path of the object (or tool) origin; one
/// colour per connected component (keyed by its smallest node id); Type1 edges (CG∩CP paths)
/// plain, Type2 edges (transit/transfer compositions) dashed, as in the paper's Figure 4.
/// Components outside a non-empty highlight set are washed out.
class RoadmapNode {
public:
  RoadmapNode();
  osg::Group* root() const { return root_.get(); }
  /// Rebuilds the drawing. `highlight`: component keys to emphasise (empty = all normal).
  void update(const RoadmapSnapshot& snapshot, const RoadmapStyle& style,
              const std::unordered_set<int>& highlight = {});
  /// Nodes drawn at the object's position (counted from the geometry itself).
  int drawnNodes() const;
  /// Edge polylines drawn (one per edge and per traced point: object and / or tool).
  int drawnEdges(bool type2) const;

private:
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Geometry> objectNodes_, toolNodes_, type1_, type2_;
  int verticesPerMarker_ = 0;
};

}  // namespace regrasp::gui
