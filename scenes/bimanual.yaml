# bimanual.yaml: two hands at once (docs/scenes.md, devices:). A 3 cm box (60 g, a
# dynamic body) rests on a table between two simulated deltas facing each other: the
# second's workspace is the first's turned 180 degrees about z. Both hands close in on the
# box from opposite sides, squeeze it, carry it 2 cm along y together and let go.
name: bimanual
objects:
  - name: box
    primitive: box
    half_extent_m: [0.015, 0.015, 0.015]
    pose: { position_m: [0.0, -0.01, 0.005] }
    haptic: { stiffness_n_per_m: 1000, static_friction: 0.8, dynamic_friction: 0.6 }
    display: { color: [0.85, 0.55, 0.25] }
    body: { dynamic: true, mass_kg: 0.06, shape: box }
  - name: table
    primitive: plane
    pose: { position_m: [0.0, 0.0, -0.01] }
    haptic: { stiffness_n_per_m: 2000 }
    display: { color: [0.45, 0.5, 0.55] }
devices:
  - name: sim
    workspace: { offset_m: [-0.065, 0.0, 0.0] }
    hand: &both_hands
      stiffness_n_per_m: 600
      damping_n_s_per_m: 30
      # in each device's frame (workspace box x 0.017-0.073 m, y and z +-0.06 m about
      # z = 0.005): x_D 0.045 is 5 mm short of the box's face, 0.053 3 mm into it
      trajectory:
        - { t_s: 0.0, position_m: [0.040, -0.01, 0.005] }
        - { t_s: 0.5, position_m: [0.045, -0.01, 0.005] }
        - { t_s: 1.2, position_m: [0.053, -0.01, 0.005] }
        - { t_s: 2.0, position_m: [0.053, -0.01, 0.005] }
        - { t_s: 3.5, position_m: [0.053, 0.01, 0.005] }
        - { t_s: 4.0, position_m: [0.053, 0.01, 0.005] }
        - { t_s: 4.6, position_m: [0.040, 0.01, 0.005] }
  - name: sim
    workspace: { offset_m: [0.065, 0.0, 0.0], rotation_deg: [0, 0, 180] }
    hand:
      stiffness_n_per_m: 600
      damping_n_s_per_m: 30
      # the same squeeze seen from the other side: its y runs the other way
      trajectory:
        - { t_s: 0.0, position_m: [0.040, 0.01, 0.005] }
        - { t_s: 0.5, position_m: [0.045, 0.01, 0.005] }
        - { t_s: 1.2, position_m: [0.053, 0.01, 0.005] }
        - { t_s: 2.0, position_m: [0.053, 0.01, 0.005] }
        - { t_s: 3.5, position_m: [0.053, -0.01, 0.005] }
        - { t_s: 4.0, position_m: [0.053, -0.01, 0.005] }
        - { t_s: 4.6, position_m: [0.040, -0.01, 0.005] }
cameras:
  - { name: main, eye_m: [0.02, -0.13, 0.1], target_m: [0.0, 0.0, 0.0], fov_deg: 40 }
run:
  duration_s: 5.0
