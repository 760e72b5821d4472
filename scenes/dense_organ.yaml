# dense_organ.yaml: a dense organ-like mesh (327,680 triangles, generated), rigid, felt
# with friction and force shading, pressed and stroked by the scripted hand (the soft
# palpation scene is palpation.yaml).
name: dense_organ
objects:
  - name: liver
    generated: { shape: organ, radius_m: 0.05, subdivisions: 7, squash: [1.0, 0.75, 0.5], bumps: 0.12, seed: 11 }
    haptic: { stiffness_n_per_m: 250, damping_n_s_per_m: 0.8, static_friction: 0.5, dynamic_friction: 0.35, force_shading: true }
    display: { color: [0.55, 0.2, 0.18], decimate_to: 20000 }
  - name: table
    primitive: plane
    pose: { position_m: [0.0, 0.0, -0.026] }
    haptic: { stiffness_n_per_m: 2000 }
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.035] }
cameras:
  - { name: main, eye_m: [0.14, -0.16, 0.12], target_m: [0.0, 0.0, 0.0], fov_deg: 40 }
run:
  duration_s: 6.0
  hand:
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }
      - { t_s: 1.0, position_m: [0.045, 0.0, -0.015] }
      - { t_s: 3.0, position_m: [0.045, 0.025, -0.015] }
      - { t_s: 5.0, position_m: [0.045, -0.025, -0.015] }
      - { t_s: 6.0, position_m: [0.045, 0.0, 0.005] }
