#include "regrasp/gui/colors.h"

#include <cmath>

namespace regrasp::gui {

bool isDefaultColor(const Eigen::Vector4d& rgba) {
  return (rgba - Eigen::Vector4d(0.7, 0.7, 0.7, 1.0)).cwiseAbs().maxCoeff() < 1e-9;
}

namespace {
Rgba hsv(float h, float s, float v) {
  const float i = std::floor(h * 6.0f);
  const float f = h * 6.0f - i;
  const float p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  switch (static_cast<int>(i) % 6) {
    case 0: return {v, t, p, 1};
    case 1: return {q, v, p, 1};
    case 2: return {p, v, t, 1};
    case 3: return {p, q, v, 1};
    case 4: return {t, p, v, 1};
    default: return {v, p, q, 1};
  }
}
}  // namespace

Rgba componentColor(int key) {
  // Start at gold: apart from the orange-red object, the green goal ghost and the cyan preview.
  const double golden = 0.618033988749895;
  double h = std::fmod(0.12 + golden * static_cast<double>(key < 0 ? -key : key), 1.0);
  // Alternate brightness a little as well so close hues still separate.
  const float v = (key % 2 == 0) ? 0.98f : 0.82f;
  return hsv(static_cast<float>(h), 0.80f, v);
}

Rgba dimmed(const Rgba& c) {
  const float grey = 0.45f;
  return {0.25f * c[0] + 0.75f * grey, 0.25f * c[1] + 0.75f * grey, 0.25f * c[2] + 0.75f * grey,
          c[3]};
}

}  // namespace regrasp::gui
