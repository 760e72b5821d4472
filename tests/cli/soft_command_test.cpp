// soft_command_test.cpp: `hapto soft beam|indent|patch` run as a user runs them.
//
// Properties (parameters from std::mt19937 seeded 15: E log-uniform in 1 kPa..1 MPa, nu in
// 0.2..0.45, beam slenderness L/H in 10..40):
//   - beam --json prints one JSON object with the keys; euler_bernoulli_m is
//     F L^3 / (3 E I), I = W H^3 / 12, computed here from the flags; the tip deflection is
//     within 3 % of it at the default resolution, and relative_error is (tip - EB) / EB;
//   - indent --json (R 5..20 mm, D/R 0.02..0.1, a block of 20 sqrt(R D) at cells of
//     sqrt(R D): coarser than the defaults, to keep it under a second) has the keys;
//     hertz_n is 4/3 E / (1 - nu^2) sqrt(R) D^(3/2) computed here, the force is within 10 %
//     of it, and the contact radius is within a cell of sqrt(R D);
//   - patch --json (a drawn seed) has both keys at or below 1e-9 on jittered tet4 and tet10
//     meshes, each the worst of its element's figures; the same seed gives the same
//     figures, another seed other meshes and other figures;
//   - convergence --cells 1,2 --json writes a real PNG and reports the same errors as
//     `soft beam --resolution H/N` for each element; the tet4 error falls with N, and the
//     tet10 error is below the tet4 one at each N;
//   - each bad flag (a negative or zero size, nu >= 0.5, a non-number, an unknown flag, a
//     bad --element) is refused with the status other commands give a bad flag, a message
//     naming the flag, and nothing on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::Result;

std::mt19937& rng() {
  static std::mt19937 r(15);
  return r;
}
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }
double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }

// a number as a flag's value, exactly (17 significant digits read back to the same double)
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct Outcome {
  int status = -1;
  std::string out, err;
};

// hapto ARGS with stdout and stderr apart
Outcome run_soft(const std::string& args) {
  static const hapto_test::ScratchDir dir("soft_command");
  const std::filesystem::path out = dir.path / "stdout.txt";
  const Result r = hapto_test::run_stdout_to(args, out.string());
  return {r.status, hapto_test::read_whole_file(out), r.out};
}

// the one JSON object a command printed, its keys checked
nlohmann::json report(const Outcome& o, const std::vector<const char*>& keys) {
  EXPECT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out, nullptr, false);
  EXPECT_TRUE(j.is_object()) << o.out;
  if (!j.is_object()) return nlohmann::json::object();
  for (const char* key : keys) EXPECT_TRUE(j.contains(key)) << key << " in " << o.out;
  return j;
}

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

TEST(SoftCommand, BeamIsWithinThreePercentOfEulerBernoulliComputedHere) {
  const double e = log_uniform(1e3, 1e6), nu = uniform(0.2, 0.45);
  const double h = 0.01 * uniform(0.5, 2.0), w = h * uniform(0.5, 1.5);
  const double l = h * uniform(10.0, 40.0), f = log_uniform(1e-3, 1e-1);
  const Outcome o = run_soft("soft beam --json --length " + exact(l) + " --width " + exact(w) +
                             " --height " + exact(h) + " --youngs " + exact(e) + " --poisson " +
                             exact(nu) + " --load " + exact(f));
  const nlohmann::json j = report(o, {"tip_deflection_m", "euler_bernoulli_m", "relative_error",
                                      "elements", "nodes", "solve_ms"});
  const double eb = f * l * l * l / (3.0 * e * (w * h * h * h / 12.0));
  const double tip = number(j, "tip_deflection_m");
  EXPECT_NEAR(number(j, "euler_bernoulli_m"), eb, 1e-9 * eb);
  EXPECT_NEAR(number(j, "relative_error"), (tip - eb) / eb, 1e-8);
  EXPECT_LT(std::abs(tip - eb), 0.03 * eb) << "L/H " << l / h << " nu " << nu;
  EXPECT_TRUE(j["elements"].is_number_integer());
  EXPECT_TRUE(j["nodes"].is_number_integer());
  EXPECT_EQ(j["elements"].get<long long>() % 6, 0);  // each cell cut into 6 tets
  EXPECT_GT(j["nodes"].get<long long>(), j["elements"].get<long long>() / 6);
  EXPECT_GT(number(j, "solve_ms"), 0.0);
  RecordProperty("beam_relative_error", exact(number(j, "relative_error")));
}

TEST(SoftCommand, IndentIsWithinTenPercentOfHertzComputedHere) {
  const double e = log_uniform(1e3, 1e6), nu = uniform(0.2, 0.45);
  const double r = uniform(0.005, 0.02), d = r * uniform(0.02, 0.1), a = std::sqrt(r * d);
  const Outcome o = run_soft("soft indent --json --youngs " + exact(e) + " --poisson " + exact(nu) +
                             " --indenter-radius " + exact(r) + " --depth " + exact(d) +
                             " --block-size " + exact(20.0 * a) + " --resolution " + exact(a));
  const nlohmann::json j =
      report(o, {"force_n", "hertz_n", "relative_error", "contact_radius_m",
                 "hertz_contact_radius_m", "contact_nodes", "elements", "nodes", "solve_ms"});
  const double hertz = 4.0 / 3.0 * e / (1.0 - nu * nu) * std::sqrt(r) * std::pow(d, 1.5);
  const double force = number(j, "force_n");
  EXPECT_NEAR(number(j, "hertz_n"), hertz, 1e-9 * hertz);
  EXPECT_NEAR(number(j, "relative_error"), (force - hertz) / hertz, 1e-8);
  EXPECT_LT(std::abs(force - hertz), 0.10 * hertz) << "nu " << nu << " D/R " << d / r;
  EXPECT_NEAR(number(j, "hertz_contact_radius_m"), a, 1e-9 * a);
  EXPECT_NEAR(number(j, "contact_radius_m"), a, a);  // the outermost node in contact: a cell
  EXPECT_GT(j["contact_nodes"].get<long long>(), 0);
  EXPECT_EQ(j["elements"].get<long long>() % 6, 0);
  RecordProperty("indent_relative_error", exact(number(j, "relative_error")));
}

TEST(SoftCommand, PatchAndRotationAreAtMostOneInABillion) {
  const auto seed = std::uniform_int_distribution<long long>(0, 4294967295LL)(rng());
  const std::string cmd = "soft patch --json --seed " + std::to_string(seed);
  const Outcome o = run_soft(cmd);
  const nlohmann::json j =
      report(o, {"patch_max_rel_error", "rotation_max_rel_force", "tet4_patch_max_rel_error",
                 "tet10_patch_max_rel_error", "tet4_rotation_max_rel_force",
                 "tet10_rotation_max_rel_force", "seed", "trials"});
  const double patch = number(j, "patch_max_rel_error");
  const double rotation = number(j, "rotation_max_rel_force");
  EXPECT_LE(patch, 1e-9);
  EXPECT_LE(rotation, 1e-9);
  EXPECT_GE(patch, 0.0);
  EXPECT_GE(rotation, 0.0);
  EXPECT_EQ(patch, std::max(number(j, "tet4_patch_max_rel_error"),
                            number(j, "tet10_patch_max_rel_error")));
  EXPECT_EQ(rotation, std::max(number(j, "tet4_rotation_max_rel_force"),
                               number(j, "tet10_rotation_max_rel_force")));
  EXPECT_EQ(j["seed"].get<long long>(), seed);
  EXPECT_EQ(run_soft(cmd).out, o.out);  // seeded: the same draws
  const Outcome other = run_soft("soft patch --json --seed " + std::to_string(seed ^ 1));
  EXPECT_NE(other.out, o.out);
  RecordProperty("patch_max_rel_error", exact(patch));
  RecordProperty("rotation_max_rel_force", exact(rotation));
}

TEST(SoftCommand, ConvergencePlotsWhatTheBeamCommandGives) {
  const hapto_test::ScratchDir dir("soft_convergence");
  const Outcome o = run_soft("soft convergence --cells 1,2 --json --out " + dir.path.string());
  const nlohmann::json j =
      report(o, {"cells_per_height", "tet4_relative_error", "tet10_relative_error", "png"});
  ASSERT_EQ(j["cells_per_height"], nlohmann::json::array({1, 2}));
  const std::string png = hapto_test::read_whole_file(dir.path / "soft_convergence.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_TRUE(std::filesystem::exists(dir.path / "soft_convergence.svg"));
  for (std::size_t k = 0; k < 2; ++k) {
    const int n = static_cast<int>(k) + 1;
    for (const char* element : {"tet4", "tet10"}) {
      const nlohmann::json beam =
          report(run_soft("soft beam --json --element " + std::string(element) + " --resolution " +
                          exact(0.01 / n)),
                 {"relative_error"});
      EXPECT_EQ(number(beam, "relative_error"),
                j[std::string(element) + "_relative_error"][k].get<double>())
          << element << " N " << n;
    }
    EXPECT_LT(std::abs(j["tet10_relative_error"][k].get<double>()),
              std::abs(j["tet4_relative_error"][k].get<double>()));
  }
  EXPECT_LT(std::abs(j["tet4_relative_error"][1].get<double>()),
            std::abs(j["tet4_relative_error"][0].get<double>()));
}

TEST(SoftCommand, TheTextReportGivesEulerBernoulliAndTheElement) {
  const double l = uniform(0.05, 0.2);
  const Outcome o = run_soft("soft beam --element tet4 --length " + exact(l));
  EXPECT_EQ(o.status, 0) << o.err;
  // F L^3 / (3 E I) with BeamDef's defaults: F 0.01 N, E 100 kPa, W = H = 0.01 m
  char eb[64];
  std::snprintf(eb, sizeof eb, "Euler-Bernoulli %.6g m", 0.01 * l * l * l / (1e5 * 1e-8 / 4.0));
  EXPECT_NE(o.out.find(eb), std::string::npos) << eb << " in " << o.out;
  EXPECT_NE(o.out.find("tet4 elements"), std::string::npos) << o.out;
}

TEST(SoftCommand, EachSubcommandHasHelp) {
  for (const std::string sub : {"beam", "indent", "patch", "convergence"}) {
    const Outcome o = run_soft("soft " + sub + " --help");
    EXPECT_EQ(o.status, 0) << sub << "\n" << o.err;
    EXPECT_EQ(o.out.rfind("usage: hapto soft " + sub + " [flags]", 0), 0u) << o.out;
  }
}

TEST(SoftCommand, EveryBadFlagIsRefusedNamingTheFlag) {
  // what another command gives a bad flag's value
  const Outcome other = run_soft("touch --mesh icosphere:2 --sphere-radius abc");
  ASSERT_NE(other.status, 0);
  EXPECT_EQ(other.status, 2);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"soft beam --length -0.1", "--length"},
      {"soft beam --width 0", "--width"},
      {"soft beam --height -1e-3", "--height"},
      {"soft beam --youngs -5", "--youngs"},
      {"soft beam --poisson 0.5", "--poisson"},
      {"soft beam --poisson 0.7", "--poisson"},
      {"soft beam --load 0", "--load"},
      {"soft beam --youngs abc", "--youngs"},
      {"soft beam --length 0.1m", "--length"},
      {"soft beam --poisson nan", "--poisson"},
      {"soft beam --resolution -0.001", "--resolution"},
      {"soft beam --resolution 1e-6", "--resolution"},  // 10^12 cells: refused, not tried
      {"soft beam --length 100", "--resolution"},       // 80,000 cells of H/2: refused, not tried
      {"soft beam --element tet7", "--element"},
      {"soft beam --lenght 0.1", "--lenght"},
      {"soft indent --depth 0.02", "--depth"},  // not less than R (0.01)
      {"soft indent --depth -1e-4", "--depth"},
      {"soft indent --indenter-radius 0", "--indenter-radius"},
      {"soft indent --block-size 0.001", "--block-size"},  // not twice sqrt(R D)
      {"soft indent --block-size -1", "--block-size"},
      {"soft indent --resolution 1e-5", "--resolution"},  // hours: refused, not tried
      {"soft indent --poisson 0.5", "--poisson"},
      {"soft indent --youngs 1e3Pa", "--youngs"},
      {"soft indent --radius 0.01", "--radius"},
      {"soft patch --seed -1", "--seed"},
      {"soft patch --seed 4294967296", "--seed"},
      {"soft patch --seed x", "--seed"},
      {"soft patch --trials 0", "--trials"},
      {"soft patch --length 1", "--length"},
      {"soft convergence --cells 0,1", "--cells"},
      {"soft convergence --cells 2", "--cells"},
      {"soft convergence --cells 1,,2", "--cells"},
      {"soft convergence --cells 1,9", "--cells"},
      {"soft beam --json=1", "--json"},
      {"soft bend", "bend"},
  };
  for (const auto& [args, flag] : cases) {
    const Outcome o = run_soft(args);
    EXPECT_EQ(o.status, other.status) << args << "\n" << o.err;
    EXPECT_NE(o.err.find(flag), std::string::npos) << args << "\n" << o.err;
    EXPECT_EQ(o.err.rfind("hapto: ", 0), 0u) << args << "\n" << o.err;
    EXPECT_EQ(o.out, "") << args;
  }
}

}  // namespace
