# CG∩CP test scene: the real UR5 with its 3-box gripper from ../shared/robots (not bundled),
# limits of ±pi, a bar on the floor. Used to count IK branches (8 for a UR5). Resolve the
# package with REGRASP_PACKAGE_PATH=example-robot-data=<shared>/robots/ur5
name: ur5 bar (cgcp tests)
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5_gripper.srdf
  end_effector: tool0
  tool: {xyz: [0, 0, 0.045]}
  gripper_links: [tool0]
obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.03]}
    shape: {type: box, size: [2.0, 2.0, 0.04]}
  - name: wall
    pose: {xyz: [0.45, 0, 0.15]}
    shape: {type: box, size: [0.04, 0.5, 0.3]}
object:
  name: bar
  shape: {type: box, size: [0.5, 0.04, 0.04]}
grasps:
  - name: along
    frame: {rpy: [pi, 0, pi/2]}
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
  robot: [0, -1.57, 1.57, 0, 0, 0]
  placement: {domain: floor, params: [0.5, 0.3, 0]}
goal:
  robot: [0, -1.57, 1.57, 0, 0, 0]
  placement: {domain: floor, params: [0.5, -0.3, 0]}
planner: {ntry: 20}
