# fixtures: virtual fixtures (issue 19, item 2) that the scripted hand meets in turn.
#
# A polyline guide (an L at 1 cm above the table) pulls the hand onto it while it follows the
# L 2 mm above; a plane guide at z = 25 mm holds the hand at that height while it slides
# across it; a forbidden box (a keep-out region, felt but not drawn) stops it from above.
# Each guide acts only within its range_m, so it catches the hand near it and lets it go
# gently beyond. Keys: docs/scenes.md, Fixtures.
name: fixtures
objects:
  - name: table
    primitive: plane
    pose: { position_m: [0.0, 0.0, -0.01] }
    haptic: { stiffness_n_per_m: 2000 }
    display: { color: [0.55, 0.5, 0.45] }
fixtures:
  - name: l_path
    guidance:
      polyline: { points_m: [-0.01, -0.03, 0.01, 0.01, -0.03, 0.01, 0.01, -0.01, 0.01] }
    stiffness_n_per_m: 1500
    damping_n_s_per_m: 5
    range_m: 0.006
    max_force_n: 4
  - name: shelf
    guidance: { plane: { point_m: [0.0, 0.0, 0.025], normal: [0.0, 0.0, 1.0] } }
    stiffness_n_per_m: 800
    damping_n_s_per_m: 3
    range_m: 0.004
  - name: keep_out
    forbidden:
      primitive: box
      half_extent_m: [0.008, 0.008, 0.008]
      pose: { position_m: [0.0, 0.03, 0.0] }
      haptic: { stiffness_n_per_m: 1000 }
asset_root: ..
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, -0.02] }
cameras:
  - { name: main, eye_m: [0.1, -0.14, 0.11], target_m: [0.0, 0.0, 0.01], fov_deg: 40 }
run:
  duration_s: 8.0
  hand:  # in the device frame: the world point plus (0.045, 0, 0.02)
    stiffness_n_per_m: 600
    damping_n_s_per_m: 12
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.05] }     # 3 cm above the table
      - { t_s: 0.5, position_m: [0.035, -0.03, 0.05] }   # over the L's start
      - { t_s: 1.0, position_m: [0.035, -0.03, 0.032] }  # 2 mm above it: caught
      - { t_s: 2.0, position_m: [0.055, -0.03, 0.032] }  # along its first leg
      - { t_s: 3.0, position_m: [0.055, -0.01, 0.032] }  # and round the corner
      - { t_s: 3.5, position_m: [0.045, 0.0, 0.05] }
      - { t_s: 4.0, position_m: [0.045, 0.0, 0.046] }    # 1 mm above the shelf: held on it
      - { t_s: 5.0, position_m: [0.045, 0.015, 0.046] }  # slid across it
      - { t_s: 5.5, position_m: [0.045, 0.03, 0.04] }    # over the keep-out box
      - { t_s: 6.0, position_m: [0.045, 0.03, 0.022] }   # pressed 6 mm into it: stopped
      - { t_s: 7.0, position_m: [0.045, 0.03, 0.022] }
      - { t_s: 7.5, position_m: [0.045, 0.03, 0.05] }
      - { t_s: 8.0, position_m: [0.045, 0.0, 0.05] }
