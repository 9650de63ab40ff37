# MulGP, Siméon et al. 2004, Figure 12 (left) and Figure 13: the arm of the Cage re-orients a
# U-shaped part that starts trapped in a clamping device at the left of the workplane, and lays
# it on its side at the right. Eight grasp classes (one continuous grasp along each of the eight
# thin faces of the U) and three placement classes (one per large face on the table).
name: MulGP
robot:
  urdf: ../../resources/robots/regrasp_arm.urdf
  base: {xyz: [0, 0, 0]}
  end_effector: tcp
  gripper_links: [left_finger, right_finger]
  # Elbow up, as in the Cage, but the wrist free: the grasps on the end faces approach
  # horizontally, which the Cage's wrist range (for grasps from above) does not reach.
  joint_limits:
    shoulder_lift_joint: [-pi, 0]
    elbow_joint: [-pi, 0]

obstacles:
  - name: table
    pose: {xyz: [0, 0, -0.0105]}
    shape: {type: box, size: [2.0, 2.0, 0.02], color: [0.80, 0.80, 0.78]}
  # The clamping device: two jaws beside the part, a back stop behind it and a bridge over it.
  # Its only open side faces -y (towards the middle of the workplane): the part must be slid
  # out that way before it can be lifted.
  - name: clamp
    shapes:
      - {type: box, size: [0.04, 0.16, 0.17], pose: {xyz: [0.60, 0.39, 0.085]}, color: [0.45, 0.47, 0.52]}
      - {type: box, size: [0.04, 0.16, 0.17], pose: {xyz: [0.30, 0.39, 0.085]}, color: [0.45, 0.47, 0.52]}
      - {type: box, size: [0.34, 0.04, 0.17], pose: {xyz: [0.45, 0.49, 0.085]}, color: [0.45, 0.47, 0.52]}
      - {type: box, size: [0.34, 0.04, 0.03], pose: {xyz: [0.45, 0.39, 0.185]}, color: [0.55, 0.57, 0.62]}

# A U-channel: a base plate and two walls, 3 cm thick, 16 cm deep (x), 22 cm wide (y), 14 cm
# high (z). The object frame is the centre of its bounding box; the U opens towards +z.
object:
  name: u_part
  shapes:
    - {type: box, size: [0.16, 0.22, 0.03], pose: {xyz: [0, 0, -0.055]}, color: [0.20, 0.45, 0.80]}
    - {type: box, size: [0.16, 0.03, 0.11], pose: {xyz: [0, -0.095, 0.015]}, color: [0.20, 0.45, 0.80]}
    - {type: box, size: [0.16, 0.03, 0.11], pose: {xyz: [0, 0.095, 0.015]}, color: [0.20, 0.45, 0.80]}

# The eight thin faces: the top rims of the two walls, and at each end (x = +-0.08) the three
# strips of the U's outline (left wall, base plate, right wall). The jaws close across the 3 cm
# plate, the tool centre 2 cm inside the face, and the grasp slides along the strip.
grasps:
  - name: top_left
    origin: {xyz: [0, -0.095, 0.05]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.06, 0.06]}]
    frame: {rpy: [0, pi, 0]}
  - name: top_right
    origin: {xyz: [0, 0.095, 0.05]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.06, 0.06]}]
    frame: {rpy: [0, pi, 0]}
  - name: front_left
    origin: {xyz: [0.06, -0.095, 0.0175]}
    joints: [{name: s, type: translation, axis: [0, 0, 1], range: [-0.04, 0.04]}]
    frame: {rpy: [0, -pi/2, 0]}
  - name: front_base
    origin: {xyz: [0.06, 0, -0.055]}
    joints: [{name: s, type: translation, axis: [0, 1, 0], range: [-0.06, 0.06]}]
    frame: {rpy: [pi/2, 0, -pi/2]}
  - name: front_right
    origin: {xyz: [0.06, 0.095, 0.0175]}
    joints: [{name: s, type: translation, axis: [0, 0, 1], range: [-0.04, 0.04]}]
    frame: {rpy: [0, -pi/2, 0]}
  - name: back_left
    origin: {xyz: [-0.06, -0.095, 0.0175]}
    joints: [{name: s, type: translation, axis: [0, 0, 1], range: [-0.04, 0.04]}]
    frame: {rpy: [0, pi/2, 0]}
  - name: back_base
    origin: {xyz: [-0.06, 0, -0.055]}
    joints: [{name: s, type: translation, axis: [0, 1, 0], range: [-0.06, 0.06]}]
    frame: {rpy: [pi/2, 0, pi/2]}
  - name: back_right
    origin: {xyz: [-0.06, 0.095, 0.0175]}
    joints: [{name: s, type: translation, axis: [0, 0, 1], range: [-0.04, 0.04]}]
    frame: {rpy: [0, pi/2, 0]}

# The three large faces on the table: the outer face of the base plate (U open upwards), or the
# outer face of either wall (U on its side).
placements:
  - name: upright
    support: table
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.6, 1.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.07]}
  - name: on_left_wall
    support: table
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.6, 1.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.11], rpy: [pi/2, 0, 0]}
  - name: on_right_wall
    support: table
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.6, 1.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.11], rpy: [-pi/2, 0, 0]}

# Start: upright in the clamp, its open end (+x of the part) facing -y. Goal: on its right wall
# at the right of the workplane.
start:
  robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]
  placement: {domain: upright, params: [0.45, 0.35, -pi/2]}
goal:
  robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]
  placement: {domain: on_right_wall, params: [0.45, -0.40, 0.0]}

planner:
  alpha: 0.9
  ntry: 80
  seed: 1
  step_size: 0.01
  time_limit: 60
  ik_branches: 2
  ik_restarts: 20
  # Most Type2 tests between components fail; each failure may spend this many checks
  # (seeds 1-5: median 2.4 s against 4.2 s with the default 50000).
  query_checks: 15000
  # Its queries use few of the static roadmap's edges: checked when first needed (docs/architecture.md,
  # "Lazy static roadmap"): seeds 1-20, median 91,412 checks against 114,434.
  static_roadmap_lazy: true
