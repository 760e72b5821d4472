// model_io.cpp: YAML -> DeviceModel, with ranges and a workspace reach check.
#include "hapto/device/model/model_io.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "hapto/device/model/workspace.hpp"

namespace hapto::device {

namespace {

// plausible ranges: wide enough for any desk-top device, narrow enough to catch a
// value written in the wrong unit (mm for m, g for kg, degrees for rad)
constexpr double kLenMin = 1e-3, kLenMax = 2.0;       // [m]
constexpr double kMassMax = 50.0;                     // [kg]
constexpr double kInertiaMax = 10.0;                  // [kg m^2]
constexpr double kAngleMax = 2.0 * 3.14159265358979;  // [rad]
// the rotor inertia reflected to a joint (rotor x ratio^2) below which the simulated
// plant's capstan cable (800 N m/rad) resonates beyond 2.8 rad per 0.1 ms integrator
// step, RK4's stability limit, with a margin of 2 (delta7: 1.6e-4) [kg m^2]
constexpr double kMinReflectedRotorInertia = 2e-6;

LinkBody read_body(MapReader m) {
  LinkBody b;
  b.mass = m.number("mass_kg", 0.0, kMassMax, "kg");
  b.com = m.vec3("com_m", -kLenMax, kLenMax, "m");
  const Eigen::Vector3d I = m.has("inertia_kg_m2")
                                ? m.vec3("inertia_kg_m2", 0.0, kInertiaMax, "kg m^2")
                                : Eigen::Vector3d::Zero();
  // principal moments of a rigid body obey the triangle inequality
  if (I.sum() > 0.0 &&
      (I[0] > I[1] + I[2] + 1e-12 || I[1] > I[0] + I[2] + 1e-12 || I[2] > I[0] + I[1] + 1e-12)) {
    m.fail("inertia_kg_m2", "principal moments violate the triangle inequality");
  }
  b.inertia = I.asDiagonal();
  m.finish();
  return b;
}

void read_geometry(MapReader m, DeltaGeometry& g) {
  g.a = m.number("a_m", kLenMin, kLenMax, "m");
  g.b = m.number("b_m", kLenMin, kLenMax, "m");
  g.R = m.number("capstan_radius_m", kLenMin, kLenMax, "m");
  g.l = m.number("rod_length_m", kLenMin, kLenMax, "m");
  m.finish();
}

void read_point_mass(MapReader m, PointMassParams& pm) {
  pm.m_e = m.number("m_e_kg", 0.0, kMassMax, "kg");
  pm.m_d = m.number("m_d_kg", 0.0, kMassMax, "kg");
  pm.m_p = m.number("m_p_kg", 0.0, kMassMax, "kg");
  pm.r = m.number("capstan_centroid_m", 0.0, kLenMax, "m");
  pm.joint_inertia = m.number("joint_inertia_kg_m2", 0.0, kInertiaMax, "kg m^2");
  m.finish();
}

void read_reference(MapReader m, ReferenceBodies& rb) {
  rb.capstan = read_body(m.child("capstan"));
  rb.proximal_link = read_body(m.child("proximal_link"));
  rb.rod = read_body(m.child("rod"));
  rb.rod_spacing = m.number("rod_spacing_m", 0.0, kLenMax, "m");
  rb.distal_link = read_body(m.child("distal_link"));
  rb.platform = read_body(m.child("platform"));
  rb.wrist[0] = read_body(m.child("wrist_x"));
  rb.wrist[1] = read_body(m.child("wrist_y"));
  rb.wrist[2] = read_body(m.child("wrist_z"));
  rb.handle = read_body(m.child("handle"));
  if (m.has("chain_mass_scale")) {
    const Eigen::Vector3d k = m.vec3("chain_mass_scale", 0.5, 2.0, "");
    rb.chain_mass_scale = {k[0], k[1], k[2]};
  }
  m.finish();
}

void read_drive(MapReader m, DriveTrain& d) {
  d.capstan_ratio = m.number("capstan_ratio", 1.0, 1000.0, "");
  d.torque_constant = m.number("torque_constant_nm_per_a", 1e-4, 10.0, "N m/A");
  d.current_nominal = m.number("current_nominal_a", 1e-3, 100.0, "A");
  d.current_peak = m.number("current_peak_a", 1e-3, 500.0, "A");
  if (d.current_peak < d.current_nominal) m.fail("current_peak_a", "below current_nominal_a");
  d.rotor_inertia = m.number("rotor_inertia_kg_m2", 0.0, 1.0, "kg m^2");
  // the rotor as the joint feels it sits on the capstan cable: without inertia (or with
  // next to none) the simulated plant cannot integrate it, and no real motor is so light
  const double reflected = d.rotor_inertia * d.capstan_ratio * d.capstan_ratio;
  if (!(reflected >= kMinReflectedRotorInertia)) {
    std::ostringstream os;
    os << d.rotor_inertia << " kg m^2 reflects " << reflected
       << " kg m^2 to the joint through capstan_ratio " << d.capstan_ratio << ": at least "
       << kMinReflectedRotorInertia
       << " kg m^2 is needed (a motor's rotor; the simulated plant's cable and rotor would "
          "resonate faster than its 10 kHz integrator resolves)";
    m.fail("rotor_inertia_kg_m2", os.str());
  }
  d.encoder_counts_per_rev = m.integer("encoder_counts_per_rev", 4, 1 << 24);
  MapReader gr = m.child("gripper");
  d.gripper_ratio = gr.number("ratio", 1.0, 1000.0, "");
  d.gripper_torque_constant = gr.number("torque_constant_nm_per_a", 1e-4, 10.0, "N m/A");
  d.gripper_current_nominal = gr.number("current_nominal_a", 1e-3, 100.0, "A");
  d.gripper_current_peak = gr.number("current_peak_a", 1e-3, 500.0, "A");
  d.gripper_encoder_counts_per_rev = gr.integer("encoder_counts_per_rev", 4, 1 << 24);
  gr.finish();
  m.finish();
}

void read_limits(MapReader m, JointLimits& lim) {
  const auto alpha = m.pair("alpha_rad", -kAngleMax, kAngleMax, "rad");
  lim.alpha_min = alpha[0];
  lim.alpha_max = alpha[1];
  const char* keys[3] = {"wrist_x_rad", "wrist_y_rad", "wrist_z_rad"};
  for (int k = 0; k < 3; ++k) {
    const auto w = m.pair(keys[k], -kAngleMax, kAngleMax, "rad");
    lim.wrist_min[k] = w[0];
    lim.wrist_max[k] = w[1];
  }
  const auto gr = m.pair("gripper_rad", -kAngleMax, kAngleMax, "rad");
  lim.gripper_min = gr[0];
  lim.gripper_max = gr[1];
  m.finish();
}

// the declared workspace must be reachable inside the joint limits, with no singularity
void check_workspace(MapReader& ws, const DeviceModel& model) {
  const ReachReport rep = check_reach(model, workspace_grid(model.workspace, 5));
  if (!rep.ok) {
    std::ostringstream os;
    os.precision(4);
    os << "the workspace box is not reachable: point (" << rep.failing_point.x() << ", "
       << rep.failing_point.y() << ", " << rep.failing_point.z() << ") m is "
       << to_string(rep.status) << " with this geometry and these joint limits";
    ws.fail("half_extent_m", os.str());
  }
}

}  // namespace

void finalize(DeviceModel& model) {
  const DriveTrain& d = model.drive;
  model.joint_torque_nominal = d.torque_constant * d.current_nominal * d.capstan_ratio;
  model.joint_torque_peak = d.torque_constant * d.current_peak * d.capstan_ratio;
  model.gripper_torque_nominal =
      d.gripper_torque_constant * d.gripper_current_nominal * d.gripper_ratio;
  model.gripper_torque_peak = d.gripper_torque_constant * d.gripper_current_peak * d.gripper_ratio;
}

std::string default_model_path() {
#ifdef HAPTO_SOURCE_DIR
  const std::filesystem::path src =
      std::filesystem::path(HAPTO_SOURCE_DIR) / "device/models/delta7.yaml";
  if (std::filesystem::exists(src)) return src.string();
#endif
  return "device/models/delta7.yaml";
}

DeviceModel parse_device_model(const std::string& yaml_text, const std::string& file_name) {
  MapReader root = MapReader::from_text(yaml_text, file_name);
  DeviceModel model;
  model.source = file_name;
  model.name = root.text("name");
  model.gravity = root.number_or("gravity_m_per_s2", 9.81, 0.0, 30.0, "m/s^2");
  read_geometry(root.child("geometry"), model.geometry);
  read_point_mass(root.child("point_mass"), model.point_mass);
  read_reference(root.child("reference"), model.reference);
  read_drive(root.child("drive"), model.drive);
  read_limits(root.child("limits"), model.limits);
  MapReader ws = root.child("workspace");
  model.workspace.centre = ws.vec3("centre_m", -kLenMax, kLenMax, "m");
  model.workspace.half_extent = ws.vec3("half_extent_m", 1e-3, kLenMax, "m");
  check_workspace(ws, model);
  ws.finish();
  root.finish();
  finalize(model);
  return model;
}

DeviceModel load_device_model(const std::string& path) {
  return parse_device_model(read_text_file(path), path);
}

DeviceModel default_device_model() {
  return parse_device_model(embedded_delta7_yaml(), "delta7.yaml (embedded)");
}

}  // namespace hapto::device
