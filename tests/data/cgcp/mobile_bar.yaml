# CG∩CP test scene: the bundled 9-DoF mobile manipulator (planar base x, y, yaw active; the six
# arm joints passive) holding a bar that rests on one of two tables.
name: mobile bar (cgcp tests)
robot:
  urdf: ../../../resources/robots/regrasp_mobile_arm.urdf
  end_effector: tcp
  gripper_links: [gripper_palm, left_finger, right_finger]
  disable_collisions: [[arm_base_link, upper_arm_link]]  # the shoulder housings overlap by design
obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.021]}
    shape: {type: box, size: [8.0, 8.0, 0.04]}
  - name: table_a
    pose: {xyz: [1.5, 0, 0.35]}
    shape: {type: box, size: [0.6, 1.0, 0.7]}
  - name: table_b
    pose: {xyz: [-1.5, 0.5, 0.3]}
    shape: {type: box, size: [0.8, 0.6, 0.6]}
object:
  name: bar
  shape: {type: box, size: [0.4, 0.04, 0.04]}
grasps:
  - name: along
    frame: {rpy: [0, pi, 0]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.15, 0.15]}]
placements:
  - name: on_a
    support: table_a
    surface: {pose: {xyz: [0, 0, 0.35]}, size: [0.6, 1.0]}
    frame: {xyz: [0, 0, 0.02]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [-0.3, 0.3]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-0.5, 0.5]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
  - name: on_b
    support: table_b
    surface: {pose: {xyz: [0, 0, 0.3]}, size: [0.8, 0.6]}
    frame: {xyz: [0, 0, 0.02]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [-0.4, 0.4]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-0.3, 0.3]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
start:
  robot: [0, 0, 0, 0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: on_a, params: [0, 0, 0]}
goal:
  robot: [0, 0, 0, 0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: on_b, params: [0, 0, 0]}
planner: {ntry: 10, seed: 1}
