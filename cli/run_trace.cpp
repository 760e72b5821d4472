// run_trace.cpp: the trace as CSV and as plots.
#include "cli/run_trace.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli/report_files.hpp"
#include "hapto/lab/plot.hpp"

namespace hapto::cli {

namespace plot = hapto::lab::plot;

void RunTrace::add(const engine::HapticState& s) {
  rows_.push_back({s.t, s.tool_W, s.proxy_W, s.force_W, s.tool_v_W, s.tau, s.in_contact});
  figures_.add(s);
}

void RunTrace::write_files(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  // the CSV, through a temporary file
  std::string csv =
      "t_s,tool_x_m,tool_y_m,tool_z_m,proxy_x_m,proxy_y_m,proxy_z_m,force_x_n,force_y_n,"
      "force_z_n,tau_1_nm,tau_2_nm,tau_3_nm,contact\n";
  char line[512];
  for (const TraceRow& r : rows_) {
    std::snprintf(
        line, sizeof line, "%.6f,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n",
        r.t, r.tool.x(), r.tool.y(), r.tool.z(), r.proxy.x(), r.proxy.y(), r.proxy.z(), r.force.x(),
        r.force.y(), r.force.z(), r.tau.x(), r.tau.y(), r.tau.z(), r.contact ? 1 : 0);
    csv += line;
  }
  write_file_atomic((std::filesystem::path(dir) / "trace.csv").string(), csv);
  if (rows_.size() < 2) return;
  // force and position over time (at most about 4000 points a series)
  const std::size_t every = std::max<std::size_t>(1, rows_.size() / 4000);
  const char* axes[3] = {"x", "y", "z"};
  const plot::Rgb colours[3] = {{200, 40, 40}, {40, 150, 40}, {40, 70, 200}};
  plot::PlotDef force, position;
  force.title = "force on the hand";
  force.x_label = position.x_label = "time [s]";
  force.y_label = "force [N]";
  position.title = "tool (solid) and proxy (dashed)";
  position.y_label = "position [m]";
  for (int a = 0; a < 3; ++a) {
    plot::Series f, p, q;
    f.label = std::string("F") + axes[a];
    p.label = std::string("tool ") + axes[a];
    f.colour = p.colour = q.colour = colours[a];
    q.dashed = true;
    for (std::size_t k = 0; k < rows_.size(); k += every) {
      f.x.push_back(rows_[k].t);
      f.y.push_back(rows_[k].force[a]);
      p.x.push_back(rows_[k].t);
      p.y.push_back(rows_[k].tool[a]);
      q.x.push_back(rows_[k].t);
      q.y.push_back(rows_[k].proxy[a]);
    }
    force.series.push_back(std::move(f));
    position.series.push_back(std::move(p));
    position.series.push_back(std::move(q));
  }
  plot::write_line_plot_png((std::filesystem::path(dir) / "force.png").string(), force);
  plot::write_line_plot_png((std::filesystem::path(dir) / "position.png").string(), position);
}

}  // namespace hapto::cli
