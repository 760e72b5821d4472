// flags_test.cpp: hostile command lines and inputs, and the exit status each one gets.
//
// Properties: a flag value that is not wholly a number in its range (wrapped integers,
// trailing junk, extra list items, absurd magnitudes, mirroring scales) is refused with
// exit 2 naming the flag; user errors never give 4: a flag naming something unusable
// (an --out that cannot be created, a camera the scene lacks, a device without the
// fixture's sensor) is 2, an input that cannot be used (a serial port that does not open,
// a bad recording, named with its field) is 3; no EGL display to render with is the system
// (4); a recording without ticks compares nothing and says so with exit 1.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

#include "hapto/engine/haptics/recording.hpp"

namespace {

namespace fs = std::filesystem;

using hapto_test::Result;
using hapto_test::run;

const std::string kScene = std::string(HAPTO_SOURCE_DIR) + "/scenes/default.yaml";
const std::string kMesh = std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/fandisk.obj";

fs::path scratch(const std::string& name) { return hapto_test::fresh_scratch_dir("flags_" + name); }

// refused at once: a value let through would start a run, which the timeout cuts (124)
void expect_refused(const std::string& args, const std::string& flag, int status = 2) {
  const Result r = run(args, "timeout 30");
  EXPECT_EQ(r.status, status) << args << "\n" << r.out;
  EXPECT_NE(r.out.find(flag), std::string::npos) << args << "\n" << r.out;
  EXPECT_EQ(r.out.find("null"), std::string::npos) << args << "\n" << r.out;
}

TEST(Flags, NonsenseValuesAreRefusedNamingTheFlag) {
  const std::string touch = "touch --mesh icosphere:3 --sphere-radius 0.05 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {touch + "--ticks 4294967297", "--ticks"},      // wrapped to 1 by a cast
      {touch + "--ticks 2000abc", "--ticks"},         // trailing junk
      {touch + "--ticks 1e3", "--ticks"},             // not an integer's spelling
      {touch + "--ticks 2000 --ticks 5", "--ticks"},  // given twice
      {"touch --mesh icosphere:abc --sphere-radius 0.05", "--mesh"},
      {"touch --mesh icosphere:3x --sphere-radius 0.05", "--mesh"},
      {"touch --mesh icosphere: --sphere-radius 0.05", "--mesh"},
      {touch + "--stiffness 1e300", "--stiffness"},
      {touch + "--depth 1e-300", "--depth"},
      {"touch --mesh " + kMesh + " --sphere-radius 0.05 --scale -1", "--scale"},
      {"touch --mesh " + kMesh + " --sphere-radius 0.05 --scale 1e300", "--scale"},
      {"device fk --alpha 0.1,0.1,0.1,99", "--alpha"},
      {"device fk --alpha 0.1,0.1,0.1,", "--alpha"},
      {"device fk --alpha 0.1,,0.1", "--alpha"},
      {"device fk '--alpha= 0.1,0.1,0.1'", "--alpha"},  // leading blank
      {"device fk --alpha 0.1,0.1,1e300", "--alpha"},
      {"device fk --alpha 0.1,0.1,nan", "--alpha"},
      {"device fk --alpha 0.1,0.1,0.1 --wrist 0,0,0,0", "--wrist"},
      {"device ik --position 0.05,0.01,1e300", "--position"},
      {"capture " + kScene + " --size 640x480junk", "--size"},
      {"capture " + kScene + " --size 640x", "--size"},
      {"capture " + kScene + " --size 4294967936x480", "--size"},
      {"capture " + kScene + " --fps 1e-300", "--fps"},
      {"capture " + kScene + " --frames 4294967297", "--frames"},
      {"capture " + kScene + " --frames 2.5", "--frames"},
      {"run --duration 1e-300 --no-frames", "--duration"},
      {"run --duration 1 --size 64x48junk", "--size"},
      {"passivity --mass 1 --damping 1 --threads 4294967298", "--threads"},
      {"passivity --mass 1 --damping 1 --delay 4294967297", "--delay"},
      {"passivity --mass 1 --damping 1 --delay -1", "--delay"},
      {"passivity --mass 1e300 --damping 1", "--mass"},
      {"passivity --mass 1 --damping 1 --period 1e-300", "--period"},
      {"passivity --mass 1 --damping 1 --hand 1,2,3,4", "--hand"},
      {"passivity --mass 1 --damping 1 --estimator 'lowpass: 50'", "--estimator"},
      {"passivity --mass 1 --damping 1 --estimator window:4294967298", "--estimator"},
      {"passivity sweep --mass 1 --damping 1 --k-count 4294967298", "--k-count"},
  };
  for (const auto& [args, flag] : cases) expect_refused(args, flag);
}

// the flag parser (CLI11 under hapto's messages): both spellings of a value, a negative
// number as the next word, the refusals and their wording, --help anywhere
TEST(Flags, AValueIsReadTheSameWithOrWithoutTheEqualsSign) {
  const Result spaced = run("device fk --alpha -0.1,0.2,0.3 --wrist 0.1,0.2,0.3 --json");
  const Result joined = run("device fk --alpha=-0.1,0.2,0.3 --wrist=0.1,0.2,0.3 --json");
  ASSERT_EQ(spaced.status, 0) << spaced.out;
  EXPECT_EQ(joined.status, 0) << joined.out;
  EXPECT_EQ(joined.out, spaced.out);
  // another value gives another answer: the value was read, not dropped
  const Result other = run("device fk --alpha=0.1,0.2,0.3 --wrist 0.1,0.2,0.3 --json");
  ASSERT_EQ(other.status, 0) << other.out;
  EXPECT_NE(other.out, spaced.out);
}

TEST(Flags, UnknownMissingRepeatedAndStrayWordsAreRefusedAsBefore) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"device fk --alpah 0.1,0.2,0.3",
       "device fk: unknown flag '--alpah' (did you mean '--alpha'?)"},
      {"device fk --alpah=0.1,0.2,0.3",
       "device fk: unknown flag '--alpah' (did you mean '--alpha'?)"},
      {"device fk --alpha 0.1,0.2,0.3 ---json",
       "device fk: unknown flag '---json' (did you mean '--json'?)"},
      {"device fk --alpha 0.1,0.2,0.3 -- --json", "device fk: unknown flag '--'"},
      {"device fk --alpha", "--alpha: needs a value A1,A2,A3"},
      {"device fk --alpha=", "--alpha: needs a value A1,A2,A3"},
      {"device fk --alpha 0.1,0.2,0.3 --json=1", "--json: takes no value"},
      {"device fk --alpha 0.1,0.2,0.3 --json --json", "--json: given twice"},
      {"device fk --alpha 0.1,0.2,0.3 --alpha=0.1,0.2,0.3", "--alpha: given twice"},
      {"device fk --alpha 0.1,0.2,0.3 stray", "device fk: unexpected argument 'stray'"},
      {"device fk --alpha 0.1,0.2,0.3 -x", "device fk: unexpected argument '-x'"},
      {"scene check " + kScene + " " + kScene, "scene check: unexpected argument '" + kScene},
      {"touch --help --bogus", "touch: unknown flag '--bogus'"},
      {"touch --help=1", "--help: takes no value"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = run(args, "timeout 30");
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("hapto: " + message), std::string::npos) << args << "\n" << r.out;
  }
}

TEST(Flags, HelpMayStandAnywhereAndListsEveryFlag) {
  for (const char* args : {"device fk --help", "device fk --alpha 0.1,0.2,0.3 -h"}) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("usage: hapto device fk [flags]", 0), 0u) << r.out;
    for (const char* flag : {"--alpha A1,A2,A3", "--wrist", "--json", "--help"})
      EXPECT_NE(r.out.find(flag), std::string::npos) << flag << "\n" << r.out;
  }
}

TEST(ExitStatus, AnOutFolderThatCannotBeCreatedIsACommandLineError) {
  const fs::path dir = scratch("unwritable");
  std::ofstream(dir / "file") << "a file, not a folder\n";
  const std::string out = " --out " + (dir / "file" / "sub").string();
  expect_refused("run --duration 0.1 --no-frames" + out, "--out");
  expect_refused("capture " + kScene + " --frames 1" + out, "--out");
  expect_refused("evaluate --quick" + out, "--out");
  expect_refused("device report" + out, "--out");
  expect_refused("eval gravity --quick" + out, "--out");
}

TEST(ExitStatus, ACameraTheSceneLacksIsACommandLineError) {
  const Result r =
      run("capture " + kScene + " --frames 1 --camera nope --out " + scratch("camera").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--camera"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nope"), std::string::npos) << r.out;
}

TEST(ExitStatus, NoEglDisplayToRenderWithIsASystemFailure) {
  const Result r = run("capture " + kScene + " --frames 1 --out " + scratch("no_egl").string(),
                       "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  EXPECT_EQ(r.status, 4) << r.out;
  EXPECT_NE(r.out.find("EGL"), std::string::npos) << r.out;
}

TEST(ExitStatus, ASerialPortThatDoesNotOpenIsABadInput) {
  for (const char* cmd : {"run --duration 1 --no-frames --out ", "eval gravity --quick --out "}) {
    const std::string args =
        std::string(cmd) + scratch("serial").string() + " --device serial:/nonexistent/tty";
    expect_refused(args, "serial:/nonexistent/tty", 3);
  }
}

TEST(ExitStatus, AnExperimentOnADeviceWithoutTheFixtureIsACommandLineError) {
  // a real pseudo-terminal: the serial device opens, but it has no force sensor
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string pts = ptsname(master);
  const Result r = run("eval gravity --quick --device serial:" + pts);
  close(master);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("force sensor"), std::string::npos) << r.out;
}

// a recording with this header and no records, through the real Recorder
std::string recording(const fs::path& dir, const std::string& name,
                      const hapto::engine::RecordingHeader& h) {
  const std::string path = (dir / name).string();
  hapto::engine::Recorder rec(path, h);
  EXPECT_TRUE(rec.close()) << rec.error();
  return path;
}

TEST(ExitStatus, ABadRecordingIsABadInputNamingTheFileAndTheField) {
  const fs::path dir = scratch("recordings");
  std::ofstream(dir / "hello.haptorec") << "hello";
  expect_refused("replay " + (dir / "hello.haptorec").string(),
                 (dir / "hello.haptorec").string() + ": ", 3);
  expect_refused("replay " + (dir / "none.haptorec").string(), "none.haptorec", 3);
  hapto::engine::RecordingHeader h;
  h.scene = kScene;
  h.haptic_rate_hz = 0.0;
  const std::string zero_rate = recording(dir, "zero_rate.haptorec", h);
  expect_refused("replay " + zero_rate, zero_rate + ": haptic_rate_hz: ", 3);
  h.haptic_rate_hz = 1000.0;
  h.physics_step_s = std::nan("");
  const std::string nan_step = recording(dir, "nan_step.haptorec", h);
  expect_refused("replay " + nan_step, nan_step + ": physics_step_s: ", 3);
  // cut inside the header
  const std::string good = recording(dir, "cut.haptorec", hapto::engine::RecordingHeader{});
  fs::resize_file(good, 20);
  expect_refused("replay " + good, good + ": ", 3);
}

TEST(Replay, ARecordingWithoutTicksComparesNothingAndSaysSo) {
  hapto::engine::RecordingHeader h;
  h.scene = kScene;
  const std::string empty = recording(scratch("empty"), "empty.haptorec", h);
  Result r = run("replay " + empty + " --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("\"ticks\": 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"bit_for_bit\": false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"compared\": false"), std::string::npos) << r.out;
  r = run("replay " + empty);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("nothing was compared"), std::string::npos) << r.out;
}

}  // namespace
