# CG∩CP test scene: the bundled 6-DoF arm (all six joints passive, no active joint) slides a
# bar on the floor; a long low wall splits the floor as in the Cage (paper Figure 7).
name: arm bar (cgcp tests)
robot:
  urdf: ../../../resources/robots/regrasp_arm.urdf
  end_effector: tcp
  gripper_links: [gripper_palm, left_finger, right_finger]
  disable_collisions: [[base_link, upper_arm_link]]  # the shoulder housings overlap by design
obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.021]}
    shape: {type: box, size: [2.0, 2.0, 0.04]}
  - name: wall
    pose: {xyz: [0.45, 0, 0.1]}
    shape: {type: box, size: [0.05, 1.2, 0.2]}
object:
  name: bar
  shape: {type: box, size: [0.5, 0.04, 0.04]}
grasps:
  - name: along
    frame: {rpy: [0, pi, 0]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.2, 0.2]}]
placements:
  - name: floor
    support: floor
    surface: {pose: {xyz: [0, 0, 0.02]}, size: [1.6, 1.6]}
    frame: {xyz: [0, 0, 0.02]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [-0.8, 0.8]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-0.8, 0.8]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
start:
  robot: [0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: floor, params: [0.1, 0.4, 0]}
goal:
  robot: [0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: floor, params: [0.7, -0.3, 1.5708]}
planner: {ntry: 10, seed: 1}
