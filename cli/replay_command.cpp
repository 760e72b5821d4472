// replay_command.cpp: `hapto replay FILE`: a recording through the engine, bit for bit.
#include <filesystem>
#include <iostream>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/run_command.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/engine/runtime/replay.hpp"

namespace hapto::cli {

int run_replay_command(const std::vector<std::string>& argv) {
  Args args("replay", argv,
            {{"--scene", "FILE", "the scene (default: the one named in the recording)"},
             {"--json", "", "print one JSON object on stdout"}},
            1);
  if (args.help()) {
    std::cout << args.usage(
        "hapto replay FILE: plays a recording (hapto run --record FILE) back through the\n"
        "engine in virtual time and compares every command with the recorded one, bit for\n"
        "bit. A run of several devices recorded one file per hand (FILE, FILE's name with\n"
        ".hand1, .hand2... before its extension): all hands replay together from FILE.\n"
        "Soft bodies step in the recorded order and each tick feels the surface it felt.\n"
        "Exit status 0 when all match, 1 when any differs or there was nothing to\n"
        "compare (a recording without ticks).");
    return 0;
  }
  if (args.positional().empty()) throw UsageError("replay: which recording? (hapto replay FILE)");
  // the first hand's file, and each other hand's beside it (a run of several devices)
  const std::string path = args.positional()[0];
  const std::vector<engine::Recording> hands = engine::read_recordings(path);
  const engine::Recording& rec = hands.front();
  // the scene: as given, else the recording's (the embedded default when it is not a file)
  const std::string scene_file = args.text("--scene", rec.header.scene);
  const bool embedded = !args.has("--scene") && rec.header.scene == "scenes/default.yaml" &&
                        !std::filesystem::exists(scene_file);
  const engine::SceneModel scene =
      embedded ? engine::compile_scene(engine::parse_scene_text(embedded_default_scene_yaml(),
                                                                "scenes/default.yaml (embedded)"))
               : engine::load_scene(scene_file);
  const std::size_t scene_hands = 1 + scene.def.more_hands.size();
  if (hands.size() != scene_hands) {
    throw InputError(path, 0, 0, "hands",
                     std::to_string(hands.size()) + " hands recorded, the scene " + scene_file +
                         " has " + std::to_string(scene_hands) +
                         " devices: replay it on the scene it was recorded on");
  }
  const engine::ReplayResult r = engine::replay(scene, hands, engine::engine_def_for(scene));
  bool truncated = false;
  for (const engine::Recording& h : hands) truncated = truncated || h.truncated;
  // a recording without ticks matches nothing: it is never reported as identical
  const bool compared = r.ticks > 0;
  const bool identical = compared && r.mismatches == 0;
  Json j;
  j.begin_object();
  j.value("recording", path);
  j.value("scene", scene_file);
  j.value("device", rec.header.device);
  j.value("ticks", static_cast<long long>(r.ticks));
  j.value("physics_steps", static_cast<long long>(r.steps));
  j.value("soft_steps", static_cast<long long>(r.soft_steps));
  j.value("mismatches", static_cast<long long>(r.mismatches));
  j.value("first_mismatch_tick", static_cast<long long>(r.first_mismatch));
  j.value("max_torque_difference_nm", r.max_torque_difference);
  j.value("max_force_difference_n", r.max_force_difference);
  j.value("uncompared_ticks", static_cast<long long>(r.uncompared));
  j.value("truncated", truncated);
  // each hand's stream (one for a run of one device)
  j.begin_array("hands");
  for (std::size_t i = 0; i < hands.size(); ++i) {
    const engine::ReplayHandResult& h = r.hands[i];
    j.begin_object();
    j.value("recording", engine::recording_hand_path(path, i));
    j.value("device", hands[i].header.device);
    j.value("ticks", static_cast<long long>(h.ticks));
    j.value("recorded_ticks", static_cast<long long>(hands[i].ticks.size()));
    j.value("uncompared_ticks", static_cast<long long>(h.uncompared));
    j.value("mismatches", static_cast<long long>(h.mismatches));
    j.value("first_mismatch_tick", static_cast<long long>(h.first_mismatch));
    j.value("max_torque_difference_nm", h.max_torque_difference);
    j.value("max_force_difference_n", h.max_force_difference);
    j.end_object();
  }
  j.end_array();
  j.value("compared", compared);
  j.value("bit_for_bit", identical);
  j.end_object();
  if (args.has("--json")) {
    std::cout << j.str() << "\n";
  } else {
    std::cout << "hapto replay: " << r.ticks << " ticks"
              << (hands.size() > 1 ? " of " + std::to_string(hands.size()) + " hands" : "") << ", "
              << r.steps << " physics steps"
              << (r.soft_steps > 0 ? " (" + std::to_string(r.soft_steps) + " with soft bodies)"
                                   : std::string())
              << ": "
              << (!compared ? "no ticks in the recording: nothing was compared"
                  : r.mismatches == 0
                      ? "every command identical, bit for bit"
                      : std::to_string(r.mismatches) + " commands differ (first at tick " +
                            std::to_string(r.first_mismatch) +
                            (hands.size() > 1 ? " of hand " + std::to_string(r.first_mismatch_hand)
                                              : std::string()) +
                            ")")
              << (truncated ? " (the recording was cut short)" : "")
              << (r.uncompared > 0 ? "; " + std::to_string(r.uncompared) +
                                         " ticks past the last step every file holds were "
                                         "not compared"
                                   : std::string())
              << "\n";
  }
  return identical ? 0 : 1;
}

}  // namespace hapto::cli
