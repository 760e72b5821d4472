// main.cpp: the hapto command-line program.
//
// Exit status: 0 ok, 1 the figure is not available (or a replay differs), 2 bad command
// line, 3 bad input file or device, 4 the system failed (an output the disk refused, a
// closed stdout, no EGL display, an unexpected error).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/capture_command.hpp"
#include "cli/device_commands.hpp"
#include "cli/eval_commands.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/palpate_command.hpp"
#include "cli/passivity_command.hpp"
#include "cli/run_command.hpp"
#include "cli/scene_commands.hpp"
#include "cli/soft_command.hpp"
#include "cli/touch_command.hpp"
#include "cli/view_command.hpp"
#include "hapto/core/yaml_reader.hpp"

namespace {

const char* kUsage =
    "usage: hapto [COMMAND] [flags]\n"
    "\n"
    "commands:\n"
    "  run [SCENE]     the main job: a scene (default: the embedded scenes/default.yaml)\n"
    "                  on the dual-rate engine, into hapto-out/run (also with no command)\n"
    "  replay FILE     play a recording back through the engine, compare bit for bit\n"
    "  evaluate        the paper's whole evaluation: the device report of the embedded\n"
    "                  default model and the three section V experiments on the simulated\n"
    "                  device, into hapto-out/ (--quick, --json)\n"
    "  device report   workspace, kinematics checks, gravity models, capability\n"
    "  device fk       forward kinematics for joint angles\n"
    "  device ik       inverse kinematics for a position\n"
    "  experiment gravity|static|tracking   one of the paper's experiments on a device\n"
    "                  (`eval` is its old, deprecated name)\n"
    "  touch           press into a sphere-like mesh and slide: does it feel right?\n"
    "  scene check     validate a scene file and say what it would load\n"
    "  capture         headless frames of a scene (PNG, and MP4 with ffmpeg)\n"
    "  view [SCENE]    the scene live in a window; --device pointer: the mouse moves the tool\n"
    "  passivity       largest stable and passive wall K, the bounds, PC; sweep: maps\n"
    "  soft beam|indent|patch   the soft-body FEM against elasticity theory: a cantilever,\n"
    "                  Hertz indentation, the patch test and rigid rotation (--json);\n"
    "                  soft convergence: the beam's error against the cell size, plotted\n"
    "  palpate SCENE --object NAME   press a soft organ on a grid: a force map (PNG, CSV)\n"
    "                  and its stiffest point, where a stiff inclusion lies\n"
    "\n"
    "Every command takes --help; commands that report figures take --json.\n";

int run_command(const std::vector<std::string>& words) {
  try {
    if (!words.empty() && (words[0] == "--help" || words[0] == "-h" || words[0] == "help")) {
      std::cout << kUsage;
      return 0;
    }
    if (words.empty() || words[0].rfind("--", 0) == 0) return hapto::cli::run_run_command(words);
    const std::vector<std::string> rest(words.begin() + 1, words.end());
    if (words[0] == "run") return hapto::cli::run_run_command(rest);
    if (words[0] == "replay") return hapto::cli::run_replay_command(rest);
    if (words[0] == "evaluate") return hapto::cli::run_evaluate_command(rest);
    if (words[0] == "device") return hapto::cli::run_device_command(rest);
    if (words[0] == "experiment") return hapto::cli::run_experiment_command(rest);
    if (words[0] == "eval") {
      std::cerr << "hapto: warning: 'hapto eval' is deprecated, use 'hapto experiment' (same "
                   "flags and outputs)\n";
      return hapto::cli::run_experiment_command(rest, "eval");
    }
    if (words[0] == "touch") return hapto::cli::run_touch_command(rest);
    if (words[0] == "passivity") return hapto::cli::run_passivity_command(rest);
    if (words[0] == "scene") return hapto::cli::run_scene_command(rest);
    if (words[0] == "capture") return hapto::cli::run_capture_command(rest);
    if (words[0] == "view") return hapto::cli::run_view_command(rest);
    if (words[0] == "soft") return hapto::cli::run_soft_command(rest);
    if (words[0] == "palpate") return hapto::cli::run_palpate_command(rest);
    std::cerr << "hapto: unknown command '" << words[0] << "'\n\n" << kUsage;
    return 2;
  } catch (const hapto::cli::UsageError& e) {
    std::cerr << "hapto: " << e.what() << "\n";
    return 2;
  } catch (const hapto::InputError& e) {
    std::cerr << "hapto: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "hapto: error: " << e.what() << "\n";
    return 4;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int status = run_command(std::vector<std::string>(argv + 1, argv + argc));
  // what a command printed must reach stdout: a full disk or a closed pipe is an error
  std::cout.flush();
  errno = 0;
  // (not closed: the iostreams flush it once more at exit)
  const bool written = std::fflush(stdout) == 0 && std::ferror(stdout) == 0 && std::cout.good();
  const int err = errno;  // of this flush; an earlier failed write leaves none
  if (written) return status;
  std::fprintf(stderr, "hapto: cannot write to stdout%s%s: what was printed is lost\n",
               err != 0 ? ": " : "", err != 0 ? std::strerror(err) : "");
  return status == 0 || status == 1 ? 4 : status;
}
