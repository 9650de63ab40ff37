# CG∩CP test scene: the bundled arm and a bar whose only placement domain lies 2.5 m away,
# beyond the arm's reach: the sampler must reject every draw without running IK.
name: arm, bar out of reach (cgcp tests)
robot:
  urdf: ../../../resources/robots/regrasp_arm.urdf
  end_effector: tcp
  gripper_links: [gripper_palm, left_finger, right_finger]
  disable_collisions: [[base_link, upper_arm_link]]  # the shoulder housings overlap by design
obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.021]}
    shape: {type: box, size: [8.0, 8.0, 0.04]}
object:
  name: bar
  shape: {type: box, size: [0.5, 0.04, 0.04]}
grasps:
  - name: along
    frame: {rpy: [0, pi, 0]}
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.2, 0.2]}]
placements:
  - name: far
    support: floor
    surface: {pose: {xyz: [2.75, 0, 0.02]}, size: [0.5, 0.5]}
    frame: {xyz: [0, 0, 0.02]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [-0.25, 0.25]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-0.25, 0.25]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
start:
  robot: [0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: far, params: [0, 0, 0]}
goal:
  robot: [0, -1.57, 1.57, -1.57, -1.57, 0]
  placement: {domain: far, params: [0, 0.1, 0]}
