// soft_command.cpp: `hapto soft beam|indent|patch`. Each reads its flags, hands them to the
// library's validation problem (engine/soft/soft_validation.hpp) and prints what it returns.
// The library checks the values: its InputError names the field, which is turned back into
// the flag's name here, so a bad value is a bad flag (exit 2) like every other command's.
// `hapto soft convergence` runs the beam over cell sizes and plots the error (lab's plot).
#include "cli/soft_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include <Eigen/Geometry>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/soft_validation.hpp"
#include "hapto/lab/plot.hpp"

namespace hapto::cli {

namespace {

using FieldFlags = std::vector<std::pair<const char*, const char*>>;  // library field, flag

constexpr double kInf = std::numeric_limits<double>::infinity();

// any finite number: the library says which are allowed (and names the field)
double value_of(const Args& args, const char* flag, double fallback) {
  return args.number(flag, fallback, -kInf, kInf);
}

// --element tet4|tet10 as nodes per element
int element_of(const Args& args, const std::string& command) {
  const std::string e = args.text("--element", "tet10");
  if (e == "tet10") return engine::TetMesh::kQuadratic;
  if (e == "tet4") return engine::TetMesh::kLinear;
  throw UsageError("--element: expected tet4 or tet10, got '" + e + "' (" + command + ")");
}

const char* element_name(int nodes_per_element) {
  return nodes_per_element == engine::TetMesh::kQuadratic ? "tet10" : "tet4";
}

// the library's refusal of a field as the refusal of the flag that set it
[[noreturn]] void refuse(const InputError& e, const FieldFlags& flags, const std::string& command) {
  for (const auto& [field, flag] : flags)
    if (e.field() == field) throw UsageError(std::string(flag) + ": " + e.what());
  throw UsageError(command + ": " + e.what());
}

// a direct solve of more cells than this takes hours and more memory than the machine has
constexpr double kMaxBeamCells = 50'000;

int soft_beam(const std::vector<std::string>& argv) {
  const engine::BeamDef d;
  Args args("soft beam", argv,
            {{"--length", "L", "beam length along x [m] (default 0.1)"},
             {"--width", "W", "width along y [m] (default 0.01)"},
             {"--height", "H", "height along z [m] (default 0.01)"},
             {"--youngs", "E", "Young's modulus [Pa] (default 100000)"},
             {"--poisson", "NU", "Poisson's ratio, -1 < NU < 0.5 (default 0.3)"},
             {"--load", "F", "tip load along -z [N] (default 0.01)"},
             {"--resolution", "h", "cell edge [m] (default 0: H / 2)"},
             {"--element", "tet4|tet10", "the element (default tet10)"},
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "A cantilever clamped at x = 0 with a static tip load F along -z, spread over the end\n"
        "face, solved by the FEM (linear elasticity); its tip deflection against\n"
        "Euler-Bernoulli's F L^3 / (3 E I), I = W H^3 / 12 (docs/soft.md).");
    return 0;
  }
  engine::BeamDef def;
  def.length_m = value_of(args, "--length", d.length_m);
  def.width_m = value_of(args, "--width", d.width_m);
  def.height_m = value_of(args, "--height", d.height_m);
  def.youngs_modulus_pa = value_of(args, "--youngs", d.youngs_modulus_pa);
  def.poisson_ratio = value_of(args, "--poisson", d.poisson_ratio);
  def.load_n = value_of(args, "--load", d.load_n);
  def.resolution_m = args.number("--resolution", d.resolution_m, 0.0, kInf);
  def.nodes_per_element = element_of(args, "soft beam");
  if (def.length_m > 0.0 && def.width_m > 0.0 && def.height_m > 0.0) {
    const double h = def.resolution_m > 0.0 ? def.resolution_m : 0.5 * def.height_m;
    const double cells =
        std::ceil(def.length_m / h) * std::ceil(def.width_m / h) * std::ceil(def.height_m / h);
    if (cells > kMaxBeamCells) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "--resolution: cells of %g m (%s) would make %.3g cells in this beam, more "
                    "than %.0f (a direct solve): give a coarser one",
                    h, args.has("--resolution") ? "given" : "the default, H / 2", cells,
                    kMaxBeamCells);
      throw UsageError(buf);
    }
  }
  engine::BeamResult r;
  try {
    r = engine::solve_cantilever(def);
  } catch (const InputError& e) {
    refuse(e,
           {{"length_m", "--length"},
            {"width_m", "--width"},
            {"height_m", "--height"},
            {"youngs_modulus_pa", "--youngs"},
            {"poisson_ratio", "--poisson"},
            {"load_n", "--load"},
            {"resolution_m", "--resolution"}},
           "soft beam");
  }
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("tip_deflection_m", r.tip_deflection_m);
    j.value("euler_bernoulli_m", r.euler_bernoulli_m);
    j.value("relative_error", r.relative_error);
    j.value("elements", static_cast<long long>(r.elements));
    j.value("nodes", static_cast<long long>(r.nodes));
    j.value("solve_ms", r.solve_ms);
    j.value("element", element_name(def.nodes_per_element));
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "cantilever: tip deflection %.6g m, Euler-Bernoulli %.6g m, error %+.3f %%\n"
        "  %zu %s elements, %zu nodes, solved in %.1f ms\n",
        r.tip_deflection_m, r.euler_bernoulli_m, 100.0 * r.relative_error, r.elements,
        element_name(def.nodes_per_element), r.nodes, r.solve_ms);
  }
  return 0;
}

// finer cells than this within the contact radius take minutes to hours (a = 3 h: 43 s)
constexpr double kMinCellsPerContactRadius = 0.25;  // h >= a / 4

int soft_indent(const std::vector<std::string>& argv) {
  const engine::IndentDef d;
  Args args("soft indent", argv,
            {{"--youngs", "E", "Young's modulus [Pa] (default 10000)"},
             {"--poisson", "NU", "Poisson's ratio, -1 < NU < 0.5 (default 0.3)"},
             {"--indenter-radius", "R", "the rigid sphere's radius [m] (default 0.01)"},
             {"--depth", "D", "pressing depth, D < R [m] (default 0.0005)"},
             {"--block-size", "S", "the quarter block's edge [m] (default 0: 40 sqrt(R D))"},
             {"--resolution", "h", "cell edge under the sphere [m] (default 0: sqrt(R D) / 2)"},
             {"--element", "tet4|tet10", "the element (default tet10)"},
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "A rigid sphere of radius R pressed D into an elastic block whose base is fixed (a\n"
        "quarter of it, with symmetry planes), frictionless contact solved exactly on the\n"
        "surface nodes; the force against Hertz's 4/3 E / (1 - NU^2) sqrt(R) D^(3/2)\n"
        "(docs/soft.md). Takes seconds at the defaults.");
    return 0;
  }
  engine::IndentDef def;
  def.youngs_modulus_pa = value_of(args, "--youngs", d.youngs_modulus_pa);
  def.poisson_ratio = value_of(args, "--poisson", d.poisson_ratio);
  def.indenter_radius_m = value_of(args, "--indenter-radius", d.indenter_radius_m);
  def.depth_m = value_of(args, "--depth", d.depth_m);
  def.block_size_m = args.number("--block-size", d.block_size_m, 0.0, kInf);
  def.resolution_m = args.number("--resolution", d.resolution_m, 0.0, kInf);
  def.nodes_per_element = element_of(args, "soft indent");
  const double a = std::sqrt(def.indenter_radius_m * def.depth_m);  // NaN for a bad R or D
  if (def.resolution_m > 0.0 && def.resolution_m < kMinCellsPerContactRadius * a) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%g is finer than sqrt(R D) / 4 = %g (the solve would take hours)",
                  def.resolution_m, kMinCellsPerContactRadius * a);
    throw UsageError(std::string("--resolution: ") + buf);
  }
  engine::IndentResult r;
  try {
    r = engine::solve_indentation(def);
  } catch (const InputError& e) {
    refuse(e,
           {{"youngs_modulus_pa", "--youngs"},
            {"poisson_ratio", "--poisson"},
            {"indenter_radius_m", "--indenter-radius"},
            {"depth_m", "--depth"},
            {"block_size_m", "--block-size"},
            {"resolution_m", "--resolution"}},
           "soft indent");
  }
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("force_n", r.force_n);
    j.value("hertz_n", r.hertz_n);
    j.value("relative_error", r.relative_error);
    j.value("contact_radius_m", r.contact_radius_m);
    j.value("hertz_contact_radius_m", r.hertz_contact_radius_m);
    j.value("contact_nodes", static_cast<long long>(r.contact_nodes));
    j.value("elements", static_cast<long long>(r.elements));
    j.value("nodes", static_cast<long long>(r.nodes));
    j.value("solve_ms", r.solve_ms);
    j.value("element", element_name(def.nodes_per_element));
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "indentation: force %.6g N, Hertz %.6g N, error %+.3f %%\n"
        "  contact radius %.4g m (Hertz sqrt(R D) %.4g m), %zu nodes in contact\n"
        "  quarter model: %zu %s elements, %zu nodes, solved in %.1f ms\n",
        r.force_n, r.hertz_n, 100.0 * r.relative_error, r.contact_radius_m,
        r.hertz_contact_radius_m, r.contact_nodes, r.elements, element_name(def.nodes_per_element),
        r.nodes, r.solve_ms);
  }
  return 0;
}

// the goal of both measures (issue 15): at or below 1e-9 relative
constexpr double kPatchGoal = 1e-9;

struct PatchFigures {
  double patch = 0.0, rotation = 0.0;  // the worst of the trials
};

// the tests' problems (tests/engine/soft/fem_test.cpp): jittered boxes of 30 x 24 x 18 mm,
// cells of 6 mm for the patch and 10 mm for the rotation, a random material, a random
// uniform strain of up to 1 %, a 90 degree turn about a random axis and a random move
PatchFigures patch_figures(int nodes_per_element, int trials, std::mt19937& rng) {
  const auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  const auto material = [&] {
    engine::SoftMaterialDef m;
    m.youngs_modulus_pa = std::exp(uniform(std::log(1e3), std::log(1e6)));
    m.poisson_ratio = uniform(0.2, 0.45);
    return m;
  };
  const Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(0.03, 0.024, 0.018);
  PatchFigures worst;
  for (int t = 0; t < trials; ++t) {
    const engine::TetMesh mesh =
        engine::make_jittered_box_tets(lo, hi, 0.006, 0.2, nodes_per_element, rng);
    Eigen::Matrix3d g;
    for (int i = 0; i < 9; ++i) g.data()[i] = 0.01 * uniform(-1.0, 1.0);
    worst.patch = std::max(worst.patch, engine::patch_test(mesh, material(), g));
  }
  for (int t = 0; t < trials; ++t) {
    const engine::TetMesh mesh =
        engine::make_jittered_box_tets(lo, hi, 0.01, 0.2, nodes_per_element, rng);
    Eigen::Vector3d axis, move;
    for (int i = 0; i < 3; ++i) axis[i] = uniform(-1.0, 1.0);
    for (int i = 0; i < 3; ++i) move[i] = uniform(-1.0, 1.0);
    const Eigen::Matrix3d q =
        Eigen::AngleAxisd(std::numbers::pi / 2.0, axis.normalized()).toRotationMatrix();
    worst.rotation = std::max(worst.rotation, engine::rotation_test(mesh, material(), q, move));
  }
  return worst;
}

int soft_patch(const std::vector<std::string>& argv) {
  Args args("soft patch", argv,
            {{"--seed", "N", "the random draws' seed (default 15)"},
             {"--trials", "N", "draws per element and test, 1..100 (default 3)"},
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "The patch test (a uniform strain held on the boundary of a jittered box mesh is\n"
        "reproduced inside) and rigid-rotation invariance (a body turned 90 degrees has no\n"
        "co-rotated elastic force), on 4- and 10-node meshes with random materials; the\n"
        "worst relative error of each. Exit 1 when either is above 1e-9.");
    return 0;
  }
  const auto seed = static_cast<std::uint32_t>(args.integer("--seed", 15, 0, 4294967295LL));
  const int trials = static_cast<int>(args.integer("--trials", 3, 1, 100));
  std::mt19937 rng(seed);
  const PatchFigures tet4 = patch_figures(engine::TetMesh::kLinear, trials, rng);
  const PatchFigures tet10 = patch_figures(engine::TetMesh::kQuadratic, trials, rng);
  const double patch = std::max(tet4.patch, tet10.patch);
  const double rotation = std::max(tet4.rotation, tet10.rotation);
  // a NaN fails the goal too
  const bool met = patch <= kPatchGoal && rotation <= kPatchGoal;
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.value("patch_max_rel_error", patch);
    j.value("rotation_max_rel_force", rotation);
    j.value("tet4_patch_max_rel_error", tet4.patch);
    j.value("tet10_patch_max_rel_error", tet10.patch);
    j.value("tet4_rotation_max_rel_force", tet4.rotation);
    j.value("tet10_rotation_max_rel_force", tet10.rotation);
    j.value("seed", static_cast<long long>(seed));
    j.value("trials", trials);
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf(
        "patch test: worst interior error %.3g relative (tet4 %.3g, tet10 %.3g)\n"
        "rigid rotation: worst elastic force %.3g relative (tet4 %.3g, tet10 %.3g)\n"
        "  %d draws each, seed %u; goal 1e-9: %s\n",
        patch, tet4.patch, tet10.patch, rotation, tet4.rotation, tet10.rotation, trials, seed,
        met ? "met" : "NOT met");
  }
  return met ? 0 : 1;
}

// the cells per height of the convergence figure: "1,2,3" (each 1..8, at least two)
std::vector<int> cells_list(const Args& args) {
  const std::string text = args.text("--cells", "1,2,3,4,6");
  std::vector<int> cells;
  for (std::size_t from = 0;;) {
    const std::size_t comma = text.find(',', from);
    const std::string part = text.substr(from, comma == std::string::npos ? comma : comma - from);
    cells.push_back(static_cast<int>(parse_integer("--cells", part, 1, 8)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (cells.size() < 2)
    throw UsageError("--cells: expected at least two counts, got '" + text + "'");
  return cells;
}

int soft_convergence(const std::vector<std::string>& argv) {
  Args args("soft convergence", argv,
            {{"--cells", "N1,N2,...", "cells per beam height, each 1..8 (default 1,2,3,4,6)"},
             {"--out", "DIR", "where soft_convergence.png/.svg go (default hapto-out/soft)"},
             kForceFlag,
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "The beam of `hapto soft beam` at its defaults (L/H = 10, nu = 0.3) with H / N cells\n"
        "for each N, in 4- and 10-node tets: |relative error| against Euler-Bernoulli over\n"
        "N, log-log, as DIR/soft_convergence.png (docs/soft.md). Takes about 30 s.");
    return 0;
  }
  const std::vector<int> cells = cells_list(args);
  const std::filesystem::path out =
      prepare_out_dir(args, "hapto-out/soft", {"soft_convergence.png", "soft_convergence.svg"});
  const engine::BeamDef base;
  std::vector<double> log_n, log_tet4, log_tet10, tet4, tet10;
  for (int n : cells) {
    engine::BeamDef def = base;
    def.resolution_m = base.height_m / n;
    def.nodes_per_element = engine::TetMesh::kLinear;
    tet4.push_back(engine::solve_cantilever(def).relative_error);
    def.nodes_per_element = engine::TetMesh::kQuadratic;
    tet10.push_back(engine::solve_cantilever(def).relative_error);
    log_n.push_back(std::log10(n));
    log_tet4.push_back(std::log10(std::abs(tet4.back())));
    log_tet10.push_back(std::log10(std::abs(tet10.back())));
  }
  lab::plot::PlotDef plot;
  plot.title = "Cantilever L/H = 10, nu = 0.3: error against Euler-Bernoulli";
  plot.x_label = "log10 (cells per height)";
  plot.y_label = "log10 |relative error|";
  plot.series = {{"tet4", log_n, log_tet4, {200, 30, 30}, false},
                 {"tet10", log_n, log_tet10, {30, 90, 200}, false}};
  const std::string png = (out / "soft_convergence.png").string();
  lab::plot::write_line_plot_png(png, plot);
  if (args.has("--json")) {
    Json j;
    j.begin_object();
    j.begin_array("cells_per_height");
    for (int n : cells) j.value(nullptr, n);
    j.end_array();
    j.begin_array("tet4_relative_error");
    for (double e : tet4) j.value(nullptr, e);
    j.end_array();
    j.begin_array("tet10_relative_error");
    for (double e : tet10) j.value(nullptr, e);
    j.end_array();
    j.value("png", png);
    j.end_object();
    std::cout << j.str() << "\n";
  } else {
    std::printf("cells per H   tet4 error   tet10 error\n");
    for (std::size_t k = 0; k < cells.size(); ++k)
      std::printf("%11d   %+9.3f %%   %+10.4f %%\n", cells[k], 100.0 * tet4[k], 100.0 * tet10[k]);
    std::printf("plot: %s\n", png.c_str());
  }
  return 0;
}

}  // namespace

int run_soft_command(const std::vector<std::string>& argv) {
  const std::string usage = "usage: hapto soft beam|indent|patch [flags]   (--help on each)\n";
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << usage;
    return argv.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "beam") return soft_beam(rest);
  if (argv[0] == "indent") return soft_indent(rest);
  if (argv[0] == "patch") return soft_patch(rest);
  if (argv[0] == "convergence") return soft_convergence(rest);
  throw UsageError("soft: unknown subcommand '" + argv[0] + "'\n" + usage);
}

}  // namespace hapto::cli
