# The Cage problem of Siméon et al. 2004, Figure 1: take the bar out of the cage, through
# several re-grasps in the passage of its roof, and lay it on the far side of the long wall.
name: Cage
robot:
  urdf: ../../resources/robots/regrasp_arm.urdf
  base: {xyz: [0, 0, 0]}
  end_effector: tcp
  gripper_links: [left_finger, right_finger]
  # The upper arm's shoulder housing turns about its own axis 4 mm above the base, and the rest
  # of the upper arm stays above the shoulder with these limits: the pair never collides, but its
  # boxes and capsules always overlap (one FCL call per check) and its 4 mm gap would cap every
  # certificate (docs/architecture.md).
  disable_collisions: [[base_link, upper_arm_link]]
  # Elbow and wrist on one side: one IK branch for grasps from above, so CG∩CP is not cut
  # into one sheet per branch.
  joint_limits:
    shoulder_lift_joint: [-pi, 0]
    elbow_joint: [-pi, 0]
    wrist_2_joint: [0.1, 3.04]

obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.0105]}
    shape: {type: box, size: [2.0, 2.0, 0.02], color: [0.80, 0.80, 0.78]}
  # The cage: two low side walls, a closed back end, and a roof with a passage in its middle.
  # Its +y end is open, but the roof hides the bar's ends from the gripper.
  - name: cage
    shapes:
      - {type: box, size: [0.02, 0.50, 0.065], pose: {xyz: [0.39, -0.01, 0.0325]}, color: [0.75, 0.45, 0.20]}
      - {type: box, size: [0.02, 0.50, 0.065], pose: {xyz: [0.51, -0.01, 0.0325]}, color: [0.75, 0.45, 0.20]}
      - {type: box, size: [0.14, 0.02, 0.095], pose: {xyz: [0.45, -0.25, 0.0475]}, color: [0.75, 0.45, 0.20]}
      - {type: box, size: [0.18, 0.20, 0.02], pose: {xyz: [0.45, -0.16, 0.085]}, color: [0.85, 0.55, 0.25, 0.9]}
      - {type: box, size: [0.18, 0.18, 0.02], pose: {xyz: [0.45, 0.15, 0.085]}, color: [0.85, 0.55, 0.25, 0.9]}
  # The long static obstacle separating the two halves of the workspace.
  - name: long_wall
    pose: {xyz: [0, -0.42, 0.06]}
    shape: {type: box, size: [1.8, 0.04, 0.12], color: [0.55, 0.60, 0.65]}

object:
  name: bar
  shape: {type: box, size: [0.40, 0.04, 0.04], color: [0.90, 0.20, 0.15]}

grasps:
  # The jaws close across the bar's width; the grasp slides along the bar (one parameter).
  - name: along_bar
    joints:
      - {name: s, type: translation, axis: [1, 0, 0], range: [-0.18, 0.18]}
    frame: {rpy: [0, pi, 0]}

placements:
  # The floor is the one placement domain: the bar lies flat, anywhere, at any heading.
  - name: floor
    support: floor
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.6, 1.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.02]}

start:
  robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]
  placement: {domain: floor, params: [0.45, -0.02, 1.5708]}
goal:
  robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]
  placement: {domain: floor, params: [0.0, -0.62, 0.0]}

planner:
  alpha: 0.9
  ntry: 40
  seed: 1
  step_size: 0.01
  time_limit: 60
  ik_branches: 2
  ik_restarts: 20
  local_sampling: 0.5
  extension: 0.5
  # Most Type2 tests between components fail; each failure may spend this many checks.
  query_checks: 5000
  # A query end whose RRT-Connect tree never left its root in three failed queries, and never
  # solved one, is not tried again but by the route's re-planning (docs/architecture.md, "Trapped ends").
  trapped_end_failures: 3
  # Its queries settle a few dozen of the static roadmap's ~1,800 edges at most (seed 1: 7), so
  # they are checked when first needed, not all at build time (docs/architecture.md, "Lazy static
  # roadmap"): seeds 1-100, median 41,102 checks against 51,680.5.
  static_roadmap_lazy: true
