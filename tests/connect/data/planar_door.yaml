# Planar test scene of the connection planner: a 1 m thick wall at x = 5 with a 1 m wide door
# (y in [4.5, 5.5]), and a closed room in the corner [7.5, 9.5]^2 that nothing outside reaches.
# The movable box (0.6 x 0.6 x 1) rests on the floor; placed in the door it leaves a 0.35 m
# channel (y in [5.15, 5.5]) for the 0.1 m radius body.
name: planar_door
robot:
  urdf: planar_point.urdf
  base: {xyz: [0, 0, 0.5]}
  end_effector: body
  gripper_links: [body]
obstacles:
  - {name: floor, pose: {xyz: [5, 5, -0.05]}, shape: {type: box, size: [12, 12, 0.1]}}
  - {name: wall_low, pose: {xyz: [5, 1.75, 0.5]}, shape: {type: box, size: [1, 5.5, 1]}}
  - {name: wall_high, pose: {xyz: [5, 8.25, 0.5]}, shape: {type: box, size: [1, 5.5, 1]}}
  - {name: room_south, pose: {xyz: [8.5, 7.5, 0.5]}, shape: {type: box, size: [2.2, 0.2, 1]}}
  - {name: room_north, pose: {xyz: [8.5, 9.5, 0.5]}, shape: {type: box, size: [2.2, 0.2, 1]}}
  - {name: room_west, pose: {xyz: [7.5, 8.5, 0.5]}, shape: {type: box, size: [0.2, 2.2, 1]}}
  - {name: room_east, pose: {xyz: [9.5, 8.5, 0.5]}, shape: {type: box, size: [0.2, 2.2, 1]}}
object:
  name: box
  shape: {type: box, size: [0.6, 0.6, 1.0], pose: {xyz: [0, 0, 0.5]}}
grasps:
  - name: top
    origin: {xyz: [0, 0, 0.45]}  # tool 0.45 m above the box bottom: held 5 cm off the floor
placements:
  - name: on_floor
    support: floor
    surface: {pose: {xyz: [0, 0, 0.05]}, size: [12, 12]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0], range: [-5, 5]}
      - {name: y, type: translation, axis: [0, 1, 0], range: [-5, 5]}
start:
  robot: [1, 5]
  placement: {domain: on_floor, params: [-3, -3]}
goal:
  robot: [9, 2]
  placement: {domain: on_floor, params: [-3, -3]}
planner:
  step_size: 0.02
  static_roadmap_nodes: 200
