#include "regrasp/gui/osg_shapes.h"

#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>
#include <osg/ShapeDrawable>
#include <osgUtil/SmoothingVisitor>

#include <cmath>

namespace regrasp::gui {

osg::Matrixd toOsg(const Pose& pose) {
  // Eigen stores column-major; OSG reads row-major with row vectors: the same 16 numbers.
  return osg::Matrixd(pose.matrix().data());
}

osg::Vec3 toOsg(const Vec3& v) {
  return osg::Vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

osg::Vec4 toOsg(const Rgba& c) { return osg::Vec4(c[0], c[1], c[2], c[3]); }

namespace {
/// Colour blends as usual, but the framebuffer's alpha stays 1: Qt composites the GL widget with
/// its alpha, and a translucent pixel would otherwise show through to the window (wrong colours in
/// grabs of the whole window).
osg::ref_ptr<osg::BlendFunc> blendKeepingAlpha() {
  return new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}
}  // namespace

void applyMaterial(osg::StateSet& state, const Rgba& color) {
  osg::ref_ptr<osg::Material> m = new osg::Material;
  const osg::Vec4 c = toOsg(color);
  m->setDiffuse(osg::Material::FRONT_AND_BACK, c);
  m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(c.r() * 0.45f, c.g() * 0.45f, c.b() * 0.45f, c.a()));
  m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.25f, 0.25f, 0.25f, c.a()));
  m->setShininess(osg::Material::FRONT_AND_BACK, 40.0f);
  state.setAttributeAndModes(m, osg::StateAttribute::ON);
  if (color[3] < 0.999f) {
    state.setAttributeAndModes(blendKeepingAlpha());
    state.setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  }
}

namespace {

osg::ref_ptr<osg::Drawable> meshDrawable(const Mesh& mesh) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  v->reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v->push_back(osg::Vec3(p.x(), p.y(), p.z()));
  osg::ref_ptr<osg::DrawElementsUInt> tris = new osg::DrawElementsUInt(GL_TRIANGLES);
  tris->reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int i : t) tris->push_back(static_cast<unsigned>(i));
  g->setVertexArray(v);
  g->addPrimitiveSet(tris);
  // Smooth within 30 degrees, keep sharp CAD edges sharp.
  osgUtil::SmoothingVisitor::smooth(*g, osg::PI / 6.0);
  return g;
}

osg::ref_ptr<osg::Drawable> primitiveDrawable(const Shape& s) {
  osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
  hints->setDetailRatio(2.0f);
  osg::ref_ptr<osg::Shape> shape;
  switch (s.type) {
    case Shape::Type::Box:
      shape = new osg::Box(osg::Vec3(), s.size.x(), s.size.y(), s.size.z());
      break;
    case Shape::Type::Cylinder:
      shape = new osg::Cylinder(osg::Vec3(), s.radius, s.length);  // along z, centred: as URDF
      break;
    case Shape::Type::Sphere:
      shape = new osg::Sphere(osg::Vec3(), s.radius);
      break;
    case Shape::Type::Mesh:
      break;
  }
  if (!shape) shape = new osg::Sphere(osg::Vec3(), 0.02f);
  return new osg::ShapeDrawable(shape, hints);
}

}  // namespace

osg::ref_ptr<osg::Node> shapeNode(const Geometry& geometry, const Rgba& color) {
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  const Shape& s = geometry.shape;
  if (s.type == Shape::Type::Mesh && s.mesh && !s.mesh->triangles.empty())
    geode->addDrawable(meshDrawable(*s.mesh));
  else
    geode->addDrawable(primitiveDrawable(s));
  applyMaterial(*geode->getOrCreateStateSet(), color);
  osg::ref_ptr<osg::MatrixTransform> xf = new osg::MatrixTransform(toOsg(geometry.origin));
  xf->addChild(geode);
  return xf;
}

void makeGhost(osg::StateSet& state, const Rgba& color) {
  osg::ref_ptr<osg::Material> m = new osg::Material;
  const osg::Vec4 c = toOsg(color);
  m->setDiffuse(osg::Material::FRONT_AND_BACK, c);
  m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(c.r() * 0.6f, c.g() * 0.6f, c.b() * 0.6f, c.a()));
  m->setEmission(osg::Material::FRONT_AND_BACK, osg::Vec4(c.r() * 0.15f, c.g() * 0.15f, c.b() * 0.15f, c.a()));
  m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.3f, 0.3f, 0.3f, c.a()));
  // PROTECTED too: a ghost nested in another ghost (the previewed object) keeps its own tint.
  const auto forced =
      osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;
  state.setAttributeAndModes(m, forced);
  state.setAttributeAndModes(blendKeepingAlpha(), forced);
  state.setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false), forced);
  state.setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  state.setRenderBinDetails(20, "DepthSortedBin", osg::StateSet::OVERRIDE_RENDERBIN_DETAILS);
}

osg::ref_ptr<osg::Node> gridNode(double extent, double spacing, const Rgba& color) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  const int n = std::max(1, static_cast<int>(std::round(extent / spacing / 2.0)));
  const float h = static_cast<float>(n * spacing);
  for (int i = -n; i <= n; ++i) {
    const float x = static_cast<float>(i * spacing);
    v->push_back({x, -h, 0.f});
    v->push_back({x, h, 0.f});
    v->push_back({-h, x, 0.f});
    v->push_back({h, x, 0.f});
  }
  g->setVertexArray(v);
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  c->push_back(toOsg(color));
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, static_cast<int>(v->size())));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  osg::StateSet* ss = geode->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  ss->setAttributeAndModes(new osg::LineWidth(1.0f));
  return geode;
}

}  // namespace regrasp::gui
