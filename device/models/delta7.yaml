# delta7.yaml: the 7-DOF modified-delta haptic interface of the paper (the default model).
# Frame D: origin at the centre of the triangle of the actuated joints, x along the delta
# axis towards the handle, z up; gravity along -z. SI units. How each value was chosen
# is written down in docs/device-model.md.
name: delta7
gravity_m_per_s2: 9.81

geometry:
  a_m: 0.040               # base radius: delta axis -> actuated joint
  b_m: 0.050               # platform radius: platform centre -> distal rod joint
  capstan_radius_m: 0.150  # R: actuated joint -> elbow
  rod_length_m: 0.162      # l: parallelogram length

# the point-mass model the controller compensates, eqs. (10)-(13)
point_mass:
  m_e_kg: 1.50                # end effector: platform, wrist, handle, distal bars, rods' distal half
  m_d_kg: 0.270               # capstan, per chain
  m_p_kg: 0.250               # at the elbow, per chain: elbow block and the rods' proximal half
  capstan_centroid_m: 0.088   # r: capstan centroid from its joint
  joint_inertia_kg_m2: 0.0114 # I of eq. (8): capstan + elbow mass + reflected rotor

# the distributed-mass reference model (stands in for the Adams prototype); link frames
# as in device/include/hapto/device/model/reference_model.hpp; inertias are principal moments
# about the com along the link axes
reference:
  capstan:        { mass_kg: 0.270, com_m: [-0.0880, 0.0, 0.0010], inertia_kg_m2: [0.0018, 0.0035, 0.0018] }
  proximal_link:  { mass_kg: 0.133, com_m: [0.0, 0.0, 0.150], inertia_kg_m2: [4.0e-5, 2.0e-6, 4.0e-5] }
  rod:            { mass_kg: 0.1167, com_m: [0.0, 0.0794, 0.0005], inertia_kg_m2: [2.6e-4, 2.0e-6, 2.6e-4] }
  rod_spacing_m: 0.040
  distal_link:    { mass_kg: 0.030, com_m: [0.0, 0.0, 0.0], inertia_kg_m2: [1.0e-5, 1.0e-6, 1.0e-5] }
  platform:       { mass_kg: 0.150, com_m: [0.005, 0.0, 0.0], inertia_kg_m2: [2.0e-4, 1.5e-4, 1.5e-4] }
  wrist_x:        { mass_kg: 0.180, com_m: [0.030, 0.0, 0.0], inertia_kg_m2: [1.5e-4, 2.5e-4, 2.5e-4] }
  wrist_y:        { mass_kg: 0.180, com_m: [0.020, 0.0, -0.010], inertia_kg_m2: [1.5e-4, 2.0e-4, 2.0e-4] }
  wrist_z:        { mass_kg: 0.150, com_m: [0.010, 0.0, 0.0], inertia_kg_m2: [1.0e-4, 1.0e-4, 1.0e-4] }
  handle:         { mass_kg: 0.400, com_m: [0.020, 0.0, -0.020], inertia_kg_m2: [4.0e-4, 6.0e-4, 5.0e-4] }
  chain_mass_scale: [1.000, 1.004, 0.997]   # manufacturing spread between the chains

drive:
  capstan_ratio: 12.0              # motor turns per joint turn
  torque_constant_nm_per_a: 0.0234 # delta motors
  current_nominal_a: 1.00          # continuous (the ESCON 50/5 allows 5 A)
  current_peak_a: 4.00
  rotor_inertia_kg_m2: 1.08e-6
  encoder_counts_per_rev: 2000     # quadrature counts per motor revolution
  gripper:
    ratio: 8.0
    torque_constant_nm_per_a: 0.0117
    current_nominal_a: 0.50        # the ESCON 36/2 allows 2 A
    current_peak_a: 2.00
    encoder_counts_per_rev: 1024

limits:
  alpha_rad: [-1.45, 1.60]
  wrist_x_rad: [-1.50, 1.50]
  wrist_y_rad: [-1.20, 1.20]
  wrist_z_rad: [-2.60, 2.60]
  gripper_rad: [0.0, 0.60]

# the box in which reach, dexterity (cond(J) <= 10) and force are promised; its centre is
# the benchmark pose of section V-B
workspace:
  centre_m: [0.045, 0.0, 0.005]
  half_extent_m: [0.028, 0.060, 0.060]
