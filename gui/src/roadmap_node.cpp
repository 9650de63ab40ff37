#include "regrasp/gui/roadmap_node.h"

#include <osg/BlendColor>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/LineStipple>
#include <osg/LineWidth>
#include <osg/Material>

#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include "regrasp/gui/colors.h"
#include "regrasp/gui/osg_shapes.h"
#include "regrasp/gui/roadmap_history.h"

namespace regrasp::gui {

namespace {

/// Unit icosphere (one subdivision): round enough at node size, 80 triangles.
struct Icosphere {
  std::vector<osg::Vec3> vertices;
  std::vector<std::array<unsigned, 3>> triangles;
  Icosphere() {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& v : vertices) v.normalize();
    std::vector<std::array<unsigned, 3>> f = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    std::map<std::pair<unsigned, unsigned>, unsigned> mid;
    auto midpoint = [&](unsigned a, unsigned b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      osg::Vec3 m = (vertices[a] + vertices[b]) * 0.5f;
      m.normalize();
      vertices.push_back(m);
      return mid[key] = static_cast<unsigned>(vertices.size() - 1);
    };
    for (const auto& tri : f) {
      const unsigned a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                     c = midpoint(tri[2], tri[0]);
      triangles.push_back({tri[0], a, c});
      triangles.push_back({tri[1], b, a});
      triangles.push_back({tri[2], c, b});
      triangles.push_back({a, b, c});
    }
  }
};

const Icosphere& icosphere() {
  static const Icosphere sphere;  // immutable geometry table, built once
  return sphere;
}

osg::ref_ptr<osg::Geometry> newGeometry(osg::Group& parent, bool lit) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setDataVariance(osg::Object::DYNAMIC);
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  osg::StateSet* ss = geode->getOrCreateStateSet();
  if (lit) {
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);  // per-vertex component colours
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1.0f));
    m->setShininess(osg::Material::FRONT_AND_BACK, 60.0f);
    ss->setAttributeAndModes(m);
  } else {
    ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  }
  parent.addChild(geode);
  return g;
}

void clearGeometry(osg::Geometry& g) {
  g.setVertexArray(new osg::Vec3Array);
  g.setNormalArray(new osg::Vec3Array, osg::Array::BIND_PER_VERTEX);
  g.setColorArray(new osg::Vec4Array, osg::Array::BIND_PER_VERTEX);
  g.removePrimitiveSet(0, g.getNumPrimitiveSets());
}

void addMarker(osg::Geometry& g, const osg::Vec3& centre, float radius, const osg::Vec4& color,
               osg::DrawElementsUInt& tris) {
  auto* v = static_cast<osg::Vec3Array*>(g.getVertexArray());
  auto* n = static_cast<osg::Vec3Array*>(g.getNormalArray());
  auto* c = static_cast<osg::Vec4Array*>(g.getColorArray());
  const unsigned base = static_cast<unsigned>(v->size());
  for (const auto& p : icosphere().vertices) {
    v->push_back(centre + p * radius);
    n->push_back(p);
    c->push_back(color);
  }
  for (const auto& t : icosphere().triangles)
    for (unsigned i : t) tris.push_back(base + i);
}

void addPolyline(osg::Geometry& g, const std::vector<Vec3>& points, const osg::Vec4& color) {
  if (points.size() < 2) return;
  auto* v = static_cast<osg::Vec3Array*>(g.getVertexArray());
  auto* c = static_cast<osg::Vec4Array*>(g.getColorArray());
  const int first = static_cast<int>(v->size());
  for (const auto& p : points) {
    v->push_back(toOsg(p));
    c->push_back(color);
  }
  g.addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, first, static_cast<int>(points.size())));
}

void dirty(osg::Geometry& g) {
  g.getVertexArray()->dirty();
  if (g.getNormalArray()) g.getNormalArray()->dirty();
  g.getColorArray()->dirty();
  g.dirtyBound();
}

}  // namespace

RoadmapNode::RoadmapNode() : root_(new osg::Group) {
  root_->setName("roadmap");
  osg::ref_ptr<osg::Group> solid = new osg::Group;
  root_->addChild(solid);
  objectNodes_ = newGeometry(*solid, true);
  toolNodes_ = newGeometry(*solid, true);
  type1_ = newGeometry(*solid, false);
  type2_ = newGeometry(*solid, false);
  // X-ray pass: the same drawing again, faint and ignoring depth, after everything else, so
  // nodes inside the cage or behind a wall still show through it.
  osg::ref_ptr<osg::Group> xray = new osg::Group;
  xray->setName("roadmap x-ray");
  for (unsigned i = 0; i < solid->getNumChildren(); ++i) xray->addChild(solid->getChild(i));
  osg::StateSet* ss = xray->getOrCreateStateSet();
  const auto forced = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE;
  ss->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false), forced);
  ss->setAttributeAndModes(new osg::BlendColor(osg::Vec4(1, 1, 1, 0.3f)), forced);
  ss->setAttributeAndModes(new osg::BlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA, GL_ZERO, GL_ONE), forced);
  ss->setRenderBinDetails(30, "RenderBin", osg::StateSet::OVERRIDE_RENDERBIN_DETAILS);
  root_->addChild(xray);
  type1_->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.5f));
  osg::StateSet* dashed = type2_->getOrCreateStateSet();
  dashed->setAttributeAndModes(new osg::LineWidth(2.0f));
  dashed->setAttributeAndModes(new osg::LineStipple(3, 0x0F0F));
  verticesPerMarker_ = static_cast<int>(icosphere().vertices.size());
  for (auto* g : {objectNodes_.get(), toolNodes_.get(), type1_.get(), type2_.get()}) clearGeometry(*g);
}

void RoadmapNode::update(const RoadmapSnapshot& snapshot, const RoadmapStyle& style,
                         const std::unordered_set<int>& highlight) {
  for (auto* g : {objectNodes_.get(), toolNodes_.get(), type1_.get(), type2_.get()}) clearGeometry(*g);
  const auto keys = componentKeys(snapshot);
  auto colorOf = [&](int node) {
    auto it = keys.find(node);
    const int key = it == keys.end() ? node : it->second;
    Rgba c = componentColor(key);
    if (!highlight.empty() && !highlight.count(key)) c = dimmed(c);
    return toOsg(c);
  };

  osg::ref_ptr<osg::DrawElementsUInt> objectTris = new osg::DrawElementsUInt(GL_TRIANGLES);
  osg::ref_ptr<osg::DrawElementsUInt> toolTris = new osg::DrawElementsUInt(GL_TRIANGLES);
  std::unordered_map<int, const RoadmapSnapshot::Node*> byId;
  for (const auto& n : snapshot.nodes) {
    byId[n.id] = &n;
    const osg::Vec4 c = colorOf(n.id);
    const float r = style.nodeRadius * (highlight.count(keys.at(n.id)) ? 1.3f : 1.0f);
    if (style.objectPoints) addMarker(*objectNodes_, toOsg(n.objectPosition), r, c, *objectTris);
    if (style.toolPoints) {
      const osg::Vec4 light(0.5f + 0.5f * c.r(), 0.5f + 0.5f * c.g(), 0.5f + 0.5f * c.b(), 1.0f);
      addMarker(*toolNodes_, toOsg(n.toolPosition), r * 0.6f, light, *toolTris);
    }
  }
  if (!objectTris->empty()) objectNodes_->addPrimitiveSet(objectTris);
  if (!toolTris->empty()) toolNodes_->addPrimitiveSet(toolTris);

  if (style.edges) {
    for (const auto& e : snapshot.edges) {
      auto a = byId.find(e.a), b = byId.find(e.b);
      if (a == byId.end() || b == byId.end()) continue;
      osg::Geometry& g = e.type == EdgeType::Type1 ? *type1_ : *type2_;
      const osg::Vec4 c = colorOf(e.a);
      if (style.objectPoints) {
        if (e.objectTrace.size() >= 2)
          addPolyline(g, e.objectTrace, c);
        else
          addPolyline(g, {a->second->objectPosition, b->second->objectPosition}, c);
      }
      if (style.toolPoints) {
        const osg::Vec4 light(0.5f + 0.5f * c.r(), 0.5f + 0.5f * c.g(), 0.5f + 0.5f * c.b(), 1.0f);
        if (e.toolTrace.size() >= 2)
          addPolyline(g, e.toolTrace, light);
        else
          addPolyline(g, {a->second->toolPosition, b->second->toolPosition}, light);
      }
    }
  }
  for (auto* g : {objectNodes_.get(), toolNodes_.get(), type1_.get(), type2_.get()}) dirty(*g);
}

int RoadmapNode::drawnNodes() const {
  const auto* v = static_cast<const osg::Vec3Array*>(objectNodes_->getVertexArray());
  return verticesPerMarker_ > 0 ? static_cast<int>(v->size()) / verticesPerMarker_ : 0;
}

int RoadmapNode::drawnEdges(bool type2) const {
  return static_cast<int>((type2 ? type2_ : type1_)->getNumPrimitiveSets());
}

}  // namespace regrasp::gui
