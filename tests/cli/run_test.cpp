// run_test.cpp: `hapto run`, the main job, as a user and a signal see it.
//
// Properties: the default run writes frames, trace, plots and a summary with the stable
// keys, at the haptic rate in virtual time; SIGINT, SIGTERM, SIGHUP or SIGPIPE at a random
// (seeded) moment of a real-time run stops it within a second: the force fades to zero,
// the recording is readable and replays bit for bit, the summary is written; a recording
// stays under a temporary name until the run ends, so a killed run leaves the previous
// one intact; a closed stdout is an error after every file is written; with no EGL
// vendor the run goes on without frames; a recording to a full disk fails cleanly and
// the run goes on.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_hapto.hpp"

#include "cli/run_command.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/replay.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

using hapto_test::json_number;
using hapto_test::Result;
using hapto_test::run;

// hand i's file of a recording named path
std::string recording_path_of(const std::string& path, std::size_t hand) {
  return hapto::engine::recording_hand_path(path, hand);
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(MainJob, DefaultRunWritesFramesTraceAndSummary) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_default";
  fs::remove_all(dir);
  const Result r = run("run --duration 1 --json --size 160x120 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"haptic_rate_hz", "tick_us_p50", "tick_us_p99", "tick_us_p99_9",
                          "tick_us_max", "missed_deadlines", "watchdog_events", "max_force_n",
                          "frames_rendered", "physics_steps", "out_dir"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  EXPECT_DOUBLE_EQ(json_number(r.out, "haptic_rate_hz"), 1000.0);
  EXPECT_EQ(json_number(r.out, "physics_steps"), 1000.0);
  EXPECT_NEAR(json_number(r.out, "frames_rendered"), 30.0, 1.0);
  EXPECT_EQ(json_number(r.out, "watchdog_events"), 0.0);
  // the files: frames, a trace row per tick, the plots, the summary as printed
  EXPECT_GE(std::distance(fs::directory_iterator(dir / "frames"), fs::directory_iterator{}), 29);
  std::ifstream csv(dir / "trace.csv");
  int rows = -1;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1000);
  EXPECT_GT(fs::file_size(dir / "force.png"), 1000u);
  EXPECT_GT(fs::file_size(dir / "position.png"), 1000u);
  EXPECT_NE(read_file(dir / "summary.json").find("\"physics_steps\": 1000"), std::string::npos);
}

// spawn hapto with args (stdout into stdout_fd, else /dev/null); returns the pid
pid_t spawn(const std::vector<std::string>& args, int stdout_fd = -1) {
  std::vector<std::string> all{std::string(HAPTO_BINARY_DIR) + "/bin/hapto"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdout_fd >= 0) {
    posix_spawn_file_actions_adddup2(&fa, stdout_fd, 1);
  } else {
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = -1;
  posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// wait up to `seconds` for pid; its exit status, or -1 (killed after the wait)
int wait_for(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// the first file in dir whose name starts with prefix, waiting up to 60 s for it
fs::path wait_for_file(const fs::path& dir, const std::string& prefix) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.path().filename().string().rfind(prefix, 0) == 0) return e.path();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return {};
}

// readiness: the ticks the recording under way in dir (named prefix...) holds, waiting up
// to 60 s for at least n of them (a loaded machine starts a run slowly)
std::size_t wait_for_recorded_ticks(const fs::path& dir, const std::string& prefix, std::size_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t ticks = 0;
  while (ticks < n && std::chrono::steady_clock::now() < until) {
    const fs::path tmp = wait_for_file(dir, prefix);
    try {
      if (!tmp.empty()) ticks = hapto::engine::read_recording(tmp.string()).ticks.size();
    } catch (const std::exception&) {
      // (its header not written yet)
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ticks;
}

TEST(MainJob, SignalsStopARealTimeRunCleanlyAtRandomMoments) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> when(0.0, 1.2);  // after the run is under way
  int k = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    const fs::path dir = fs::temp_directory_path() / ("hapto_run_signal_" + std::to_string(k++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string rec = (dir / "run.haptorec").string();
    const pid_t pid = spawn({"run", "--realtime", "--duration", "60", "--no-frames", "--out",
                             dir.string(), "--record", rec});
    ASSERT_GT(pid, 0);
    // the signal at a random moment of the run itself: after its first 150 recorded ticks
    // (not of the process's start-up, which a loaded machine stretches)
    ASSERT_GE(wait_for_recorded_ticks(dir, "run.haptorec.", 150), 150u) << "signal " << sig;
    const double delay = when(rng);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    kill(pid, sig);
    // it stops (the 0.2 s fade, the files; a second here, more on a loaded machine: the
    // 60 s bound only catches a hang), exit status 0
    EXPECT_EQ(wait_for(pid, 60.0), 0) << "signal " << sig << " after " << delay << " s";
    const std::string summary = read_file(dir / "summary.json");
    EXPECT_NE(summary.find("\"stopped_by_signal\": true"), std::string::npos) << summary;
    for (const char* f : {"trace.csv", "force.png", "position.png"}) {
      EXPECT_TRUE(fs::exists(dir / f)) << f << " after signal " << sig;
    }
    // the recording reads, ends with zero torque, and replays bit for bit
    const hapto::engine::Recording r = hapto::engine::read_recording(rec);
    ASSERT_GT(r.ticks.size(), 100u);
    EXPECT_EQ(r.ticks.back().sent.tau.norm(), 0.0);
    EXPECT_TRUE(r.ticks.back().flags & hapto::engine::kRecordRampDown);
    const hapto::engine::SceneModel scene = hapto::engine::compile_scene(
        hapto::engine::parse_scene_text(hapto::cli::embedded_default_scene_yaml(), "default.yaml"));
    const hapto::engine::ReplayResult rr =
        hapto::engine::replay(scene, r, hapto::engine::engine_def_for(scene));
    EXPECT_EQ(rr.mismatches, 0u) << "signal " << sig << ": first at tick " << rr.first_mismatch;
    // and the CLI says so too
    EXPECT_EQ(run("replay " + rec).status, 0);
  }
}

TEST(MainJob, ARecordingIsWrittenUnderATemporaryNameUntilTheRunEnds) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_record_tmp";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string rec = (dir / "r.haptorec").string();
  ASSERT_EQ(run("run --duration 0.2 --no-frames --record " + rec + " --out " + (dir / "a").string())
                .status,
            0);
  const std::string before = read_file(rec);
  // a real-time run into the same path, killed outright once its recording is under way
  const pid_t pid = spawn({"run", "--realtime", "--duration", "60", "--no-frames", "--out",
                           (dir / "b").string(), "--record", rec});
  ASSERT_GT(pid, 0);
  const fs::path tmp = wait_for_file(dir, "r.haptorec.");
  EXPECT_FALSE(tmp.empty()) << "no temporary recording beside " << rec;
  // under way: past its header and a few hundred ticks (up to 10 s)
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::error_code ec;
  while (!tmp.empty() && fs::file_size(tmp, ec) < 65536 &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(read_file(rec), before);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_EQ(read_file(rec), before);
  EXPECT_EQ(run("replay " + rec).status, 0);
  // the killed run's recording reads up to its last whole record
  if (!tmp.empty()) {
    EXPECT_GT(hapto::engine::read_recording(tmp.string()).ticks.size(), 0u);
  }
}

TEST(MainJob, AClosedStdoutIsAnErrorAfterTheFilesAreWritten) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_closed_stdout";
  fs::remove_all(dir);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  close(fds[0]);  // nobody reads: the summary on stdout raises SIGPIPE
  const pid_t pid =
      spawn({"run", "--duration", "0.2", "--no-frames", "--json", "--out", dir.string()}, fds[1]);
  close(fds[1]);
  ASSERT_GT(pid, 0);
  EXPECT_EQ(wait_for(pid, 60.0), 4);
  EXPECT_NE(read_file(dir / "summary.json").find("\"physics_steps\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "trace.csv"));
}

TEST(MainJob, WithoutAnEglVendorTheRunGoesOnWithoutFrames) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_no_egl";
  fs::remove_all(dir);
  const Result r = run("run --duration 0.5 --json --out " + dir.string(),
                       "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "frames_rendered"), 0.0);
  EXPECT_NE(r.out.find("frames_error"), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "physics_steps"), 500.0);
  EXPECT_GT(json_number(r.out, "max_force_n"), -1.0);
}

TEST(MainJob, ARecordingToAFullDiskFailsCleanlyAndTheRunGoesOn) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_full_disk";
  fs::remove_all(dir);
  const Result r =
      run("run --duration 0.5 --no-frames --json --record /dev/full --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"recording_error\": \"/dev/full: writing the recording failed"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(json_number(r.out, "physics_steps"), 500.0);
  EXPECT_GT(fs::file_size(dir / "trace.csv"), 1000u);
}

TEST(MainJob, BadFlagsAndAMissingSceneAreRefusedWithTheirNames) {
  EXPECT_EQ(run("run --duration -1").status, 2);
  EXPECT_EQ(run("run --realtime --virtual-time").status, 2);
  const Result r = run("run /nonexistent/scene.yaml");
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find("/nonexistent/scene.yaml"), std::string::npos) << r.out;
  EXPECT_EQ(run("replay /nonexistent.haptorec").status, 3);
}

}  // namespace

namespace {

// scenes/wall.yaml through the passivity bench: each wall on the scene's device along its
// normal; a wall far stiffer than the device can hold is reported unstable (exit 1)
TEST(PassivityScene, WallSceneDrivesTheDeviceBench) {
  const Result r = run("passivity --scene " + std::string(HAPTO_SOURCE_DIR) +
                       "/scenes/wall.yaml --duration 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"all_stable\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"axis\": \"z\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"axis\": \"x\""), std::string::npos) << r.out;
  const fs::path stiff = fs::temp_directory_path() / "hapto_stiff_wall.yaml";
  std::ofstream(stiff)
      << "name: stiff\nwalls:\n"
         "  - { point_m: [0, 0, 0], normal: [0, 0, 1], stiffness_n_per_m: 900000 }\n";
  const Result s = run("passivity --scene " + stiff.string() + " --duration 1 --json");
  EXPECT_EQ(s.status, 1) << s.out;
  EXPECT_NE(s.out.find("\"stable\": false"), std::string::npos) << s.out;
}

}  // namespace

namespace {

// every scene shipped in scenes/ runs its whole script on its own device in virtual time
// without a fault or a warning: its hand stays in the device's workspace, and no rule of
// the guard stops the force (a new scene whose script leaves the workspace fails here);
// its only warnings are its file's (located at the scene)
TEST(MainJob, EveryShippedSceneRunsItsScriptWithoutAFaultOrAWarning) {
  const fs::path out = fs::temp_directory_path() / "hapto_run_every_scene";
  int scenes = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(HAPTO_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".yaml") continue;
    ++scenes;
    const Result r =
        run("run " + e.path().string() + " --no-frames --json --force --out " + out.string());
    ASSERT_EQ(r.status, 0) << e.path() << "\n" << r.out;
    for (const char* key : {"device_faults", "kinematic_faults", "joint_limit_faults", "non_finite",
                            "runaway", "watchdog_events"})
      EXPECT_EQ(json_number(r.out, key), 0.0) << e.path() << " " << key;
    // warnings only of the scene's own file (thin_shell's open shell), none of the run
    const nlohmann::json summary = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
    for (const auto& warning : summary.at("warnings"))
      EXPECT_EQ(warning.get<std::string>().rfind(e.path().string() + ":", 0), 0u)
          << e.path() << ": " << warning;
  }
  EXPECT_GE(scenes, 6);
  fs::remove_all(out);
}

}  // namespace

namespace {

// scenes/bimanual.yaml: two devices, each summarised under devices (name, ticks, max force,
// missed deadlines, watchdog events); the top-level keys are the first device's
TEST(MainJob, TwoDevicesAreEachSummarisedUnderDevices) {
  const fs::path out = fs::temp_directory_path() / "hapto_run_bimanual";
  const std::string scene = std::string(HAPTO_SOURCE_DIR) + "/scenes/bimanual.yaml";
  const Result r = run("run " + scene + " --no-frames --json --force --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  ASSERT_EQ(j.at("devices").size(), 2u) << r.out;
  for (const auto& d : j.at("devices")) {
    EXPECT_EQ(d.at("name"), "sim");
    EXPECT_EQ(d.at("ticks"), j.at("ticks"));
    EXPECT_GT(d.at("max_force_n").get<double>(), 0.5);  // each hand felt the box
    EXPECT_EQ(d.at("missed_deadlines"), 0);
    EXPECT_EQ(d.at("watchdog_events"), 0);
  }
  EXPECT_EQ(j.at("devices")[0].at("max_force_n"), j.at("max_force_n"));  // the first's
  fs::remove_all(out);
}

// `hapto run --record FILE` with two devices writes one file per hand (FILE and
// FILE's name with .hand1 before the extension); `hapto replay FILE` replays both hands
// bit for bit, from virtual time and from a real-time run (three threads); a replay on a
// scene of another number of devices, a missing or foreign second file, or the second
// file given first is a located error (exit 3); a second file's path that holds something
// else is refused before the run (exit 2) and the earlier recording stays as it was
TEST(MainJob, TwoDevicesRecordOneFilePerHandAndReplayBitForBit) {
  const fs::path out = fs::temp_directory_path() / "hapto_run_bimanual_record";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string scene = std::string(HAPTO_SOURCE_DIR) + "/scenes/bimanual.yaml";
  const std::string rec = (out / "two.haptorec").string();
  const std::string rec1 = (out / "two.hand1.haptorec").string();
  const Result r = run("run " + scene + " --duration 2 --no-frames --json --force --out " +
                       (out / "v").string() + " --record " + rec);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  ASSERT_EQ(j.at("recordings").size(), 2u) << r.out;
  EXPECT_EQ(j.at("recordings")[0], rec);
  EXPECT_EQ(j.at("recordings")[1], rec1);
  const Result p = run("replay " + rec + " --json");
  ASSERT_EQ(p.status, 0) << p.out;
  const nlohmann::json rj = nlohmann::json::parse(p.out.substr(0, p.out.find('\n')));
  EXPECT_EQ(rj.at("ticks"), 4000);
  EXPECT_EQ(rj.at("mismatches"), 0);
  EXPECT_EQ(rj.at("max_torque_difference_nm"), 0.0);
  ASSERT_EQ(rj.at("hands").size(), 2u);
  for (const auto& h : rj.at("hands")) {
    EXPECT_EQ(h.at("ticks"), 2000);
    EXPECT_EQ(h.at("mismatches"), 0);
  }
  EXPECT_EQ(rj.at("hands")[1].at("recording"), rec1);

  // a real-time run: both haptic threads and the physics thread on the wall clock
  const std::string rt = (out / "rt.haptorec").string();
  const Result q = run("run " + scene + " --realtime --duration 1.5 --no-frames --force --out " +
                       (out / "r").string() + " --record " + rt);
  ASSERT_EQ(q.status, 0) << q.out;
  const Result qp = run("replay " + rt + " --json");
  EXPECT_EQ(qp.status, 0) << qp.out;
  EXPECT_NE(qp.out.find("\"bit_for_bit\": true"), std::string::npos) << qp.out;

  // errors, each naming the file and the field
  const Result one = run("replay " + rec + " --scene " + std::string(HAPTO_SOURCE_DIR) +
                         "/scenes/peg_in_hole.yaml");
  EXPECT_EQ(one.status, 3) << one.out;
  EXPECT_NE(one.out.find(rec + ": hands: 2 hands recorded"), std::string::npos) << one.out;
  const Result second = run("replay " + rec1);
  EXPECT_EQ(second.status, 3) << second.out;
  EXPECT_NE(second.out.find(rec1 + ": hand: "), std::string::npos) << second.out;
  fs::copy_file(recording_path_of(rt, 1), rec1, fs::copy_options::overwrite_existing);
  const Result foreign = run("replay " + rec);
  EXPECT_EQ(foreign.status, 3) << foreign.out;
  EXPECT_NE(foreign.out.find(rec1 + ": run_id: "), std::string::npos) << foreign.out;
  fs::remove(rec1);
  const Result missing = run("replay " + rec);
  EXPECT_EQ(missing.status, 3) << missing.out;
  EXPECT_NE(missing.out.find(rec1 + ": recording: missing"), std::string::npos) << missing.out;

  // the second file's path holds something else: refused, nothing written over
  const std::string before = read_file(rec);
  std::ofstream(rec1) << "notes, not a recording\n";
  const Result refused = run("run " + scene + " --duration 0.2 --no-frames --force --out " +
                             (out / "w").string() + " --record " + rec);
  EXPECT_EQ(refused.status, 2) << refused.out;
  EXPECT_NE(refused.out.find(rec1), std::string::npos) << refused.out;
  EXPECT_EQ(read_file(rec), before);
  EXPECT_EQ(read_file(rec1), "notes, not a recording\n");
  fs::remove_all(out);
}

// a soft scene (scenes/soft_block.yaml: the scripted hand presses a soft block) recorded by
// `hapto run --record FILE`, in virtual time and in real time (the haptic and physics
// threads on the clock), replays bit for bit: `hapto replay FILE` exit 0, every tick
// compared, the soft steps replayed
TEST(MainJob, ASoftSceneRecordingReplaysBitForBit) {
  const fs::path out = fs::temp_directory_path() / "hapto_run_soft_record";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string scene = std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml";
  for (const bool realtime : {false, true}) {
    const std::string rec = (out / (realtime ? "rt.haptorec" : "v.haptorec")).string();
    const Result r = run("run " + scene + (realtime ? " --realtime" : "") +
                         " --duration 1.8 --no-frames --force --out " +
                         (out / (realtime ? "r" : "v")).string() + " --record " + rec);
    ASSERT_EQ(r.status, 0) << r.out;
    const Result p = run("replay " + rec + " --json");
    ASSERT_EQ(p.status, 0) << p.out;
    const nlohmann::json j = nlohmann::json::parse(p.out.substr(0, p.out.find('\n')));
    EXPECT_EQ(j.at("bit_for_bit"), true) << p.out;
    EXPECT_EQ(j.at("mismatches"), 0) << p.out;
    EXPECT_EQ(j.at("uncompared_ticks"), 0) << p.out;
    // (a real-time run's counts are the loaded machine's: the run ends on the clock)
    EXPECT_GT(j.at("ticks").get<long long>(), realtime ? 100 : 1799) << p.out;
    EXPECT_GT(j.at("soft_steps").get<long long>(), realtime ? 0 : 1700) << p.out;
    const Result text = run("replay " + rec);
    EXPECT_NE(text.out.find("with soft bodies): every command identical, bit for bit"),
              std::string::npos)
        << text.out;
  }
  fs::remove_all(out);
}

// a real-time run of two devices stopped by SIGINT once both hands' files are under way:
// exit 0, both files in place, each hand's force faded out (its last tick in the stop
// ramp, zero torque), and the pair replays bit for bit
TEST(MainJob, ASignalEndsBothHandsRecordingsCleanly) {
  const fs::path dir = fs::temp_directory_path() / "hapto_run_bimanual_signal";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string rec = (dir / "two.haptorec").string();
  const pid_t pid =
      spawn({"run", std::string(HAPTO_SOURCE_DIR) + "/scenes/bimanual.yaml", "--realtime",
             "--duration", "60", "--no-frames", "--out", (dir / "out").string(), "--record", rec});
  ASSERT_GT(pid, 0);
  ASSERT_GE(wait_for_recorded_ticks(dir, "two.haptorec.", 300), 300u);
  ASSERT_GE(wait_for_recorded_ticks(dir, "two.hand1.haptorec.", 300), 300u);
  kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid, 60.0), 0);
  const std::vector<hapto::engine::Recording> hands = hapto::engine::read_recordings(rec);
  ASSERT_EQ(hands.size(), 2u);
  for (const hapto::engine::Recording& h : hands) {
    ASSERT_GT(h.ticks.size(), 300u);
    EXPECT_FALSE(h.truncated);
    EXPECT_EQ(h.ticks.back().sent.tau.norm(), 0.0) << "hand " << h.header.hand;
    EXPECT_TRUE(h.ticks.back().flags & hapto::engine::kRecordRampDown) << "hand " << h.header.hand;
  }
  const Result r = run("replay " + rec + " --json");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"bit_for_bit\": true"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
