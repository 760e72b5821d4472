# soft_block: a soft block fixed on a table, pressed by the scripted hand (issue 15, item 9).
#
# The block (40 x 40 x 20 mm, E = 25 kPa, nu = 0.45, tet4 cells of 5 mm, stepped every
# 4 ms) is held where it touches the table; the hand comes down on its middle, presses for
# a second and lifts. The hand feels the dented surface through the tissue's local model
# (docs/soft.md, Feeling it); the frames show the dent.
name: soft_block
objects:
  - name: block
    primitive: box
    half_extent_m: [0.02, 0.02, 0.01]
    pose: { position_m: [0.0, 0.0, 0.01] }
    haptic: { stiffness_n_per_m: 800 }
    display: { color: [0.85, 0.45, 0.4] }
    soft:
      youngs_modulus_pa: 25000
      poisson_ratio: 0.45
      density_kg_m3: 1000
      damping: 0.3
      resolution_m: 0.005
      step_s: 0.004
      fixed:
        - touching: table
  - name: table
    primitive: box
    half_extent_m: [0.06, 0.06, 0.005]
    pose: { position_m: [0.0, 0.0, -0.005] }
    haptic: { stiffness_n_per_m: 2000 }
    display: { color: [0.55, 0.5, 0.45] }
asset_root: ..
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, -0.02] }
cameras:
  - { name: main, eye_m: [0.045, -0.06, 0.04], target_m: [0.0, 0.0, 0.012], fov_deg: 35 }
lights:  # from the side, low, so that the dent shades
  - { type: directional, direction: [-0.8, 0.5, -0.4] }
run:
  duration_s: 3.4
  hand:
    stiffness_n_per_m: 600
    damping_n_s_per_m: 20
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.05] }    # 1 cm above the block
      - { t_s: 0.8, position_m: [0.045, 0.0, 0.05] }    # the block settles under gravity
      - { t_s: 1.4, position_m: [0.045, 0.0, 0.0355] }  # pressed: 4.5 mm into the rest surface
      - { t_s: 2.4, position_m: [0.045, 0.0, 0.0355] }
      - { t_s: 2.8, position_m: [0.045, 0.0, 0.05] }    # lifted: the block springs back
