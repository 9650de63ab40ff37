# A warm-up beside the Cage: the bar already lies outside the cage; carry it over the long wall
# and lay it down on the far side. One grasp suffices; the planner must find which.
name: Wall
robot:
  urdf: ../../resources/robots/regrasp_arm.urdf
  base: {xyz: [0, 0, 0]}
  end_effector: tcp
  gripper_links: [left_finger, right_finger]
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
  placement: {domain: floor, params: [0.55, 0.45, 0.6]}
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
  # Its queries use few of the static roadmap's edges: checked when first needed (docs/architecture.md,
  # "Lazy static roadmap"): seeds 1-10, median 4,906 checks against 25,486.
  static_roadmap_lazy: true
