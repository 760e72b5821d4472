# effects.yaml: every haptic effect on one table (docs/scenes.md, haptic.effects): a pad
# that vibrates at 150 Hz under the tool, a plate that sticks and slips as the tool slides,
# a magnetic ball that pulls the tool in from 12 mm, a viscous fluid region with no
# surface the tool passes through, and a ridged plate (a height-map texture). The scripted
# hand visits each in turn.
name: effects
objects:
  - name: pad
    primitive: box
    half_extent_m: [0.01, 0.01, 0.005]
    pose: { position_m: [0.0, 0.03, -0.005] }
    haptic:
      stiffness_n_per_m: 800
      effects: { vibration: { frequency_hz: 150, amplitude_n: 0.4 } }
    display: { color: [0.25, 0.45, 0.75] }
  - name: plate
    primitive: box
    half_extent_m: [0.02, 0.01, 0.005]
    pose: { position_m: [0.0, 0.0, -0.005] }
    haptic:
      stiffness_n_per_m: 800
      static_friction: 0.2
      dynamic_friction: 0.15
      effects: { stick_slip: { stiffness_n_per_m: 400, max_force_n: 0.6 } }
    display: { color: [0.7, 0.55, 0.3] }
  - name: magnet
    primitive: sphere
    radius_m: 0.008
    pose: { position_m: [0.0, -0.03, 0.01] }
    haptic:
      stiffness_n_per_m: 600
      effects: { magnet: { range_m: 0.012, max_force_n: 1.5 } }
    display: { color: [0.6, 0.6, 0.65] }
  - name: fluid
    primitive: box
    half_extent_m: [0.012, 0.012, 0.012]
    pose: { position_m: [0.0, 0.0, 0.03] }
    haptic:
      surface: false
      effects: { viscosity: { damping_n_s_per_m: 3 } }
    display: { color: [0.3, 0.7, 0.5] }
  - name: ridges
    primitive: box
    half_extent_m: [0.016, 0.006, 0.005]
    pose: { position_m: [0.0, -0.05, -0.005] }
    haptic:
      stiffness_n_per_m: 1000
      effects:
        # a sine grating of 2 mm: the image's 8 periods over a 16 mm tile, 0.5 mm deep
        texture: { height_map: assets/textures/ridges.png, depth_m: 0.0005, tile_m: [0.016, 0.016] }
    display: { color: [0.55, 0.35, 0.6] }
  - name: table
    primitive: plane
    pose: { position_m: [0.0, 0.0, -0.01] }
    haptic: { stiffness_n_per_m: 2000 }
asset_root: ..
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, -0.02] }
cameras:
  - { name: main, eye_m: [0.1, -0.14, 0.11], target_m: [0.0, 0.0, 0.01], fov_deg: 40 }
run:
  duration_s: 12.0
  hand:
    stiffness_n_per_m: 600
    damping_n_s_per_m: 12
    # in the device's frame (its workspace box is x 0.017-0.073 m, y and z +-0.06 m about
    # z = 0.005): the world point is (x - 0.045, y, z - 0.02)
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.03] }     # above the plate
      - { t_s: 0.5, position_m: [0.045, 0.03, 0.03] }    # over the pad
      - { t_s: 1.0, position_m: [0.045, 0.03, 0.016] }   # pressed in: it vibrates
      - { t_s: 2.0, position_m: [0.045, 0.03, 0.016] }
      - { t_s: 2.5, position_m: [0.045, 0.03, 0.03] }
      - { t_s: 3.0, position_m: [0.033, 0.0, 0.035] }    # over the plate's end
      - { t_s: 3.5, position_m: [0.033, 0.0, 0.016] }
      - { t_s: 5.0, position_m: [0.057, 0.0, 0.016] }    # slid 2.4 cm: stick, slip, stick
      - { t_s: 5.5, position_m: [0.057, 0.0, 0.03] }
      - { t_s: 6.0, position_m: [0.045, -0.03, 0.052] }  # above the magnet
      - { t_s: 6.5, position_m: [0.045, -0.03, 0.042] }  # 4 mm from it: pulled in
      - { t_s: 7.0, position_m: [0.045, -0.03, 0.052] }
      - { t_s: 7.5, position_m: [0.022, 0.0, 0.05] }     # beside the fluid
      - { t_s: 8.5, position_m: [0.068, 0.0, 0.05] }     # through it: the drag
      - { t_s: 9.0, position_m: [0.033, -0.05, 0.03] }   # over the ridges
      - { t_s: 9.5, position_m: [0.033, -0.05, 0.016] }
      - { t_s: 11.0, position_m: [0.057, -0.05, 0.016] } # slid across them: 12 ridges
      - { t_s: 11.5, position_m: [0.057, -0.05, 0.03] }
      - { t_s: 12.0, position_m: [0.045, 0.0, 0.03] }
