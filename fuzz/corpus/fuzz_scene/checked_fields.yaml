run:
  duration_s: 0.05
  hand:
    trajectory:
      - { t_s: 0, position_m: [0.045, 0.0, 0.005] }
cameras:
  - eye_m: [0.3, 0.0, 0.2]
    target_m: [0, 0, 0]
    up: [0, 0, 1]
lights:
  - { type: directional, direction: [0, 0, -1] }
device:
  name: sim
objects:
  - name: o0
    generated: { subdivisions: 9 }
  - name: lump
    generated: { shape: icosphere, subdivisions: 1 }
    display: { mesh: lump.obj }
    body: { mass_kg: 0.1, shape: static_mesh }
  - { name: floor, primitive: plane }
