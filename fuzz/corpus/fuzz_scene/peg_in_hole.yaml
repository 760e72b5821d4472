# peg_in_hole.yaml: assembly. A 10 mm square peg and a plate with a 10.5 mm square hole
# (0.5 mm clearance), the plate built from four boxes around the hole; rigid bodies.
name: peg_in_hole
objects:
  - name: peg
    primitive: box
    half_extent_m: [0.005, 0.005, 0.02]
    pose: { position_m: [0.03, 0.0, 0.03] }
    haptic: { stiffness_n_per_m: 2000, static_friction: 0.2 }
    display: { colour: [0.9, 0.7, 0.2] }
    body: { dynamic: true, mass_kg: 0.03, shape: box }
  # the plate: 60 x 60 x 6 mm with a 10.5 mm hole at the origin
  - name: plate_west
    primitive: box
    half_extent_m: [0.014875, 0.03, 0.003]
    pose: { position_m: [-0.020125, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { colour: [0.5, 0.55, 0.6] }
  - name: plate_east
    primitive: box
    half_extent_m: [0.014875, 0.03, 0.003]
    pose: { position_m: [0.020125, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { colour: [0.5, 0.55, 0.6] }
  - name: plate_south
    primitive: box
    half_extent_m: [0.00525, 0.014875, 0.003]
    pose: { position_m: [0.0, -0.020125, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { colour: [0.5, 0.55, 0.6] }
  - name: plate_north
    primitive: box
    half_extent_m: [0.00525, 0.014875, 0.003]
    pose: { position_m: [0.0, 0.020125, 0.0] }
    haptic: { stiffness_n_per_m: 3000 }
    display: { colour: [0.5, 0.55, 0.6] }
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.03] }
cameras:
  - { name: main, eye_m: [0.12, -0.12, 0.1], target_m: [0.0, 0.0, 0.0] }
run:
  duration_s: 6.0
