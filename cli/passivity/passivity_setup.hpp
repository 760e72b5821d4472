// passivity_setup.hpp: what the modes of `hapto passivity` share: the flags, the
// configuration read from them (Setup), and the JSON, plot and --out helpers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "hapto/lab/passivity_sim.hpp"
#include "hapto/lab/plot.hpp"

namespace hapto::cli::passivity {

namespace pv = lab::passivity;
namespace plot = lab::plot;
using plot::Rgb;
using plot::Series;

constexpr Rgb kBlue{33, 102, 172}, kRed{178, 24, 43}, kBlack{20, 20, 20}, kGreen{27, 120, 55},
    kPurple{118, 42, 131}, kOrange{230, 120, 20};

// every flag of `hapto passivity`, and the summary its --help prints
std::vector<FlagSpec> flag_specs();
extern const char* const kSummary;

// --estimator: backward, lowpass:HZ or window:N
pv::EstimatorDef parse_estimator(const std::string& s);

// the configuration shared by every mode
struct Setup {
  pv::AxisPlantDef plant;
  pv::RenderDef render;
  pv::ContactRunDef run;
  int threads = 2;
};

// need_plant: --mass and --damping are required (the 1-DOF modes)
Setup parse_setup(const Args& a, bool need_plant);

// ---- output helpers

void plant_json(Json& j, const pv::AxisPlantDef& p);
void render_json(Json& j, const pv::RenderDef& r);
// every n-th point, so a plot has at most about 4000
Series thin(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
            Rgb colour, bool dashed = false);
// --out's folder, created if it is not there
std::filesystem::path prepare(const std::string& dir);
// one number through a printf format
std::string fmt(const char* f, double v);
// summary.json into --out, and the JSON on stdout with --json (true: it was printed)
bool emit_summary(const Args& a, const Json& j);

}  // namespace hapto::cli::passivity
