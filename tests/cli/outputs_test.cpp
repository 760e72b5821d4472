// outputs_test.cpp: what hapto writes never destroys what the user has.
//
// Properties: the recording never replaces the scene or another output, however the path
// is spelled (a symlink, `..`); an --out folder with files in it is refused unless
// --force, which removes hapto's own earlier outputs (no old frame is left among the new)
// and nothing else; the default folder is reused run after run the same way; a file at the
// --record path is replaced only when it is a recording; output the disk refuses on stdout
// is an error (exit 4), for every command.
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/json.hpp"
#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using hapto_test::Result;
using hapto_test::run;

const std::string kScene = std::string(HAPTO_SOURCE_DIR) + "/scenes/default.yaml";

fs::path scratch(const std::string& name) {
  return hapto_test::fresh_scratch_dir("outputs_" + name);
}
using hapto_test::read_whole_file;

// the frame_*.png files in dir
long count_frames(const fs::path& dir) {
  long n = 0;
  if (!fs::exists(dir)) return 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    n += e.path().filename().string().rfind("frame_", 0) == 0 ? 1 : 0;
  }
  return n;
}

// a short run without frames: fast, and every file but frames/
const std::string kShort = "run --duration 0.2 --no-frames ";

TEST(Outputs, TheRecordingNeverReplacesTheSceneOrAnotherOutput) {
  const fs::path dir = scratch("record");
  fs::copy_file(kScene, dir / "w2.yaml");
  fs::create_symlink(dir / "w2.yaml", dir / "alias.yaml");
  const std::string scene = read_whole_file(dir / "w2.yaml");
  for (const fs::path& rec : {dir / "w2.yaml", dir / "alias.yaml", dir / "." / "w2.yaml"}) {
    const Result r = run(kShort + (dir / "w2.yaml").string() + " --record " + rec.string() +
                         " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << rec << "\n" << r.out;
    EXPECT_NE(r.out.find("--record"), std::string::npos) << r.out;
    EXPECT_EQ(read_whole_file(dir / "w2.yaml"), scene);
  }
  // into the run's own files, spelled directly or through `..`
  for (const char* name : {"summary.json", "trace.csv", "force.png"}) {
    const fs::path out = dir / (std::string("o_") + name);
    for (const fs::path& rec : {out / name, out / ".." / out.filename() / name}) {
      const Result r = run(kShort + "--record " + rec.string() + " --out " + out.string());
      EXPECT_EQ(r.status, 2) << rec << "\n" << r.out;
      EXPECT_NE(r.out.find("--record"), std::string::npos) << r.out;
    }
  }
  // the --out folder itself: refused before anything is created
  const fs::path same = dir / "o_same";
  const Result s = run(kShort + "--record " + same.string() + " --out " + same.string());
  EXPECT_EQ(s.status, 2) << s.out;
  EXPECT_NE(s.out.find("--record"), std::string::npos) << s.out;
  EXPECT_FALSE(fs::exists(same));
  // a scene named like an output, inside the folder: --force does not remove it
  const fs::path o = dir / "o_scene";
  fs::create_directories(o);
  fs::copy_file(kScene, o / "summary.json");
  const Result r = run(kShort + (o / "summary.json").string() + " --force --out " + o.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  EXPECT_EQ(read_whole_file(o / "summary.json"), scene);
}

TEST(Outputs, ForceNeverRemovesAMeshTheSceneReads) {
  // the scene's mesh sits in what would be the run's frames/ folder
  const fs::path dir = scratch("asset");
  fs::create_directories(dir / "out" / "frames");
  fs::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/open_box.obj",
                dir / "out" / "frames" / "part.obj");
  std::ofstream(dir / "scene.yaml")
      << "objects:\n  - name: part\n    mesh: out/frames/part.obj\n    scale: 0.01\n";
  const Result r =
      run(kShort + (dir / "scene.yaml").string() + " --force --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("part.obj"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "frames" / "part.obj"));
}

TEST(Outputs, AnOutFolderWithFilesIsRefusedUnlessForce) {
  const fs::path dir = scratch("nonempty");
  std::ofstream(dir / "trace.csv") << "the user's own trace\n";
  std::ofstream(dir / "notes.txt") << "the user's notes\n";
  std::ofstream(dir / "summary.json.tmp") << "the user's, though named like a temporary\n";
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "frames" / "frame_000099.png") << "an old frame";
  for (const std::string& cmd :
       {kShort, "capture " + kScene + " --frames 2 --size 32x32 ", std::string("evaluate --quick "),
        std::string("device report "), std::string("eval gravity --quick "),
        std::string("passivity --mass 1 --damping 1 --duration 0.1 ")}) {
    const Result r = run(cmd + "--out " + dir.string());
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
    EXPECT_EQ(read_whole_file(dir / "trace.csv"), "the user's own trace\n");
    EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000099.png"));
  }
  // --force: hapto's own names are replaced, the old frame is gone, the notes stay
  const Result r = run("run --duration 0.2 --size 32x32 --force --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(read_whole_file(dir / "trace.csv").rfind("t_s,", 0), 0u);
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000099.png"));
  EXPECT_EQ(count_frames(dir / "frames"), hapto_test::json_number(r.out, "frames_rendered"));
  EXPECT_EQ(read_whole_file(dir / "notes.txt"), "the user's notes\n");
  EXPECT_EQ(read_whole_file(dir / "summary.json.tmp"),
            "the user's, though named like a temporary\n");
}

TEST(Outputs, TheDefaultFolderIsReusedRunAfterRunWithoutMixing) {
  const fs::path cwd = scratch("default");
  const std::string in_cwd = "cd " + cwd.string() + " &&";
  Result r = run("run --duration 1 --size 32x32 --json", in_cwd);
  ASSERT_EQ(r.status, 0) << r.out;
  const fs::path out = cwd / "hapto-out" / "run";
  EXPECT_EQ(count_frames(out / "frames"), hapto_test::json_number(r.out, "frames_rendered"));
  std::ofstream(out / "notes.txt") << "kept\n";
  r = run("run --duration 0.3 --size 32x32 --json", in_cwd);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(count_frames(out / "frames"), hapto_test::json_number(r.out, "frames_rendered"));
  EXPECT_LT(count_frames(out / "frames"), 15);
  EXPECT_EQ(read_whole_file(out / "notes.txt"), "kept\n");
  // capture's default folder too
  for (int k = 0; k < 2; ++k) {
    r = run("capture " + kScene + " --frames " + std::to_string(3 - k) + " --size 32x32", in_cwd);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  EXPECT_EQ(count_frames(cwd / "hapto-out" / "capture"), 2);
}

TEST(Outputs, AFileAtTheRecordPathIsReplacedOnlyWhenItIsARecording) {
  const fs::path dir = scratch("record_path");
  std::ofstream(dir / "notes.txt") << "not a recording\n";
  Result r =
      run(kShort + "--record " + (dir / "notes.txt").string() + " --out " + (dir / "a").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--record"), std::string::npos) << r.out;
  EXPECT_EQ(read_whole_file(dir / "notes.txt"), "not a recording\n");
  const std::string rec = (dir / "run.haptorec").string();
  for (const char* out : {"b", "c"}) {
    r = run(kShort + "--record " + rec + " --out " + (dir / out).string());
    ASSERT_EQ(r.status, 0) << r.out;
  }
  EXPECT_EQ(run("replay " + rec).status, 0);
}

TEST(Outputs, StdoutTheDiskRefusesIsAnErrorForEveryCommand) {
  const fs::path dir = scratch("full");
  const std::string rec = (dir / "r.haptorec").string();
  ASSERT_EQ(run(kShort + "--record " + rec + " --out " + (dir / "first").string()).status, 0);
  for (const std::string& cmd :
       {std::string("device report --json"), std::string("device report"),
        std::string("device fk --alpha 0.1,0.2,0.3 --json"), "scene check --json " + kScene,
        std::string("touch --mesh icosphere:3 --sphere-radius 0.05 --ticks 200 --json"),
        "replay --json " + rec, kShort + "--json --out " + (dir / "run").string(),
        kShort + "--out " + (dir / "run_text").string(), std::string("--help")}) {
    const Result r = hapto_test::run_stdout_to(cmd, "/dev/full");
    EXPECT_EQ(r.status, 4) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("stdout"), std::string::npos) << cmd << "\n" << r.out;
  }
  // the run's own files are all there
  EXPECT_NE(read_whole_file(dir / "run" / "summary.json").find("\"physics_steps\""),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "run" / "trace.csv"));
}

// the report writer: what it writes is JSON a real parser (nlohmann's) reads back to the
// very values written, whatever the strings hold
const std::string kAwkward = std::string("quote \" backslash \\ slash / tab \t newline \n") +
                             "bell \a nul-free C0 \x01\x1f DEL \x7f UTF-8 é ß 日本 🙂 end";

TEST(Outputs, JsonStringsRoundTripThroughAParser) {
  std::string every_c0;
  for (char c = 1; c < 0x20; ++c) every_c0 += c;
  hapto::cli::Json j;
  j.begin_object()
      .value("awkward", kAwkward)
      .value(kAwkward.c_str(), "a key as awkward")
      .value("c0", every_c0);
  j.begin_array("list").value(nullptr, kAwkward).value(nullptr, "").end_array().end_object();
  const std::string text = j.str();
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;  // one line: one object per line
  const nlohmann::ordered_json v = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(v.at("awkward").get<std::string>(), kAwkward);
  EXPECT_EQ(v.at(kAwkward).get<std::string>(), "a key as awkward");
  EXPECT_EQ(v.at("c0").get<std::string>(), every_c0);
  EXPECT_EQ(v.at("list").at(0).get<std::string>(), kAwkward);
  // keys in the order written
  std::vector<std::string> keys;
  for (const auto& [key, member] : v.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"awkward", kAwkward, "c0", "list"}));
}

TEST(Outputs, JsonNumbersAndBytesThatAreNotUtf8StillParse) {
  hapto::cli::Json j;
  j.begin_object()
      .value("nan", std::numeric_limits<double>::quiet_NaN())
      .value("inf", -std::numeric_limits<double>::infinity())
      .value("third", 1.0 / 3.0)
      .value("tiny", 1.25e-300)
      .value("big", 6.02214076e23)
      .value("whole", 1000.0)
      .value("count", 1LL << 53)
      .value("negative", -7)
      .value("yes", true)
      .value("latin1", std::string("caf\xe9 \xff"))
      .value("vector", Eigen::Vector3d(1.5, -2.0, 0.1))
      .value("matrix", Eigen::Matrix3d::Identity().eval())
      .end_object();
  const std::string text = j.str();
  const nlohmann::json v = nlohmann::json::parse(text);
  EXPECT_TRUE(v.at("nan").is_null()) << text;
  EXPECT_TRUE(v.at("inf").is_null()) << text;
  EXPECT_NEAR(v.at("third").get<double>(), 1.0 / 3.0, 1e-10);
  EXPECT_NEAR(v.at("tiny").get<double>() / 1.25e-300, 1.0, 1e-9);
  EXPECT_NEAR(v.at("big").get<double>() / 6.02214076e23, 1.0, 1e-9);
  EXPECT_EQ(v.at("whole").get<double>(), 1000.0);
  EXPECT_EQ(v.at("count").get<long long>(), 1LL << 53);  // integers exact, not via a double
  EXPECT_EQ(v.at("negative").get<int>(), -7);
  EXPECT_TRUE(v.at("yes").get<bool>());
  EXPECT_EQ(v.at("latin1").get<std::string>(), "caf\xef\xbf\xbd \xef\xbf\xbd");  // U+FFFD
  EXPECT_EQ(v.at("vector"), nlohmann::json::parse("[1.5, -2, 0.1]"));
  EXPECT_EQ(v.at("matrix"), nlohmann::json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"));
  // the layout the reports and their tests read: ": " after a key, ", " between items
  EXPECT_NE(text.find("\"yes\": true, \"latin1\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"matrix\": [[1.0, 0.0, 0.0], [0.0"), std::string::npos) << text;
}

TEST(Outputs, JsonRefusesAMalformedDocument) {
  hapto::cli::Json open;
  open.begin_object().value("a", 1);
  EXPECT_THROW((void)open.str(), std::logic_error);  // an object still open
  hapto::cli::Json keyless;
  keyless.begin_object();
  EXPECT_THROW(keyless.value(nullptr, 1), std::logic_error);
  hapto::cli::Json closed;
  EXPECT_THROW(closed.end_array(), std::logic_error);
  hapto::cli::Json embedded;
  embedded.begin_object().embed("inner", "{\"k\": [1, 2]}").end_object();
  EXPECT_EQ(embedded.str(), "{\"inner\": {\"k\": [1, 2]}}");
  EXPECT_ANY_THROW(hapto::cli::Json().begin_object().embed("inner", "{\"k\": ").end_object());
}

// a word for sh -c, whatever it holds
std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

TEST(Outputs, EveryReportParsesAndCarriesAwkwardPathsUnchanged) {
  // a folder name with quotes, a backslash, a tab, a newline and UTF-8 in it
  const fs::path dir = scratch("awkward") / "o'ut \"q\" \\ \t\n é日本";
  fs::create_directories(dir);
  fs::copy_file(kScene, dir / "scene.yaml");
  const std::string scene = (dir / "scene.yaml").string();
  const std::string rec = (dir / "r.haptorec").string();
  const std::string run_dir = (dir / "run").string();
  const std::vector<std::string> commands = {
      "run --duration 0.2 --no-frames --json --record " + shell_quoted(rec) + " --out " +
          shell_quoted(run_dir),
      "replay --json " + shell_quoted(rec),
      "scene check --json " + shell_quoted(scene),
      "scene check --json " + shell_quoted((dir / "missing.yaml").string()),
      "device report --json",
      "device fk --alpha 0.1,0.2,0.3 --json",
      "device fk --alpha 100,100,100 --json",
      "device ik --position 0.05,0.01,0.02 --json",
      "device ik --position 1,0,0 --json",
      "touch --mesh icosphere:3 --sphere-radius 0.05 --ticks 200 --json",
      "eval tracking --quick --json",
      "evaluate --quick --json --out " + shell_quoted((dir / "evaluate").string()),
      "passivity --mass 1 --damping 1 --duration 0.1 --json --out " +
          shell_quoted((dir / "passivity").string()),
      "capture " + shell_quoted(scene) + " --frames 2 --size 32x32 --json --out " +
          shell_quoted((dir / "capture").string()),
  };
  const fs::path stdout_file = dir.parent_path() / "stdout.json";
  for (const std::string& cmd : commands) {
    const Result r = hapto_test::run_stdout_to(cmd, shell_quoted(stdout_file.string()));
    EXPECT_LE(r.status, 3) << cmd << "\n" << r.out;
    const std::string text = read_whole_file(stdout_file);
    // one object on one line
    ASSERT_FALSE(text.empty()) << cmd << "\n" << r.out;
    EXPECT_EQ(text.find('\n'), text.size() - 1) << cmd << "\n" << text;
    nlohmann::ordered_json v;
    ASSERT_NO_THROW(v = nlohmann::ordered_json::parse(text)) << cmd << "\n" << text;
    EXPECT_TRUE(v.is_object()) << cmd;
    if (v.contains("out_dir")) {
      EXPECT_EQ(v["out_dir"].get<std::string>().rfind(dir.string(), 0), 0u) << cmd;
    }
    if (cmd.rfind("scene check", 0) == 0) {
      EXPECT_EQ(v.at("scene").get<std::string>().rfind(dir.string(), 0), 0u) << text;
    }
  }
  // the files the commands wrote parse too, and name the folder as it is spelled
  for (const fs::path& file :
       {dir / "run" / "summary.json", dir / "passivity" / "summary.json",
        dir / "evaluate" / "summary.json", dir / "evaluate" / "eval-gravity" / "summary.json",
        dir / "evaluate" / "device-report" / "report.json"}) {
    nlohmann::json v;
    ASSERT_NO_THROW(v = nlohmann::json::parse(read_whole_file(file))) << file;
    if (v.contains("out_dir")) {
      EXPECT_EQ(v.at("out_dir").get<std::string>(), file.parent_path().string());
    }
  }
  const nlohmann::json summary =
      nlohmann::json::parse(read_whole_file(dir / "run" / "summary.json"));
  EXPECT_EQ(summary.at("out_dir").get<std::string>(), run_dir);
}

}  // namespace
