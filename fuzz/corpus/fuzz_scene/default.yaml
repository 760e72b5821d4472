# default.yaml: the main job's scene. A small medical set-up: an organ-like soft-tissue
# mesh on a tray, a rigid instrument to push, and a wall; the simulated device and a
# scripted hand that presses into the organ, slides across it and lifts off.
# Units: metres, N/m, N s/m, degrees. Every key is in docs/scenes.md.
name: default
objects:
  - name: organ
    generated: { shape: organ, radius_m: 0.04, subdivisions: 5, squash: [1.0, 0.8, 0.55], bumps: 0.1, seed: 3 }
    pose: { position_m: [0.0, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 300, damping_n_s_per_m: 1.0, static_friction: 0.4, dynamic_friction: 0.3, force_shading: true }
    display: { color: [0.78, 0.36, 0.33] }
  - name: tray
    primitive: box
    half_extent_m: [0.09, 0.07, 0.004]
    pose: { position_m: [0.0, 0.0, -0.026] }
    haptic: { stiffness_n_per_m: 1500, damping_n_s_per_m: 2.0, static_friction: 0.2 }
    display: { color: [0.7, 0.72, 0.75] }
  - name: instrument
    primitive: capsule
    radius_m: 0.004
    half_length_m: 0.03
    pose: { position_m: [0.0, 0.05, -0.018], rotation_deg: [0, 90, 0] }
    haptic: { stiffness_n_per_m: 1200, static_friction: 0.3 }
    display: { color: [0.85, 0.85, 0.9] }
    body: { dynamic: true, mass_kg: 0.05, shape: primitive }
walls:
  - { point_m: [0.0, -0.07, 0.0], normal: [0, 1, 0], stiffness_n_per_m: 800, damping_n_s_per_m: 1.0 }
device:
  name: sim
  # device frame -> world: the workspace centre (0.045, 0, 0.005) lands 4.5 cm above the organ
  workspace: { scale: 1.0, offset_m: [-0.045, 0.0, 0.040] }
cameras:
  - { name: main, eye_m: [0.17, 0.19, 0.15], target_m: [0.0, -0.01, -0.01], fov_deg: 40 }
lights:
  - { type: directional, direction: [-0.3, 0.4, -1.0], intensity: 1.0 }
run:
  duration_s: 4.0
  haptic_rate_hz: 1000
  frame_rate_hz: 30
  hand:
    stiffness_n_per_m: 300
    damping_n_s_per_m: 8
    trajectory:   # device frame
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }
      - { t_s: 1.0, position_m: [0.045, 0.0, -0.028] }
      - { t_s: 2.5, position_m: [0.045, 0.02, -0.028] }
      - { t_s: 3.2, position_m: [0.045, 0.02, -0.010] }
      - { t_s: 4.0, position_m: [0.045, 0.0, 0.005] }
