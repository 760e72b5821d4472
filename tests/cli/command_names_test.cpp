// command_names_test.cpp: `hapto evaluate` (the paper's whole evaluation) and
// `hapto experiment` (one experiment) under their names, and the old spelling `hapto eval`.
//
// Properties: the new name runs the experiment and says nothing about deprecation; the old
// name prints exactly one deprecation line on stderr and otherwise the same stdout, exit
// status and files; bad input is refused alike under both names, each message naming the
// word the user typed.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_hapto.hpp"

namespace {

using hapto_test::Result;
using hapto_test::run;
using hapto_test::run_stdout_to;

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// the file names in a folder
std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

// the lines of a text that mention "deprecated"
int deprecation_lines(const std::string& text) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find("deprecated") != std::string::npos) ++n;
  return n;
}

struct Outcome {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

Outcome run_split(const std::string& args, const fs::path& stdout_file) {
  const Result r = run_stdout_to(args, stdout_file.string());
  return {r.status, read_text(stdout_file), r.out};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(CommandNames, ExperimentRunsOneExperimentAndEvalIsTheSameWithAWarning) {
  const fs::path tmp = fresh_dir("hapto_command_names");
  // the same output folder for both (the second with --force), so the JSON's out_dir agrees
  const fs::path out = tmp / "gravity";
  const Outcome now = run_split("experiment gravity --quick --json --out " + out.string(),
                                tmp / "experiment.stdout");
  ASSERT_EQ(now.status, 0) << now.out << now.err;
  EXPECT_EQ(now.out.front(), '{') << now.out;
  EXPECT_NE(now.out.find("mean_residual_n"), std::string::npos) << now.out;
  EXPECT_EQ(deprecation_lines(now.err), 0) << now.err;
  const std::set<std::string> written = files_in(out);
  EXPECT_TRUE(written.count("summary.json")) << out;
  EXPECT_TRUE(written.count("fig10_gravity_response.png")) << out;

  const Outcome old =
      run_split("eval gravity --quick --json --force --out " + out.string(), tmp / "eval.stdout");
  EXPECT_EQ(old.status, now.status) << old.err;
  EXPECT_EQ(old.out, now.out);  // the simulated device is deterministic
  EXPECT_EQ(files_in(out), written);
  EXPECT_EQ(deprecation_lines(old.err), 1) << old.err;
  EXPECT_NE(old.err.find("'hapto experiment'"), std::string::npos) << old.err;
  // one line: the warning and nothing else on stderr
  EXPECT_EQ(old.err.find('\n'), old.err.size() - 1) << old.err;
  fs::remove_all(tmp);
}

TEST(CommandNames, BothSpellingsRefuseAnUnknownExperimentNamingTheWordTyped) {
  for (const char* word : {"experiment", "eval"}) {
    const Result r = run(std::string(word) + " nonsense");
    EXPECT_EQ(r.status, 2) << word << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string(word) + ": unknown experiment 'nonsense'"), std::string::npos)
        << r.out;
    const Result bare = run(word);
    EXPECT_EQ(bare.status, 2) << word;
    EXPECT_NE(bare.out.find(std::string("usage: hapto ") + word + " gravity|static|tracking"),
              std::string::npos)
        << bare.out;
  }
  EXPECT_EQ(deprecation_lines(run("experiment nonsense").out), 0);
  EXPECT_EQ(deprecation_lines(run("eval nonsense").out), 1);
}

TEST(CommandNames, HelpNamesEachCommand) {
  const Result top = run("--help");
  ASSERT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("  evaluate "), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("  experiment gravity|static|tracking"), std::string::npos) << top.out;
  for (const char* cmd : {"evaluate", "experiment gravity", "eval gravity"}) {
    const Result r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string("usage: hapto ") + cmd + " [flags]"), std::string::npos)
        << r.out;
  }
}

}  // namespace

namespace {

// the scene key `colour` (now `color`): `scene check` and `run` print the parser's warning
TEST(OldSpellings, SceneCheckAndRunWarnOfColour) {
  const std::string old_file =
      std::string(HAPTO_SOURCE_DIR) + "/fuzz/corpus/fuzz_scene/default_old_spelling_colour.yaml";
  const std::string warning = "objects[0].display.colour: 'colour' is the old spelling of 'color'";
  const Result check = run("scene check " + old_file);
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_NE(check.out.find(old_file + ":"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find(warning), std::string::npos) << check.out;
  const Result now = run("scene check " + std::string(HAPTO_SOURCE_DIR) + "/scenes/default.yaml");
  EXPECT_EQ(now.status, 0) << now.out;
  EXPECT_EQ(now.out.find("old spelling"), std::string::npos) << now.out;
  const fs::path out = fresh_dir("hapto_old_colour_run");
  const Result r =
      run("run " + old_file + " --duration 0.2 --no-frames --force --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(warning), std::string::npos) << r.out;
  fs::remove_all(out);
}

}  // namespace
