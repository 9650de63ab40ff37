# A real arm: the KUKA KR5 sixx R650 of DART's data set (URDF and STL meshes from Debian's
# dart-doc package, installed by scripts/install-deps.sh) picks a flat bar from the floor and
# stands it on its edge elsewhere. No grasp works at both ends, so the bar is re-grasped on a
# pedestal between them. The URDF has no gripper: the scene adds one to the flange (link_shapes)
# and its tool frame sits 12 cm beyond the flange, between the fingers.
name: KR5
robot:
  urdf: "/usr/share/doc/dart/data/urdf/KR5/KR5 sixx R650.urdf"
  # DART's URDF puts the arm in a y-up world (world -> base_link: xyz 0 -0.5 0, rpy -1.57 0 0);
  # this base pose undoes it, so base_link stands upright at the origin.
  base: {xyz: [0, 0, 0.5], rpy: [1.57, 0, 0]}
  end_effector: palm
  # The wrist_roll axis is the flange's x: the tool's z (its approach axis) points along it.
  tool: {xyz: [0.12, 0, 0], rpy: [0, pi/2, 0]}
  gripper_links: [palm]
  # The gripper the URDF lacks, fixed to the flange: a housing and two fingers 5.5 cm apart (across
  # the jaw axis, the tool's y), their tips 5 mm beyond the tool point.
  link_shapes:
    - link: palm
      shapes:
        - {type: box, size: [0.047, 0.09, 0.04], pose: {xyz: [0.0515, 0, 0]}, color: [0.25, 0.25, 0.28]}
        - {type: box, size: [0.05, 0.01, 0.02], pose: {xyz: [0.10, 0.0325, 0]}, color: [0.25, 0.25, 0.28]}
        - {type: box, size: [0.05, 0.01, 0.02], pose: {xyz: [0.10, -0.0325, 0]}, color: [0.25, 0.25, 0.28]}
  # Links checked as convex pieces (6x faster than the meshes, conservative). The forearm's fork
  # around the wrist is cut into 2 x 3 x 1 cells: its single hull would cover the flange.
  convex_hulls: {base_link: [1, 1, 1], shoulder: [1, 1, 1], bicep: [1, 1, 1], elbow: [1, 1, 1], forearm: [2, 3, 1],
                 wrist: [1, 1, 1], palm: [1, 1, 1]}
  # Self pairs that never collide, found by sampling (how: README.md).
  srdf: kr5.srdf

obstacles:
  - name: floor
    pose: {xyz: [0, 0, -0.0105]}
    shape: {type: box, size: [1.6, 1.6, 0.02], color: [0.80, 0.80, 0.78]}
  # The re-grasp station: a post 20 cm high with a 6 cm square top, where the bar can be held
  # from above and from the side.
  - name: pedestal
    pose: {xyz: [0.45, 0, 0.10]}
    shape: {type: box, size: [0.06, 0.06, 0.20], color: [0.55, 0.60, 0.65]}

object:
  name: bar
  shape: {type: box, size: [0.24, 0.05, 0.03], color: [0.90, 0.20, 0.15]}

grasps:
  # From above onto the wide face (jaws across the 5 cm width), sliding along the bar.
  - name: top
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.09, 0.09]}]
    frame: {rpy: [0, pi, 0]}
  # Onto the narrow side face at +y (jaws across the 3 cm thickness), sliding along the bar.
  - name: side
    joints: [{name: s, type: translation, axis: [1, 0, 0], range: [-0.09, 0.09]}]
    frame: {rpy: [-pi/2, 0, pi]}

placements:
  # Flat on its wide face, anywhere on the floor.
  - name: flat
    support: floor
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.4, 1.4]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.015]}
  # Standing on a narrow face.
  - name: on_edge
    support: floor
    surface: {pose: {xyz: [0, 0, 0.01]}, size: [1.4, 1.4]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.025], rpy: [pi/2, 0, 0]}
  # Flat on the pedestal (the bar overhangs it at both ends).
  - name: on_pedestal
    support: pedestal
    surface: {pose: {xyz: [0, 0, 0.10]}, size: [0.06, 0.06]}
    joints:
      - {name: x, type: translation, axis: [1, 0, 0]}
      - {name: y, type: translation, axis: [0, 1, 0]}
      - {name: theta, type: rotation, axis: [0, 0, 1], range: [-pi, pi]}
    frame: {xyz: [0, 0, 0.015]}

start:
  robot: [0, 0, 0, 0, 0, 0]
  placement: {domain: flat, params: [0.45, 0.30, 0.3]}
goal:
  robot: [0, 0, 0, 0, 0, 0]
  placement: {domain: on_edge, params: [0.45, -0.30, 0.0]}

planner:
  alpha: 0.9
  ntry: 40
  seed: 1
  step_size: 0.01
  time_limit: 60
  ik_branches: 4
  ik_restarts: 20
  # The meshes make the static roadmap's edges dear (about 400,000 checks at build time) and the
  # queries use few of them: checked when first needed (docs/architecture.md, "Lazy static
  # roadmap"): seeds 1-5, median 95,791 checks and 0.6 s against 501,078 and 4.4 s.
  static_roadmap_lazy: true
