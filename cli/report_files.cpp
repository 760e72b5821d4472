// report_files.cpp: CSV and PNG plots of the Figs. 6-8 trajectory.
#include "cli/report_files.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "hapto/lab/plot.hpp"

namespace hapto::cli {

namespace plot = hapto::lab::plot;

namespace {

const plot::Rgb kJointColour[3] = {{200, 30, 30}, {30, 90, 200}, {20, 150, 60}};

// the absolute path with symlinks and ".." resolved as far as it exists, without a
// trailing separator
std::filesystem::path resolved(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path r = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
  if (ec) r = std::filesystem::absolute(p).lexically_normal();
  return r.filename().empty() ? r.parent_path() : r;
}

// name matches pattern, whose one '*' stands for any characters
bool matches(const std::string& name, const std::string& pattern) {
  const std::size_t star = pattern.find('*');
  if (star == std::string::npos) return name == pattern;
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  return name.size() >= head.size() + tail.size() && name.rfind(head, 0) == 0 &&
         name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

// one plot of three joint torques over time
void plot_torques(const std::string& path, const std::string& title, const lab::DeviceReport& rep,
                  Eigen::Vector3d (*pick)(const lab::TrajectorySample&), bool dashed23) {
  plot::PlotDef def;
  def.title = title;
  def.x_label = "time [s]";
  def.y_label = "torque [N m]";
  for (int i = 0; i < 3; ++i) {
    plot::Series s;
    s.label = "joint " + std::to_string(i + 1);
    s.colour = kJointColour[i];
    s.dashed = dashed23 && i == 2;
    for (const lab::TrajectorySample& t : rep.trajectory) {
      s.x.push_back(t.t);
      s.y.push_back(pick(t)[i]);
    }
    def.series.push_back(std::move(s));
  }
  plot::write_line_plot_png(path, def);
}

}  // namespace

std::string write_summary_json(const std::string& out_dir, const std::string& json) {
  try {
    write_file_atomic((std::filesystem::path(out_dir) / "summary.json").string(), json + "\n");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) || resolved(a) == resolved(b);
}

bool within(const std::filesystem::path& p, const std::filesystem::path& dir) {
  if (same_file(p, dir)) return true;
  const std::filesystem::path rp = resolved(p), rd = resolved(dir);
  return std::mismatch(rd.begin(), rd.end(), rp.begin(), rp.end()).first == rd.end();
}

std::filesystem::path prepare_out_dir(const Args& args, const std::string& fallback,
                                      const std::vector<std::string>& own,
                                      const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  const fs::path dir = args.text("--out", fallback);
  const std::string shown = "--out: '" + dir.string() + "'";
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw UsageError(shown + " is a file, not a folder");
  }
  // the earlier outputs of this command there, none of them an input
  std::vector<fs::path> earlier;
  bool others = false;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool mine =
        std::any_of(own.begin(), own.end(), [&](const std::string& p) { return matches(name, p); });
    others = others || !mine;
    if (!mine) continue;
    for (const std::string& in : inputs) {
      if (within(in, it->path())) {
        throw UsageError(shown + ": '" + name + "' is an output of this command and its input '" +
                         in + "': outputs never replace an input");
      }
    }
    earlier.push_back(it->path());
  }
  if ((others || !earlier.empty()) && args.has("--out") && !args.has("--force")) {
    throw UsageError(shown +
                     " has files in it, which hapto never writes over: choose an empty or new "
                     "folder, or add --force to replace hapto's own earlier outputs there");
  }
  for (const fs::path& p : earlier) {
    fs::remove_all(p, ec);
    if (ec)
      throw UsageError(shown + ": cannot remove the earlier '" + p.string() + "': " + ec.message());
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError(shown + ": cannot create the folder: " + ec.message());
  return dir;
}

std::vector<std::string> scene_inputs(const engine::SceneModel& scene, bool from_file) {
  std::vector<std::string> in;
  if (from_file) in.push_back(scene.def.file);
  for (const engine::ObjectDef& o : scene.def.objects) {
    for (const auto& [file, at] : {std::pair{&o.mesh, &o.mesh_at},
                                   {&o.display.mesh, &o.display.mesh_at},
                                   {&o.display.texture, &o.display.texture_at}}) {
      if (!file->empty()) in.push_back(engine::resolve_asset(scene.def, *file, *at));
    }
  }
  return in;
}

void write_device_report_files(const std::string& dir, const device::DeviceModel& model,
                               const lab::DeviceReport& rep) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + dir + "': " + ec.message());
  const std::filesystem::path d(dir);

  // the trajectory, one row per sample
  std::ostringstream csv;
  csv.precision(10);
  csv << "t_s,x_m,y_m,z_m,alpha1_rad,alpha2_rad,alpha3_rad,"
         "tau_ref1_nm,tau_ref2_nm,tau_ref3_nm,tau_pm1_nm,tau_pm2_nm,tau_pm3_nm,"
         "tau_id1_nm,tau_id2_nm,tau_id3_nm\n";
  for (const lab::TrajectorySample& s : rep.trajectory) {
    csv << s.t << ',' << s.p.x() << ',' << s.p.y() << ',' << s.p.z();
    for (const Eigen::Vector3d* v :
         {&s.alpha, &s.tau_reference, &s.tau_point_mass, &s.tau_identified})
      for (int i = 0; i < 3; ++i) csv << ',' << (*v)[i];
    csv << '\n';
  }
  write_file_atomic((d / "trajectory.csv").string(), csv.str());

  // Figs. 6, 7 and 8
  plot_torques((d / "fig6_reference_torques.png").string(),
               "Fig. 6: joint torques, reference model (" + model.name + ")", rep,
               [](const lab::TrajectorySample& s) { return s.tau_reference; }, true);
  plot_torques((d / "fig7_point_mass_torques.png").string(),
               "Fig. 7: joint torques, point-mass model", rep,
               [](const lab::TrajectorySample& s) { return s.tau_point_mass; }, true);
  plot_torques((d / "fig8_torque_error.png").string(), "Fig. 8: point-mass minus reference torque",
               rep,
               [](const lab::TrajectorySample& s) -> Eigen::Vector3d {
                 return s.tau_point_mass - s.tau_reference;
               },
               false);
}

}  // namespace hapto::cli
