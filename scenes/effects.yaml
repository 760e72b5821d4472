# effects.yaml: every haptic effect on one table (docs/scenes.md, haptic.effects): a pad
# that vibrates at 150 Hz under the tool, a plate that sticks and slips as the tool slides,
# a magnetic ball that pulls the tool in from 12 mm, and a viscous fluid region with no
# surface the tool passes through. The scripted hand visits each in turn.
name: effects
objects:
  - name: pad
    primitive: box
    half_extent_m: [0.012, 0.012, 0.005]
    pose: { position_m: [-0.03, 0.0, -0.005] }
    haptic:
      stiffness_n_per_m: 800
      effects: { vibration: { frequency_hz: 150, amplitude_n: 0.4 } }
    display: { color: [0.25, 0.45, 0.75] }
  - name: plate
    primitive: box
    half_extent_m: [0.02, 0.012, 0.005]
    pose: { position_m: [0.03, 0.0, -0.005] }
    haptic:
      stiffness_n_per_m: 800
      static_friction: 0.2
      dynamic_friction: 0.15
      effects: { stick_slip: { stiffness_n_per_m: 400, max_force_n: 0.6 } }
    display: { color: [0.7, 0.55, 0.3] }
  - name: magnet
    primitive: sphere
    radius_m: 0.008
    pose: { position_m: [0.0, 0.03, 0.01] }
    haptic:
      stiffness_n_per_m: 600
      effects: { magnet: { range_m: 0.012, max_force_n: 1.5 } }
    display: { color: [0.6, 0.6, 0.65] }
  - name: fluid
    primitive: box
    half_extent_m: [0.015, 0.015, 0.015]
    pose: { position_m: [0.0, -0.03, 0.0] }
    haptic:
      surface: false
      effects: { viscosity: { damping_n_s_per_m: 3 } }
    display: { color: [0.3, 0.7, 0.5] }
  - name: table
    primitive: plane
    pose: { position_m: [0.0, 0.0, -0.01] }
    haptic: { stiffness_n_per_m: 2000 }
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.02] }
cameras:
  - { name: main, eye_m: [0.1, -0.14, 0.11], target_m: [0.0, 0.0, 0.0], fov_deg: 40 }
run:
  duration_s: 8.5
  hand:
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.0] }     # above the table's centre
      - { t_s: 0.5, position_m: [0.015, 0.0, 0.0] }     # over the pad
      - { t_s: 1.0, position_m: [0.015, 0.0, -0.022] }  # pressed 2 mm in: it vibrates
      - { t_s: 2.0, position_m: [0.015, 0.0, -0.022] }
      - { t_s: 2.5, position_m: [0.015, 0.0, 0.0] }
      - { t_s: 3.0, position_m: [0.065, 0.0, 0.0] }     # over the plate
      - { t_s: 3.5, position_m: [0.065, 0.0, -0.022] }
      - { t_s: 5.0, position_m: [0.085, 0.0, -0.022] }  # slid 2 cm: stick, slip, stick
      - { t_s: 5.5, position_m: [0.085, 0.0, 0.0] }
      - { t_s: 6.0, position_m: [0.045, 0.03, 0.01] }   # above the magnet
      - { t_s: 6.5, position_m: [0.045, 0.03, 0.002] }  # 4 mm from it: pulled in
      - { t_s: 7.0, position_m: [0.045, -0.06, -0.02] } # beside the fluid
      - { t_s: 8.0, position_m: [0.045, 0.0, -0.02] }   # through it: the drag
      - { t_s: 8.5, position_m: [0.045, 0.0, 0.0] }
