# Reliability base scene: the bundled arm, a floor and a small bar. Tests derive hostile and
# degenerate variants of it by replacing one line (tests/reliability/).
name: reliability base
robot:
  urdf: ../../../resources/robots/regrasp_arm.urdf
  end_effector: tcp
  gripper_links: [left_finger, right_finger]
  joint_limits:
    shoulder_lift_joint: [-pi, 0]
    elbow_joint: [-pi, 0]
    wrist_2_joint: [0.1, 3.04]
obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.0105]}
    shape: {type: box, size: [2.0, 2.0, 0.02]}
  - name: post
    pose: {xyz: [-0.5, 0.5, 0.1]}
    shape: {type: box, size: [0.05, 0.05, 0.2]}
object:
  name: bar
  shape: {type: box, size: [0.30, 0.04, 0.04]}
grasps:
  - name: along_bar
    joints:
      - {name: s, type: translation, axis: [1, 0, 0], range: [-0.12, 0.12]}
    frame: {rpy: [0, pi, 0]}
placements:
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
  placement: {domain: floor, params: [0.5, 0.3, 0.6]}
goal:
  robot: [0, -1.5708, 0, -1.5708, 1.5708, 0]
  placement: {domain: floor, params: [0.3, -0.5, 0.0]}
planner:
  seed: 1
  ntry: 15
  time_limit: 30
  ik_branches: 2
  ik_restarts: 20
