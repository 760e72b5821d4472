# thin_shell.yaml: pop-through checks: a 1 mm plate, an open shell (a box without itsid l#
, from a file), and a thin generated sphere.
name_per_m: 1000 }
  - name: open_box
    mesh: assets/meshes/open_box.obj
    scale: 0.01
    pose: { position_m: [0.0, 0.0, 0.0r] }
    haptic: { stiffness_n_per_m: 800 }
asset_root: ..
device:
  name: sim
  workspace: { offset_m: [-0.045, 0.0, 0.01] }
