# CG∩CP test scene: the Franka Emika Panda (7 DoF) from ../shared/robots, not bundled. Joint 1
# is the active joint (sampled RLG-style), joints 2..7 the passive ones (the scene's default:
# the last six joints to the end effector); the finger joint is off the loop and keeps its
# start value. Resolve the package with
#   REGRASP_PACKAGE_PATH=example-robot-data=<shared>/robots/panda
name: panda bar (cgcp tests)
robot:
  urdf: package://example-robot-data/robots/panda_description/urdf/panda.urdf
  srdf: package://example-robot-data/robots/panda_description/srdf/panda.srdf
  end_effector: panda_hand_tcp
  gripper_links: [panda_hand, panda_leftfinger, panda_rightfinger]
obstacles:
  - name: table
    pose: {xyz: [0.5, 0, -0.021]}
    shape: {type: box, size: [1.4, 1.4, 0.04]}
  - name: post
    pose: {xyz: [0.55, 0.0, 0.15]}
    shape: {type: box, size: [0.08, 0.08, 0.3]}
object:
  name: bar
  shape: {type: box, size: [0.3, 0.03, 0.03]}
grasps:
  - name: along
    frame: {xyz: [0, 0, 0.004], rpy: [0, pi, 0]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.1, 0.1]}]
placements:
  - name: table
    support: table
    surface: {pose: {xyz: [-0.5, 0, 0.02]}, size: [1.6, 1.4]}
    frame: {xyz: [0, 0, 0.015]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [0.2, 1.0]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-0.6, 0.6]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
start:
  robot: [0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.035]
  placement: {domain: table, params: [0.4, 0.3, 0]}
goal:
  robot: [0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.035]
  placement: {domain: table, params: [0.4, -0.3, 0]}
planner: {ntry: 10, seed: 1}
