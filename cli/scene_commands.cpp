// scene_commands.cpp: validate a scene and say what it would load.
#include "cli/scene_commands.hpp"

#include <cstdio>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/scene_check.hpp"
#include "hapto/view/scene_render.hpp"

namespace hapto::cli {

namespace {

int scene_check(const std::vector<std::string>& argv) {
  Args args("scene check", argv, {{"--json", "", "print one JSON object on stdout"}}, 1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto scene check SCENE: validate a scene file without running it, and say what it\n"
        "would load (objects, triangles, BVH build time, warnings). Exit status 0 when valid.");
    return 0;
  }
  if (args.positional().empty())
    throw UsageError("scene check: which scene? (hapto scene check SCENE)");
  const std::string path = args.positional()[0];
  // what the first frame would refuse is checked too
  const engine::SceneCheck check = engine::check_scene(path, view::check_display);
  const std::vector<std::string>& errors = check.errors;
  const engine::SceneModel& model = check.model;
  const bool valid = check.valid();
  if (args.has("--json")) {
    Json j;
    j.begin_object().value("scene", path).value("valid", valid);
    j.begin_array("errors");
    for (const std::string& e : errors) j.value(nullptr, e);
    j.end_array().begin_array("warnings");
    for (const std::string& w : model.warnings) j.value(nullptr, w);
    j.end_array().begin_array("objects");
    for (const engine::SceneObjectInfo& o : model.objects) {
      j.begin_object()
          .value("name", o.name)
          .value("triangles", static_cast<long long>(o.triangles));
      j.value("bvh_build_ms", o.bvh_build_ms);
      j.begin_object("cleaning");
      for (const engine::CleaningFigure& f : engine::cleaning_figures(o.clean))
        j.value(f.key, static_cast<long long>(f.value));
      j.end_object().end_object();
    }
    j.end_array().end_object();
    std::cout << j.str() << "\n";
  } else if (valid) {
    std::printf("%s: valid scene '%s', %zu objects, %zu walls\n", path.c_str(),
                model.def.name.c_str(), model.objects.size(), model.def.walls.size());
    for (const engine::SceneObjectInfo& o : model.objects) {
      std::printf("  %-16s %9zu triangles  BVH %.1f ms", o.name.c_str(), o.triangles,
                  o.bvh_build_ms);
      if (o.triangles > 0) {
        std::printf(
            " (dropped %zu degenerate, %zu duplicate; welded %zu; %zu open, %zu non-manifold "
            "edges)",
            o.clean.degenerate_dropped, o.clean.duplicate_dropped, o.clean.vertices_welded,
            o.clean.open_edges, o.clean.non_manifold_edges);
      }
      std::printf("\n");
    }
    for (const std::string& w : model.warnings) std::printf("  warning: %s\n", w.c_str());
  } else {
    for (const std::string& e : errors) std::fprintf(stderr, "%s\n", e.c_str());
  }
  return valid ? 0 : 3;
}

}  // namespace

int run_scene_command(const std::vector<std::string>& argv) {
  const std::string usage = "usage: hapto scene check SCENE [--json]\n";
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << usage;
    return argv.empty() ? 2 : 0;
  }
  if (argv[0] == "check")
    return scene_check(std::vector<std::string>(argv.begin() + 1, argv.end()));
  throw UsageError("scene: unknown subcommand '" + argv[0] + "'\n" + usage);
}

}  // namespace hapto::cli
