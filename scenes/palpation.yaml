# palpation.yaml: a soft liver lobe with a stiff tumour 1 cm under its surface, on a table.
#
# The lobe (a generated organ 9 x 6.3 x 4 cm, 20,480 triangles) is soft tissue of
# E = 5 kPa (nu = 0.45, 1060 kg/m^3), cut into tet4 cells of 6 mm and held where it rests
# on the table; the tumour is a sphere of radius 7.5 mm and E = 50 kPa whose centre lies
# 1 cm under the surface. `hapto palpate scenes/palpation.yaml --object liver` presses a
# fingertip (a sphere proxy of 6 mm) into the lobe on a grid and maps the force; the
# stiffest point lies over the tumour (docs/soft.md, Palpation). The scripted hand below
# (`hapto run`, `hapto capture`) presses a point proxy 7 mm into the lobe over the tumour.
name: palpation
objects:
  - name: liver
    generated: { shape: organ, radius_m: 0.045, subdivisions: 5, squash: [1.0, 0.7, 0.45], bumps: 0.04, seed: 11 }
    haptic: { stiffness_n_per_m: 1500, damping_n_s_per_m: 0.5 }
    display: { color: [0.55, 0.2, 0.18] }
    soft:
      youngs_modulus_pa: 5000
      poisson_ratio: 0.45
      density_kg_m3: 1060
      damping: 0.3
      resolution_m: 0.006
      step_s: 0.008
      fixed:
        - touching: table
      inclusions:
        - { shape: sphere, centre_m: [0.012, 0.006, 0.008], radius_m: 0.0075, youngs_modulus_pa: 50000 }
  - name: table
    primitive: box
    half_extent_m: [0.08, 0.07, 0.005]
    pose: { position_m: [0.0, 0.0, -0.024] }
    haptic: { stiffness_n_per_m: 2000 }
    display: { color: [0.55, 0.5, 0.45] }
device:
  name: sim
  # the delta's workspace turned so that its short axis (x, +-2.8 cm) is vertical and its
  # long ones (y, z: +-6 cm) span the lobe, scaled by 1.25: its centre lands at the lobe's top
  workspace: { scale: 1.25, rotation_deg: [90, 180, 90], offset_m: [0.0, -0.00625, -0.03625] }
cameras:
  - { name: main, eye_m: [0.075, -0.085, 0.065], target_m: [0.008, 0.004, 0.008], fov_deg: 36 }
lights:
  - { type: directional, direction: [-0.8, 0.55, -0.35] }  # low, from the side: the dent shades
run:
  duration_s: 3.0
  hand:  # device frame: x is the world's z here (the workspace map above)
    stiffness_n_per_m: 2000
    damping_n_s_per_m: 40
    trajectory:
      - { t_s: 0.0, position_m: [0.0570, 0.0096, 0.0098] }  # 2 cm above the tumour
      - { t_s: 0.8, position_m: [0.0570, 0.0096, 0.0098] }  # the lobe settles
      - { t_s: 1.5, position_m: [0.0378, 0.0096, 0.0098] }  # pressed 7 mm in, over it
      - { t_s: 2.5, position_m: [0.0378, 0.0096, 0.0098] }
      - { t_s: 3.0, position_m: [0.0570, 0.0096, 0.0098] }  # lifted
