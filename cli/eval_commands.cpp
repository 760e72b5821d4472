// eval_commands.cpp: `hapto experiment gravity|static|tracking` (formerly `hapto eval`), the
// experiments of section V.
#include "cli/eval_commands.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/device/model/capability.hpp"
#include "hapto/lab/evaluation.hpp"
#include "hapto/lab/plot.hpp"

namespace hapto::cli {

namespace {

using namespace hapto::device;
using namespace hapto::lab;

const plot::Rgb kRed{200, 30, 30}, kBlue{30, 90, 200}, kBlack{20, 20, 20}, kGreen{20, 150, 60};

std::filesystem::path prepare(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + dir + "': " + ec.message());
  return dir;
}

plot::Series series(const std::string& label, const std::vector<double>& x,
                    const std::vector<double>& y, plot::Rgb colour, bool dashed = false) {
  plot::Series s;
  s.label = label;
  s.x = x;
  s.y = y;
  s.colour = colour;
  s.dashed = dashed;
  return s;
}

void write_plot(const std::filesystem::path& path, const std::string& title, const std::string& xl,
                const std::string& yl, std::vector<plot::Series> s) {
  plot::PlotDef def;
  def.title = title;
  def.x_label = xl;
  def.y_label = yl;
  def.series = std::move(s);
  plot::write_line_plot_png(path.string(), def);
}

// --- gravity ---
void gravity_files(const std::filesystem::path& d, const GravityResult& r) {
  std::ostringstream csv;
  csv << "point,x_m,y_m,z_m,before_fx_n,before_fy_n,before_fz_n,residual_mean_n,residual_std_n,"
         "residual_identified_mean_n,residual_identified_std_n\n";
  std::vector<double> idx, nominal, identified, nominal_std, identified_std;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const GravityPoint& p = r.points[i];
    csv << i + 1 << ',' << p.p.x() << ',' << p.p.y() << ',' << p.p.z() << ',' << p.before_n.x()
        << ',' << p.before_n.y() << ',' << p.before_n.z() << ',' << p.residual_mean_n << ','
        << p.residual_std_n << ',' << p.residual_identified_mean_n << ','
        << p.residual_identified_std_n << '\n';
    idx.push_back(static_cast<double>(i + 1));
    nominal.push_back(p.residual_mean_n);
    identified.push_back(p.residual_identified_mean_n);
    nominal_std.push_back(p.residual_std_n);
    identified_std.push_back(p.residual_identified_std_n);
  }
  write_file_atomic((d / "gravity_points.csv").string(), csv.str());
  std::ostringstream trace;
  trace << "t_s,fz_n\n";
  for (std::size_t k = 0; k < r.fig10_t_s.size(); ++k)
    trace << r.fig10_t_s[k] << ',' << r.fig10_fz_n[k] << '\n';
  write_file_atomic((d / "fig10_response.csv").string(), trace.str());
  write_plot(d / "fig10_gravity_response.png", "Fig. 10: sensor force at (0.095, 0, 0.040) m",
             "time [s]", "Fz [N]", {series("Fz", r.fig10_t_s, r.fig10_fz_n, kRed)});
  // Fig. 11 as the paper draws it: per Table I point, the mean residual with its standard
  // deviation as an error bar, for both models
  plot::BarChartDef fig11;
  fig11.title = "Fig. 11: compensation residual at the Table I points";
  fig11.x_label = "Table I point";
  fig11.y_label = "|F| [N], mean and standard deviation";
  plot::BarSeries nominal_bars{"nominal point-mass model", nominal, nominal_std, kRed};
  plot::BarSeries identified_bars{"identified on the device", identified, identified_std, kBlue};
  for (const double i : idx) fig11.groups.push_back(std::to_string(static_cast<int>(i)));
  fig11.series = {nominal_bars, identified_bars};
  plot::write_bar_chart_png((d / "fig11_gravity_error.png").string(), fig11);
}

void gravity_json(Json& j, const GravityResult& r) {
  j.value("mean_residual_n", r.mean_residual_n);
  j.value("mean_residual_identified_n", r.mean_residual_identified_n);
  j.value("fig10_load_n", r.fig10_load_n);
  j.value("identification_poses", r.identification_poses);
  j.begin_array("points");
  for (const GravityPoint& p : r.points) {
    j.begin_object();
    j.value("position_m", p.p);
    j.value("before_n", p.before_n);
    j.value("residual_mean_n", p.residual_mean_n);
    j.value("residual_std_n", p.residual_std_n);
    j.value("residual_identified_mean_n", p.residual_identified_mean_n);
    j.value("residual_identified_std_n", p.residual_identified_std_n);
    j.end_object();
  }
  j.end_array();
}

// one axis run: time, command and measurement per sensor sample
void write_axis_csv(const std::filesystem::path& path, const std::vector<double>& t,
                    const std::vector<double>& command, const std::vector<double>& measured) {
  std::ostringstream csv;
  csv << "t_s,command_n,measured_n\n";
  for (std::size_t k = 0; k < t.size(); ++k)
    csv << t[k] << ',' << command[k] << ',' << measured[k] << '\n';
  write_file_atomic(path.string(), csv.str());
}

// --- static ---
void static_files(const std::filesystem::path& d, const StaticResult& r) {
  const char* fig[3] = {"fig12", "fig13", "fig14"};
  for (std::size_t a = 0; a < 3; ++a) {
    const StaticAxis& ax = r.axes[a];
    write_axis_csv(d / ("static_" + ax.axis + ".csv"), ax.t_s, ax.command_n, ax.measured_n);
    write_plot(d / (std::string(fig[a]) + "_static_" + ax.axis + ".png"),
               std::string(fig[a]) + ": input-output force along " + ax.axis, "command [N]",
               "measured [N]",
               {series("measured", ax.command_n, ax.measured_n, kRed),
                series("ideal", ax.command_n, ax.command_n, kBlack, true)});
  }
}

void static_json(Json& j, const StaticResult& r) {
  j.begin_object("max_continuous_force_n");
  for (std::size_t k = 0; k < 6; ++k) j.value(AxisForces::names[k], r.max_continuous_force_n[k]);
  j.end_object();
}

// --- tracking ---
void tracking_files(const std::filesystem::path& d, const TrackingResult& r) {
  const char* fig[3] = {"fig15", "fig16", "fig17"};
  for (std::size_t a = 0; a < 3; ++a) {
    const TrackingAxis& ax = r.axes[a];
    write_axis_csv(d / ("tracking_" + ax.axis + ".csv"), ax.t_s, ax.command_n, ax.measured_n);
    write_plot(d / (std::string(fig[a]) + "_tracking_" + ax.axis + ".png"),
               std::string(fig[a]) + ": force tracking along " + ax.axis, "time [s]", "force [N]",
               {series("measured", ax.t_s, ax.measured_n, kRed),
                series("commanded", ax.t_s, ax.command_n, kBlack, true)});
  }
}

void tracking_json(Json& j, const TrackingResult& r) {
  j.begin_object("rms_error_n");
  for (const TrackingAxis& a : r.axes) j.value(a.axis.c_str(), a.rms_error_n);
  j.end_object();
  j.begin_object("max_error_n");
  for (const TrackingAxis& a : r.axes) j.value(a.axis.c_str(), a.max_error_n);
  j.end_object();
}

DeviceFactory factory_for(const std::string& name) {
  // check the name and the fixture once, now, so that a bad one fails before any run
  if (!builtin_force_sensor(*open_device(name))) {
    throw UsageError("--device: '" + name +
                     "' has no force sensor: the experiments need the Fig. 9 fixture (built "
                     "into the simulated device)");
  }
  return [name] { return open_device(name); };
}

}  // namespace

EvalOutcome run_experiment(const std::string& which, const std::string& device,
                           const std::string& out_dir, bool quick) {
  const DeviceFactory make = factory_for(device);
  const EvalDef def = quick ? quick_eval_def() : EvalDef{};
  EvalOutcome o;
  Json j;
  j.begin_object();
  j.value("experiment", which);
  j.value("device", device);
  const std::filesystem::path d = out_dir.empty() ? std::filesystem::path() : prepare(out_dir);
  if (which == "gravity") {
    const GravityResult r = run_gravity_experiment(make, def);
    if (!out_dir.empty()) gravity_files(d, r);
    gravity_json(j, r);
    o.text = "gravity: mean residual " + std::to_string(r.mean_residual_n) + " N (nominal), " +
             std::to_string(r.mean_residual_identified_n) + " N (identified); load at Fig. 10 " +
             std::to_string(r.fig10_load_n) + " N";
  } else if (which == "static") {
    const StaticResult r = run_static_experiment(make, def);
    if (!out_dir.empty()) static_files(d, r);
    static_json(j, r);
    std::ostringstream t;
    t.precision(3);
    t << "static: max continuous force";
    for (std::size_t k = 0; k < 6; ++k)
      t << ' ' << AxisForces::names[k] << ' ' << r.max_continuous_force_n[k];
    t << " N";
    o.text = t.str();
  } else if (which == "tracking") {
    const TrackingResult r = run_tracking_experiment(make, def);
    if (!out_dir.empty()) tracking_files(d, r);
    tracking_json(j, r);
    std::ostringstream t;
    t.precision(3);
    t << "tracking: rms error";
    for (const TrackingAxis& a : r.axes) t << ' ' << a.axis << ' ' << a.rms_error_n;
    t << " N, max";
    for (const TrackingAxis& a : r.axes) t << ' ' << a.axis << ' ' << a.max_error_n;
    t << " N";
    o.text = t.str();
  } else {
    throw UsageError("eval: unknown experiment '" + which + "' (gravity, static or tracking)");
  }
  if (!out_dir.empty()) j.value("out_dir", out_dir);
  j.end_object();
  o.json = j.str();
  if (!out_dir.empty()) write_file_atomic((d / "summary.json").string(), o.json + "\n");
  return o;
}

int run_experiment_command(const std::vector<std::string>& argv, const std::string& name) {
  const std::string usage =
      "usage: hapto " + name + " gravity|static|tracking [flags]   (--help on each)\n";
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << usage;
    return argv.empty() ? 2 : 0;
  }
  const std::string which = argv[0];
  Args args(name + " " + which, std::vector<std::string>(argv.begin() + 1, argv.end()),
            {{"--device", "NAME", "sim (default), sim:MODEL.yaml or serial:PATH"},
             {"--out", "DIR", "write CSV, PNG plots and summary.json here"},
             {"--quick", "", "shorter phases and faster ramps (a smoke run)"},
             kForceFlag,
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "Section V of the paper with the end effector in the Fig. 9 sensor fixture:\n"
        "  gravity   force before and after compensation at the nine Table I points\n"
        "  static    force ramps of 0.001 N/ms along +-x, +-y, +-z at the centre\n"
        "  tracking  a 5 N triangular wave per axis");
    return 0;
  }
  if (which != "gravity" && which != "static" && which != "tracking")
    throw UsageError(name + ": unknown experiment '" + which + "' (gravity, static or tracking)");
  const std::string out =
      args.has("--out")
          ? prepare_out_dir(args, "", {"*.csv", "fig*.png", "fig*.svg", "summary.json"}).string()
          : "";
  const EvalOutcome o =
      run_experiment(which, args.text("--device", "sim"), out, args.has("--quick"));
  std::cout << (args.has("--json") ? o.json : o.text) << "\n";
  return 0;
}

}  // namespace hapto::cli
