// report_files.hpp: files written by `hapto device report --out DIR`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "hapto/core/output_files.hpp"
#include "hapto/device/model/model.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::cli {

using hapto::write_file_atomic;  // (hapto/core/output_files.hpp)

// a run's summary, OUT_DIR/summary.json, written atomically; the error's message, or ""
// when written (a run that ended keeps its figures on stdout even when the disk is full)
std::string write_summary_json(const std::string& out_dir, const std::string& json);

// a and b are the same file however spelled ("..", symlinks, hard links); paths compared
// by identity, never by spelling
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);
// p is dir itself or inside it (by identity, as same_file)
bool within(const std::filesystem::path& p, const std::filesystem::path& dir);

// --force: what a command with --out takes to write into a folder that has files in it
inline const FlagSpec kForceFlag{"--force", "",
                                 "replace hapto's own earlier outputs in a non-empty --out"};

// The --out folder of a command (fallback when --out is not given), ready to write into,
// created when missing. Outputs never overwrite what the user has: a folder with files in
// it is refused (UsageError naming --out) unless --force is given or the folder is the
// default; then the command's own earlier outputs in it (`own`: names of files or folders,
// `*` matching any characters, e.g. "frame_*.png") are removed first, and nothing else.
// An input of the command (`inputs`) among those outputs is refused.
std::filesystem::path prepare_out_dir(const Args& args, const std::string& fallback,
                                      const std::vector<std::string>& own,
                                      const std::vector<std::string>& inputs = {});

// the files a scene was read from: the scene file (when there is one) and its meshes and
// textures, as inputs for prepare_out_dir
std::vector<std::string> scene_inputs(const engine::SceneModel& scene, bool from_file);

// trajectory.csv, fig6_reference_torques.png, fig7_point_mass_torques.png,
// fig8_torque_error.png and report.json in dir (created if missing)
void write_device_report_files(const std::string& dir, const device::DeviceModel& model,
                               const lab::DeviceReport& rep);

}  // namespace hapto::cli
