// touch_command.cpp: press into a sphere-like mesh and slide around it.
#include "cli/touch_command.hpp"

#include <cstdio>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/lab/touch_probe.hpp"

namespace hapto::cli {

int run_touch_command(const std::vector<std::string>& argv) {
  Args args("touch", argv,
            {{"--mesh", "FILE", "mesh file (any format assimp reads), or icosphere:LEVEL"},
             {"--sphere-radius", "R", "radius of the sphere the mesh approximates [m]"},
             {"--scale", "S", "file units to metres (default 1)"},
             {"--depth", "D", "pressing depth [m] (default 0.002)"},
             {"--stiffness", "K", "surface stiffness [N/m] (default 1000)"},
             {"--proxy-radius", "r", "sphere proxy radius [m] (default 0: a point proxy)"},
             {"--ticks", "N", "sliding ticks at 1 kHz (default 10000)"},
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "Presses a scripted device D into a mesh that approximates a sphere of radius R\n"
        "centred at the origin, then slides around it at constant depth, in virtual time.\n"
        "The force is compared with K times the distance to the facets (K (D - sag)).");
    return 0;
  }
  if (!args.has("--mesh") || !args.has("--sphere-radius")) {
    throw UsageError("touch: --mesh FILE and --sphere-radius R are required");
  }
  lab::TouchDef def;
  def.sphere_radius = args.number("--sphere-radius", 0.05, 1e-4, 10.0);
  def.depth = args.number("--depth", def.depth, 1e-6, 1.0);
  def.stiffness = args.number("--stiffness", def.stiffness, 1.0, 1e6);  // a scene's range
  def.ticks = static_cast<int>(args.integer("--ticks", def.ticks, 1, 10'000'000));
  if (def.depth >= def.sphere_radius) throw UsageError("touch: need --depth < --sphere-radius");
  def.proxy_radius = args.number("--proxy-radius", 0.0, 0.0, 1.0);
  if (def.proxy_radius >= def.sphere_radius) {
    throw UsageError("touch: need 0 <= --proxy-radius < --sphere-radius");
  }
  // the mesh: a file, or a generated icosphere
  const std::string name = args.text("--mesh");
  engine::TriangleMesh mesh;
  if (name.rfind("icosphere:", 0) == 0) {
    const long long level = parse_integer("--mesh icosphere:LEVEL", name.substr(10), 0, 9);
    mesh = engine::make_icosphere(def.sphere_radius, static_cast<int>(level));
  } else {
    engine::MeshImportDef imp;
    imp.scale = args.number("--scale", 1.0, 1e-9, 1e6);  // a scene's range: never mirrored
    mesh = engine::import_mesh(name, imp);
  }
  const lab::TouchResult r = lab::run_touch_probe(mesh, def);
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("mesh", name);
    j.value("triangles", static_cast<long long>(r.triangles));
    j.value("force_mean_n", r.force_mean_n);
    j.value("force_rel_error_max", r.force_rel_error_max);
    j.value("contact_lost_ticks", static_cast<long long>(r.contact_lost_ticks));
    j.value("tick_us_p50", r.tick_us_p50);
    j.value("tick_us_p99", r.tick_us_p99);
    j.value("tick_us_max", r.tick_us_max);
    j.value("bvh_build_ms", r.bvh_build_ms);
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "%zu triangles, BVH %.1f ms; force %.4f N mean, worst error %.3g %%, contact lost %ld "
        "ticks;\n"
        "tick (proxy + force + torque) p50 %.2f us, p99 %.2f us, max %.1f us\n",
        r.triangles, r.bvh_build_ms, r.force_mean_n, 100.0 * r.force_rel_error_max,
        r.contact_lost_ticks, r.tick_us_p50, r.tick_us_p99, r.tick_us_max);
  }
  return r.contact_lost_ticks == 0 ? 0 : 1;
}

}  // namespace hapto::cli
