# peg_in_hole.yaml: assembly. A 10 mm square peg standing on a plate with a 10.5 mm square
# hole (0.5 mm clearance), the plate built from four boxes around the hole, a base 2 cm
# below it. The scripted hand reaches over the peg, closes the gripper (grasp by virtual
# coupling), lifts it, carries it over the hole, lowers it through and lets go
# (examples/assembly.cpp checks the insertion).
name: peg_in_hole
objects:
  - name: peg
    primitive: box
    half_extent_m: [0.005, 0.005, 0.02]
    pose: { position_m: [0.02, 0.0, 0.023] }
    haptic: { stiffness_n_per_m: 2000, static_friction: 0.2 }
    display: { color: [0.9, 0.7, 0.2] }
    body: { dynamic: true, mass_kg: 0.03, shape: box }
  # the plate: 60 x 60 x 6 mm with a 10.5 mm hole at the origin
  - name: plate_west
    primitive: box
    half_extent_m: [0.014875, 0.03, 0.003]
    pose: { position_m: [-0.020125, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { color: [0.5, 0.55, 0.6] }
  - name: plate_east
    primitive: box
    half_extent_m: [0.014875, 0.03, 0.003]
    pose: { position_m: [0.020125, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { color: [0.5, 0.55, 0.6] }
  - name: plate_south
    primitive: box
    half_extent_m: [0.00525, 0.014875, 0.003]
    pose: { position_m: [0.0, -0.020125, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { color: [0.5, 0.55, 0.6] }
  - name: plate_north
    primitive: box
    half_extent_m: [0.00525, 0.014875, 0.003]
    pose: { position_m: [0.0, 0.020125, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { color: [0.5, 0.55, 0.6] }
  - name: base
    primitive: box
    half_extent_m: [0.04, 0.04, 0.002]
    pose: { position_m: [0.0, 0.0, -0.022] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { color: [0.35, 0.37, 0.4] }
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.03] }
cameras:
  - { name: main, eye_m: [0.12, -0.12, 0.1], target_m: [0.0, 0.0, 0.0] }
run:
  duration_s: 10.5
  hand:
    # a firm grip: a person placing a peg holds the handle stiffly
    stiffness_n_per_m: 1000
    damping_n_s_per_m: 20
    trajectory:   # device frame = world + (0.045, 0, -0.03)
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }
      - { t_s: 1.0, position_m: [0.065, 0.0, 0.030] }
      - { t_s: 1.8, position_m: [0.065, 0.0, 0.016] }
      - { t_s: 2.0, position_m: [0.065, 0.0, 0.016], gripper_force_n: 0.0 }
      - { t_s: 2.3, position_m: [0.065, 0.0, 0.016], gripper_force_n: 1.5 }
      - { t_s: 3.2, position_m: [0.065, 0.0, 0.045], gripper_force_n: 1.5 }
      - { t_s: 4.2, position_m: [0.045, 0.0, 0.045], gripper_force_n: 1.5 }
      - { t_s: 4.8, position_m: [0.045, 0.0, 0.045], gripper_force_n: 1.5 }
      - { t_s: 5.6, position_m: [0.045, 0.0, 0.022], gripper_force_n: 1.5 }
      - { t_s: 6.2, position_m: [0.045, 0.0, 0.022], gripper_force_n: 1.5 }
      - { t_s: 8.2, position_m: [0.045, 0.0, -0.006], gripper_force_n: 1.5 }
      - { t_s: 8.6, position_m: [0.045, 0.0, -0.006], gripper_force_n: 1.5 }
      - { t_s: 8.9, position_m: [0.045, 0.0, -0.006], gripper_force_n: -1.0 }
      - { t_s: 9.9, position_m: [0.045, 0.0, 0.030], gripper_force_n: -1.0 }
fixtures:
  # guidance along the hole's axis: within 5 mm of it the tool is pulled onto the axis
  # (4000 N/m, stiffer than the hand's grip, so an imprecise hand still meets the 0.25 mm
  # clearance), and let go gently beyond; motion along the axis is free
  - name: hole_axis
    guidance: { line: { point_m: [0.0, 0.0, 0.0], direction: [0.0, 0.0, 1.0] } }
    stiffness_n_per_m: 4000
    damping_n_s_per_m: 10
    range_m: 0.005
    max_force_n: 5
