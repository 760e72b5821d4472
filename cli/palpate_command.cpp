// palpate_command.cpp: `hapto palpate`: reads its flags, scans the organ (lab/palpation.hpp),
// writes force_map.png and force_map.csv into --out and prints the figures (or JSON).
#include "cli/palpate_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/lab/palpation.hpp"

namespace hapto::cli {

namespace {

const std::vector<std::string> kPalpateOutputs = {"force_map.png", "force_map.svg",
                                                  "force_map.csv"};

void print_json(const lab::PalpationMap& map, const std::string& out) {
  Json j;
  j.begin_object();
  j.value("stiffest_point_m", map.stiffest_point_W);
  j.value("max_force_n", map.max_force_n);
  j.value("stiffest_grid_point_m", map.stiffest_grid_point_W);
  j.value("max_grid_force_n", map.max_grid_force_n);
  j.value("refined_points", static_cast<long long>(map.refined.size()));
  j.begin_array("force_map_n");  // N rows along y, each N values along x
  for (int iy = 0; iy < map.grid; ++iy) {
    j.begin_array();
    for (int ix = 0; ix < map.grid; ++ix) j.value(nullptr, map.at(ix, iy).force_n);
    j.end_array();
  }
  j.end_array();
  j.value("grid", static_cast<long long>(map.grid));
  j.value("grid_spacing_m", map.spacing_m);
  j.begin_array("first_point_xy_m");
  j.value(nullptr, map.first_xy.x());
  j.value(nullptr, map.first_xy.y());
  j.end_array();
  j.value("points_pressed", static_cast<long long>(map.scanned));
  j.value("depth_m", map.depth_m);
  j.value("duration_s", map.duration_s);
  j.value("compute_s", map.compute_s);
  j.value("soft_steps", static_cast<long long>(map.soft_steps));
  j.value("soft_faults", static_cast<long long>(map.soft_faults));
  j.value("haptic_faults", static_cast<long long>(map.haptic_faults));
  j.value("out", out);
  j.end_object();
  std::cout << j.str() << "\n";
}

}  // namespace

int run_palpate_command(const std::vector<std::string>& argv) {
  const lab::PalpationDef d;
  Args args("palpate", argv,
            {{"--object", "NAME", "the soft object to palpate (required)"},
             {"--depth", "D", "indentation along the surface normal [m] (default 0.005)"},
             {"--grid", "N", "N x N points over the object's footprint (default 15)"},
             {"--proxy-radius", "r", "the fingertip's sphere proxy [m] (default 0.006)"},
             {"--no-refine", "", "no presses half a cell round the stiffest grid point"},
             {"--out", "DIR", "output folder (default hapto-out/palpate)"},
             {"--json", "", "print one JSON object on stdout"},
             kForceFlag},
            1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto palpate SCENE --object NAME: the scripted hand presses a fingertip into the\n"
        "soft object's upper surface on an N x N grid, at constant depth along the normal,\n"
        "through the real haptic loop on the simulated device in virtual time. Writes\n"
        "force_map.png (a colour map with a scale over the organ's outline) and force_map.csv\n"
        "into the output folder; prints the stiffest point and the map (docs/soft.md).");
    return 0;
  }
  if (args.positional().empty()) throw UsageError("palpate: SCENE is required");
  if (!args.has("--object")) throw UsageError("palpate: --object NAME is required");
  lab::PalpationDef def;
  def.object = args.text("--object");
  def.depth_m = args.number("--depth", d.depth_m, 1e-4, 0.03);
  def.grid = static_cast<int>(args.integer("--grid", d.grid, 2, 64));
  def.proxy_radius_m = args.number("--proxy-radius", d.proxy_radius_m, 0.0, 0.02);
  def.refine = !args.has("--no-refine");
  const std::string scene_file = args.positional().front();
  const engine::SceneModel scene = engine::load_scene(scene_file);
  lab::check(def, scene);  // before the folder is touched
  const std::filesystem::path out =
      prepare_out_dir(args, "hapto-out/palpate", kPalpateOutputs, scene_inputs(scene, true));

  const lab::PalpationMap map = lab::palpate(scene, def);
  lab::write_force_map_png((out / "force_map.png").string(), map, def.object);
  lab::write_force_map_csv((out / "force_map.csv").string(), map);
  if (args.has("--json")) {
    print_json(map, out.string());
  } else {
    std::printf(
        "palpate %s: %zu of %d x %d points pressed %.1f mm deep (%.1f mm apart), %.1f s of "
        "virtual time in %.1f s\n"
        "  stiffest point [%.4f, %.4f, %.4f] m: %.3f N; soft steps %llu, faults %llu soft, "
        "%llu haptic -> %s\n",
        def.object.c_str(), map.scanned, map.grid, map.grid, 1e3 * map.depth_m, 1e3 * map.spacing_m,
        map.duration_s, map.compute_s, map.stiffest_point_W.x(), map.stiffest_point_W.y(),
        map.stiffest_point_W.z(), map.max_force_n, static_cast<unsigned long long>(map.soft_steps),
        static_cast<unsigned long long>(map.soft_faults),
        static_cast<unsigned long long>(map.haptic_faults), out.string().c_str());
  }
  return map.soft_faults == 0 && map.haptic_faults == 0 ? 0 : 1;
}

}  // namespace hapto::cli
