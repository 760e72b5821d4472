// device_commands.cpp: `hapto device report|fk|ik`.
#include "cli/device_commands.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/wrist.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::cli {

namespace {

using device::DeviceModel;

const FlagSpec kModelFlag{"--model", "FILE", "device model YAML (default: the embedded delta7)"};
const FlagSpec kJsonFlag{"--json", "", "print one JSON object on stdout"};

DeviceModel model_from(const Args& args) {
  return args.has("--model") ? device::load_device_model(args.text("--model"))
                             : device::default_device_model();
}

void write_report_json(Json& j, const DeviceModel& model, const lab::DeviceReport& r,
                       const std::string& out_dir) {
  j.begin_object();
  j.value("model", model.name);
  j.value("model_source", model.source);
  j.begin_object("geometry");
  j.value("a_m", model.geometry.a);
  j.value("b_m", model.geometry.b);
  j.value("capstan_radius_m", model.geometry.R);
  j.value("rod_length_m", model.geometry.l);
  j.end_object();
  j.begin_object("workspace");
  j.value("centre_m", model.workspace.centre);
  j.value("half_extent_m", model.workspace.half_extent);
  j.value("reachable", r.workspace_reach.ok);
  j.value("min_joint_margin_rad", r.workspace_reach.min_joint_margin_rad);
  j.value("max_condition_number", r.workspace_reach.max_condition);
  j.value("paper_points_reachable", r.paper_points_reach.ok);
  j.end_object();
  j.value("fk_roundtrip_max_error_m", r.fk_roundtrip_max_error_m);
  j.value("jacobian_fd_max_rel_error", r.jacobian_fd_max_rel_error);
  j.value("jacobian_condition_max", r.jacobian_condition_max);
  j.value("gravity_max_torque_error_nm", r.gravity_max_torque_error_nm);
  j.value("gravity_max_torque_error_pct", r.gravity_max_torque_error_pct);
  j.value("actuation_torque_max_nm", r.actuation_torque_max_nm);
  j.value("identified_max_torque_error_nm", r.identified_max_torque_error_nm);
  j.value("identification_poses", r.identification.poses);
  j.begin_object("capability_centre_n");
  for (std::size_t k = 0; k < 6; ++k) {
    j.value(device::AxisForces::names[k], r.capability_centre.n[k]);
  }
  j.end_object();
  j.value("gravity_load_fig10_n", r.gravity_load_fig10_n);
  j.value("joint_torque_nominal_nm", model.joint_torque_nominal);
  j.value("joint1_opposite_to_joints23", r.joint1_opposite_to_joints23);
  if (!out_dir.empty()) j.value("out_dir", out_dir);
  j.end_object();
}

void print_report_text(const DeviceModel& model, const lab::DeviceReport& r) {
  std::printf("device model %s (%s)\n", model.name.c_str(), model.source.c_str());
  std::printf("  geometry a %.4f m, b %.4f m, R %.4f m, l %.4f m\n", model.geometry.a,
              model.geometry.b, model.geometry.R, model.geometry.l);
  std::printf("  workspace box reachable: %s, Table I + Fig. 10 points: %s\n",
              r.workspace_reach.ok ? "yes" : "NO", r.paper_points_reach.ok ? "yes" : "NO");
  std::printf("  FK(IK) round trip max error   %.3g m\n", r.fk_roundtrip_max_error_m);
  std::printf("  Jacobian vs central FD        %.3g (relative)\n", r.jacobian_fd_max_rel_error);
  std::printf("  gravity model error           %.4f N m (%.2f %% of %.3f N m)\n",
              r.gravity_max_torque_error_nm, r.gravity_max_torque_error_pct,
              r.actuation_torque_max_nm);
  std::printf("  identified model error        %.2e N m (%d poses)\n",
              r.identified_max_torque_error_nm, r.identification.poses);
  std::printf("  capability at centre [N]     ");
  for (std::size_t k = 0; k < 6; ++k) {
    std::printf(" %s %.2f", device::AxisForces::names[k], r.capability_centre.n[k]);
  }
  std::printf("\n  gravity load at Fig. 10 point %.2f N\n", r.gravity_load_fig10_n);
}

}  // namespace

std::string device_report_json(const DeviceModel& model, const lab::DeviceReport& rep,
                               const std::string& out_dir) {
  Json j;
  write_report_json(j, model, rep, out_dir);
  return j.str();
}

void print_device_report(const DeviceModel& model, const lab::DeviceReport& rep) {
  print_report_text(model, rep);
}

namespace {

int device_report(const std::vector<std::string>& argv) {
  Args args("device report", argv,
            {kModelFlag,
             {"--out", "DIR", "write plots (PNG) and the trajectory (CSV) here"},
             kForceFlag,
             kJsonFlag});
  if (args.help()) {
    std::cout << args.usage(
        "Workspace, kinematic consistency, gravity-model error against the reference model\n"
        "(Figs. 6-8), identified-model error and force capability of a device model.");
    return 0;
  }
  const DeviceModel model = model_from(args);
  const lab::DeviceReport rep = lab::make_device_report(model);
  std::vector<std::string> inputs;
  if (args.has("--model")) inputs.push_back(args.text("--model"));
  const std::string out =
      args.has("--out")
          ? prepare_out_dir(args, "", {"trajectory.csv", "fig*.png", "fig*.svg"}, inputs).string()
          : "";
  if (!out.empty()) write_device_report_files(out, model, rep);
  if (args.has("--json")) {
    Json j;
    write_report_json(j, model, rep, out);
    std::cout << j.str() << "\n";
  } else {
    print_report_text(model, rep);
    if (!out.empty()) std::printf("  wrote plots and CSV to %s\n", out.c_str());
  }
  return rep.workspace_reach.ok ? 0 : 1;
}

int device_fk(const std::vector<std::string>& argv) {
  Args args("device fk", argv,
            {{"--alpha", "A1,A2,A3", "actuated joint angles [rad]"},
             {"--wrist", "TX,TY,TZ", "wrist angles [rad] (default 0,0,0)"},
             kModelFlag,
             kJsonFlag});
  if (args.help()) {
    std::cout << args.usage("Forward kinematics: platform position, wrist rotation, Jacobian.");
    return 0;
  }
  if (!args.has("--alpha")) throw UsageError("device fk: --alpha A1,A2,A3 is required");
  const DeviceModel model = model_from(args);
  // finite and bounded; beyond the joint limits fk reports out_of_limits
  const Eigen::Vector3d alpha = args.vec3("--alpha", -1e3, 1e3);
  const Eigen::Vector3d theta =
      args.has("--wrist") ? args.vec3("--wrist", -1e3, 1e3) : Eigen::Vector3d::Zero();
  device::FkResult fk = device::forward_kinematics(model.geometry, alpha, model.limits);
  if (fk.status == device::KinStatus::ok &&
      !device::within_limits(theta, model.limits.wrist_min, model.limits.wrist_max)) {
    fk.status = device::KinStatus::out_of_limits;  // the wrist beyond its stops
  }
  const bool ok = fk.status == device::KinStatus::ok;
  const Eigen::Matrix3d J =
      ok ? device::jacobian(model.geometry, alpha, fk.p) : Eigen::Matrix3d::Zero().eval();
  const Eigen::Matrix3d R = device::wrist_rotation(theta);
  if (args.has("--json")) {
    Json j;
    j.begin_object().value("status", device::to_string(fk.status));
    if (ok) {
      j.value("position_m", fk.p).value("rotation", R).value("jacobian", J);
      j.value("condition_number", device::condition_number(J));
    }
    j.end_object();
    std::cout << j.str() << "\n";
  } else if (ok) {
    std::printf("p = (%.6f, %.6f, %.6f) m, cond(J) = %.3f\n", fk.p.x(), fk.p.y(), fk.p.z(),
                device::condition_number(J));
  } else {
    std::printf("status: %s\n", device::to_string(fk.status));
  }
  return ok ? 0 : 1;
}

int device_ik(const std::vector<std::string>& argv) {
  Args args("device ik", argv,
            {{"--position", "X,Y,Z", "platform position in the device frame [m]"},
             kModelFlag,
             kJsonFlag});
  if (args.help()) {
    std::cout << args.usage("Inverse kinematics: actuated joint angles for a platform position.");
    return 0;
  }
  if (!args.has("--position")) throw UsageError("device ik: --position X,Y,Z is required");
  const DeviceModel model = model_from(args);
  const device::IkResult ik = device::inverse_kinematics(
      model.geometry, args.vec3("--position", -10.0, 10.0), &model.limits);
  const bool ok = ik.status == device::KinStatus::ok;
  if (args.has("--json")) {
    Json j;
    j.begin_object().value("status", device::to_string(ik.status));
    if (ok) j.value("alpha_rad", ik.alpha);
    j.end_object();
    std::cout << j.str() << "\n";
  } else if (ok) {
    std::printf("alpha = (%.9f, %.9f, %.9f) rad\n", ik.alpha[0], ik.alpha[1], ik.alpha[2]);
  } else {
    std::printf("status: %s\n", device::to_string(ik.status));
  }
  return ok ? 0 : 1;
}

}  // namespace

int run_device_command(const std::vector<std::string>& argv) {
  const std::string usage = "usage: hapto device report|fk|ik [flags]   (--help on each)\n";
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << usage;
    return argv.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "report") return device_report(rest);
  if (argv[0] == "fk") return device_fk(rest);
  if (argv[0] == "ik") return device_ik(rest);
  throw UsageError("device: unknown subcommand '" + argv[0] + "'\n" + usage);
}

}  // namespace hapto::cli
