#pragma once
// Colours the studio gives to roles (robot, obstacles, object, ghosts) and to roadmap components.
#include <Eigen/Core>

namespace regrasp::gui {

using Rgba = Eigen::Vector4f;

/// Display colours by role. A geometry keeps its own colour from the file unless it is the
/// loader's default grey, which says "no colour given".
struct Palette {
  Rgba robot{0.62f, 0.68f, 0.76f, 1.0f};      // steel blue-grey
  Rgba gripper{0.30f, 0.32f, 0.36f, 1.0f};    // dark fingers, so the grasp reads clearly
  Rgba obstacle{0.78f, 0.72f, 0.60f, 1.0f};   // sand
  Rgba support{0.55f, 0.57f, 0.55f, 1.0f};    // floor / support faces
  Rgba object{0.90f, 0.35f, 0.12f, 1.0f};     // vivid orange: the thing being manipulated
  Rgba ghostRobot{0.35f, 0.75f, 1.0f, 0.42f}; // previews: transparent cyan
  Rgba ghostObject{1.0f, 0.85f, 0.20f, 0.55f};
  Rgba goalGhost{0.30f, 0.95f, 0.45f, 0.28f};
  Rgba background{0.16f, 0.17f, 0.20f, 1.0f};
  Rgba grid{0.40f, 0.42f, 0.46f, 1.0f};
};

/// True for the loader's default colour (0.7 grey, opaque): the file named no colour.
bool isDefaultColor(const Eigen::Vector4d& rgba);

/// A distinct, saturated colour for roadmap component `key` (any integer). Neighbouring keys
/// get far-apart hues (golden-ratio hue steps), so components are told apart at a glance.
Rgba componentColor(int key);

/// `c` washed towards grey: how components outside the current selection are drawn.
Rgba dimmed(const Rgba& c);

}  // namespace regrasp::gui
