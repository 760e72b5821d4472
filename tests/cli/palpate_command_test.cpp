// palpate_command_test.cpp: `hapto palpate` run as a user runs it.
//
// Properties (scenes/palpation.yaml, a coarse 3 x 3 grid without the refinement, to keep it
// short; tests/lab/palpation_test.cpp finds the tumour on the full grid):
//   - --json prints one object with the keys: stiffest_point_m (x, y, z), a 3 x 3
//     force_map_n whose largest entry is max_force_n at stiffest_point_m, grid_spacing_m,
//     duration_s; the points pressed have a force and those off the upper surface none;
//   - force_map.png is a real PNG and force_map.csv has a header and one row per grid point,
//     with the forces of the JSON map;
//   - a rigid object, an unknown one, a bad --grid and a missing SCENE are refused naming
//     the flag, before anything is written.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::Result;
using hapto_test::run;

const std::string kScene = std::string(HAPTO_SOURCE_DIR) + "/scenes/palpation.yaml";

TEST(PalpateCommand, WritesTheMapAndPrintsTheStiffestPoint) {
  hapto_test::ScratchDir dir("hapto_palpate_cli");
  const std::string out = (dir.path / "out").string();
  const Result r = run("palpate " + kScene + " --object liver --grid 3 --no-refine --json --out " +
                       out + " 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["stiffest_point_m"].size(), 3u);
  ASSERT_EQ(j["force_map_n"].size(), 3u);
  EXPECT_GT(j["grid_spacing_m"].get<double>(), 0.02);  // 3 cells over a 9 cm lobe
  EXPECT_GT(j["duration_s"].get<double>(), 1.0);
  // the largest entry of the map is the stiffest point's force, at a pressed point
  double largest = 0.0;
  int pressed = 0;
  for (const auto& row : j["force_map_n"]) {
    ASSERT_EQ(row.size(), 3u);
    for (const auto& f : row) {
      largest = std::max(largest, f.get<double>());
      pressed += f.get<double>() > 0.05 ? 1 : 0;
    }
  }
  EXPECT_EQ(pressed, j["points_pressed"].get<int>());
  EXPECT_GE(pressed, 4);
  EXPECT_DOUBLE_EQ(largest, j["max_force_n"].get<double>());
  EXPECT_GT(j["stiffest_point_m"][2].get<double>(), 0.0);  // on the lobe, above the table

  // the picture and the table
  const std::string png = hapto_test::read_whole_file(dir.path / "out" / "force_map.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  std::istringstream csv(hapto_test::read_whole_file(dir.path / "out" / "force_map.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("ix,iy,x_m,y_m,z_m,on_upper_surface,force_n", 0), 0u) << line;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 9u) << line;
    const int ix = std::stoi(cells[0]), iy = std::stoi(cells[1]);
    EXPECT_NEAR(std::stod(cells[6]), j["force_map_n"][iy][ix].get<double>(), 1e-5) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 9);
}

TEST(PalpateCommand, RefusesWhatItCannotPalpateBeforeWritingAnything) {
  hapto_test::ScratchDir dir("hapto_palpate_cli_bad");
  const std::string out = (dir.path / "out").string();
  struct Case {
    std::string args, says;
    int status;
  };
  const std::vector<Case> cases = {
      {"palpate " + kScene + " --object table", "--object: 'table' is not a soft object", 3},
      {"palpate " + kScene + " --object spleen", "soft: liver", 3},
      {"palpate " + kScene + " --object liver --grid 1", "--grid", 2},
      {"palpate " + kScene + " --object liver --depth -1", "--depth", 2},
      {"palpate --object liver", "SCENE is required", 2},
      {"palpate " + kScene, "--object NAME is required", 2},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args + " --out " + out);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
