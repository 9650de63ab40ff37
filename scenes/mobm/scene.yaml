# MobM, Siméon et al. 2004, Figure 12 (right) and Figure 14: a 9-DoF mobile manipulator (planar
# base x, y, yaw + the 6-DoF arm) carries a square frame from one side of a dividing wall to the
# other. The robot alone passes only through the tunnel under an X-shaped obstacle, which is too
# narrow for the frame: the frame has to be laid on one of the central obstacles, the robot
# drives through the tunnel and picks it up again from the other side.
name: MobM
robot:
  urdf: ../../resources/robots/regrasp_mobile_arm.urdf
  # The base stays in the room: it cannot drive round the ends of the dividing wall. (The URDF
  # has its own planar joint, so its x and y are bounded here rather than with planar_base.)
  joint_limits:
    base_joint_x: [-1.4, 1.4]
    base_joint_y: [-1.7, 1.7]
  end_effector: tcp
  gripper_links: [left_finger, right_finger]
  disable_collisions: [[arm_base_link, upper_arm_link]]  # the shoulder housings overlap by design
  # The arm tucked, as at the start and goal: the posture in which the robot fits the tunnel. Every
  # transit and transfer query may tuck the arm where each of its ends stands, and half the static
  # roadmap's nodes hold it, so their edges drive the base with the arm tucked.
  stow: {shoulder_pan_joint: 0, shoulder_lift_joint: -3.1, elbow_joint: -1.1, wrist_1_joint: 0.5,
         wrist_2_joint: -1.5708, wrist_3_joint: 0}

obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.0105]}
    shape: {type: box, size: [4.4, 4.4, 0.02], color: [0.80, 0.80, 0.78]}
  # The dividing wall along y = 0: two central tables (0.45 m high, 0.5 m deep) on either side of
  # the X. The frame, 0.9 m wide, overhangs a table by 0.2 m on both sides, so it can be taken
  # from either side.
  - name: central_left
    pose: {xyz: [-1.15, 0, 0.225]}
    shape: {type: box, size: [1.3, 0.5, 0.45], color: [0.62, 0.50, 0.38]}
  - name: central_right
    pose: {xyz: [1.15, 0, 0.225]}
    shape: {type: box, size: [1.3, 0.5, 0.45], color: [0.62, 0.50, 0.38]}
  # The X: two crossed beams 0.5 m deep. The triangle under their crossing (1.1 m wide at the
  # floor, 0.85 m high) is the robot's only way through, with its arm tucked.
  - name: x_gate
    shapes:
      - {type: box, size: [2.2, 0.5, 0.1], pose: {xyz: [-0.04198, 0, 0.87717], rpy: [0, -0.9966, 0]}, color: [0.55, 0.60, 0.65]}
      - {type: box, size: [2.2, 0.5, 0.1], pose: {xyz: [0.04198, 0, 0.87717], rpy: [0, 0.9966, 0]}, color: [0.55, 0.60, 0.65]}
  # Where the frame starts and where it must end.
  - name: start_table
    pose: {xyz: [-0.6, -1.2, 0.225]}
    shape: {type: box, size: [0.6, 0.6, 0.45], color: [0.50, 0.62, 0.45]}
  - name: goal_table
    pose: {xyz: [0.6, 1.2, 0.225]}
    shape: {type: box, size: [0.6, 0.6, 0.45], color: [0.50, 0.62, 0.45]}

# A square frame of round bars (0.9 m outside, bars of 2 cm radius), flat in its x-y plane.
object:
  name: frame
  shapes:
    - {type: cylinder, radius: 0.02, length: 0.9, pose: {xyz: [0.43, 0, 0], rpy: [pi/2, 0, 0]}, color: [0.90, 0.55, 0.10]}
    - {type: cylinder, radius: 0.02, length: 0.9, pose: {xyz: [-0.43, 0, 0], rpy: [pi/2, 0, 0]}, color: [0.90, 0.55, 0.10]}
    - {type: cylinder, radius: 0.02, length: 0.9, pose: {xyz: [0, 0.43, 0], rpy: [0, pi/2, 0]}, color: [0.90, 0.55, 0.10]}
    - {type: cylinder, radius: 0.02, length: 0.9, pose: {xyz: [0, -0.43, 0], rpy: [0, pi/2, 0]}, color: [0.90, 0.55, 0.10]}

# Grasps all around the frame: one continuous class per bar, sliding along it (s) and turning
# about it (r, from a grasp from above to one from either side); the tool centre on the bar axis.
grasps:
  - name: bar_px
    origin: {xyz: [0.43, 0, 0]}
    joints:
      - {name: s, type: translation, axis: [0, 1, 0], range: [-0.37, 0.37]}
      - {name: r, type: rotation, axis: [0, 1, 0], range: [-pi/2, pi/2]}
    frame: {rpy: [pi, 0, pi/2]}
  - name: bar_nx
    origin: {xyz: [-0.43, 0, 0]}
    joints:
      - {name: s, type: translation, axis: [0, 1, 0], range: [-0.37, 0.37]}
      - {name: r, type: rotation, axis: [0, 1, 0], range: [-pi/2, pi/2]}
    frame: {rpy: [pi, 0, pi/2]}
  - name: bar_py
    origin: {xyz: [0, 0.43, 0]}
    joints:
      - {name: s, type: translation, axis: [1, 0, 0], range: [-0.37, 0.37]}
      - {name: r, type: rotation, axis: [1, 0, 0], range: [-pi/2, pi/2]}
    frame: {rpy: [0, pi, 0]}
  - name: bar_ny
    origin: {xyz: [0, -0.43, 0]}
    joints:
      - {name: s, type: translation, axis: [1, 0, 0], range: [-0.37, 0.37]}
      - {name: r, type: rotation, axis: [1, 0, 0], range: [-pi/2, pi/2]}
    frame: {rpy: [0, pi, 0]}

# The frame lies flat, anywhere on the central obstacles or the two end tables.
placements:
  - name: on_central_left
    support: central_left
    surface: {pose: {xyz: [0, 0, 0.225]}, size: [1.3, 0.5]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.02]}
  - name: on_central_right
    support: central_right
    surface: {pose: {xyz: [0, 0, 0.225]}, size: [1.3, 0.5]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.02]}
  - name: on_start_table
    support: start_table
    surface: {pose: {xyz: [0, 0, 0.225]}, size: [0.6, 0.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.02]}
  - name: on_goal_table
    support: goal_table
    surface: {pose: {xyz: [0, 0, 0.225]}, size: [0.6, 0.6]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.02]}

# Robot: x, y, yaw of the base, then the arm tucked (it fits in the tunnel like this).
start:
  robot: [0.3, -0.8, 0, 0, -3.1, -1.1, 0.5, -1.5708, 0]
  placement: {domain: on_start_table, params: [0, 0, 0]}
goal:
  robot: [-0.3, 0.8, pi, 0, -3.1, -1.1, 0.5, -1.5708, 0]
  placement: {domain: on_goal_table, params: [0, 0, 0]}

planner:
  alpha: 0.9
  ntry: 40
  seed: 1
  step_size: 0.02
  time_limit: 60
  ik_branches: 4
  ik_restarts: 20
  # The arm closes in closed form (analytic_ik, the default): with the stowed travel, seeds 1-60 at
  # 30 s, 59 solved in 2.2 s CPU at the median, against 58 in 4.1 s by the numerical IK (which, before
  # the stowed travel, solved 25 of seeds 21-60 against the closed form's 21).
  # Components grow along CG∩CP by extensions (docs/architecture.md), as in the Cage: seeds 1-12
  # at 60 s, 7 solved with 0.5 against 4 without. Local sampling (the Cage's 0.5) solved none of 1-6.
  extension: 0.5
  # static_roadmap_lazy stays false: the robot alone passes the X only through a passage its static
  # roadmap's components are joined across at build time (static_roadmap_connect), which a lazy
  # roadmap cannot do (seeds 1-20 at 30 s: 3 solved lazy against 14).
