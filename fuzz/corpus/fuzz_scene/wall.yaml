# wall.yaml: walls of given K and B for passivity runs (issue 8's bench): a floor and a
# side wall, rendered by penalty F = -K d - B v_n.
name: wall
walls:
  - { point_m: [0.0, 0.0, 0.0], normal: [0, 0, 1], stiffness_n_per_m: 2000, damping_n_s_per_m: 2.0 }
  - { point_m: [0.03, 0.0, 0.0], normal: [-1, 0, 0], stiffness_n_per_m: 1000, damping_n_s_per_m: 0.0 }
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.01] }
run:
  duration_s: 2.0
