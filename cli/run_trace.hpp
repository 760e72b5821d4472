// run_trace.hpp: what `hapto run` keeps of a run: the trace, its files and its summary.
#pragma once

#include <string>
#include <vector>

#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/runtime/run_health.hpp"

namespace hapto::cli {

struct TraceRow {
  double t;
  Eigen::Vector3d tool, proxy, force, tool_v, tau;
  bool contact;
};

class RunTrace {
 public:
  explicit RunTrace(std::size_t expected_rows) { rows_.reserve(expected_rows); }
  void add(const engine::HapticState& s);
  const std::vector<TraceRow>& rows() const { return rows_; }
  double max_force_n() const { return figures_.max_force_n(); }
  // the energy the haptic side put into the hand: sum of F . v dt [J]
  double energy_into_hand_j() const { return figures_.energy_into_hand_j(); }
  // trace.csv, force.png, position.png in dir; std::runtime_error naming the file
  void write_files(const std::string& dir) const;

 private:
  std::vector<TraceRow> rows_;
  engine::TraceFigures figures_;  // as hapto.Engine.summary() figures them
};

}  // namespace hapto::cli
