#pragma once
// Scene geometry as OpenSceneGraph nodes: primitives, meshes, materials, ghosts, the floor grid.
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Node>
#include <osg/ref_ptr>

#include "regrasp/geometry.h"
#include "regrasp/gui/colors.h"

namespace regrasp::gui {

/// Pose (Eigen, column vectors) as an OSG matrix (row vectors): the same numbers transposed.
osg::Matrixd toOsg(const Pose& pose);
osg::Vec3 toOsg(const Vec3& v);
osg::Vec4 toOsg(const Rgba& c);

/// A lit material of the given colour; translucent colours also get blending.
void applyMaterial(osg::StateSet& state, const Rgba& color);

/// A geometry (shape at its origin) as a node, coloured `color`.
osg::ref_ptr<osg::Node> shapeNode(const Geometry& geometry, const Rgba& color);

/// Makes everything below `state`'s node a translucent preview of one colour: the material is
/// forced (OVERRIDE), blended, drawn after opaque geometry, without writing depth.
void makeGhost(osg::StateSet& state, const Rgba& color);

/// Square grid on the z = 0 plane, `extent` metres wide, one line every `spacing` metres.
osg::ref_ptr<osg::Node> gridNode(double extent, double spacing, const Rgba& color);

}  // namespace regrasp::gui
