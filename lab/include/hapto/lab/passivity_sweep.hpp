// passivity_sweep.hpp: stability maps over K and B, and over K and the delay, on threads.
//
// Every cell is one contact run (its envelope growth rate, stable or not); every row gets
// its measured boundary (find_k_stable) beside the exact linear one (exact_k_crit), the
// Colgate-Schenkel passivity bound and Gil's small-T approximation. Cells and rows are
// independent, so they are shared out to worker threads (std::thread).
#pragma once

#include <string>
#include <vector>

#include "hapto/lab/passivity_search.hpp"

namespace hapto::lab::passivity {

struct MapDef {
  int k_count = 20;
  int b_count = 20;               // rows of the K-B map
  double k_max_n_per_m = 0.0;     // 0: 1.3 times the largest exact boundary on the map
  double b_min_n_s_per_m = 0.0;   // K-B rows span [b_min, b_max]
  double b_max_n_s_per_m = -1.0;  // < b_min: 2 b (the device's damping)
  int max_delay = 5;              // K-delay rows: d = 0 .. max_delay
  int threads = 2;
  SearchDef search;
};

struct StabilityMap {
  std::string y_label;                // what the rows vary
  std::vector<double> k, y;           // cell centres [N/m], row values
  std::vector<double> growth;         // [row * k.size() + column], envelope growth [1/s]
  std::vector<char> stable;           // same layout
  std::vector<double> boundary;       // per row: measured largest stable K [N/m]
  std::vector<double> exact;          // per row: exact linear boundary [N/m]
  std::vector<double> exact_passive;  // per row: the Colgate-Schenkel condition [N/m]
  std::vector<double> colgate, gil;   // per row [N/m]
  int runs = 0;                       // contact runs simulated
  double seconds = 0.0;               // wall time
};

StabilityMap sweep_k_b(const AxisPlantDef& plant, const RenderDef& render, const ContactRunDef& run,
                       const MapDef& map = {});
StabilityMap sweep_k_delay(const AxisPlantDef& plant, const RenderDef& render,
                           const ContactRunDef& run, const MapDef& map = {});

}  // namespace hapto::lab::passivity
