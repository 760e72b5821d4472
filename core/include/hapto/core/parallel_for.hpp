// parallel_for.hpp: run independent jobs (experiments, sweeps) on a few threads.
#pragma once

#include <functional>

namespace hapto {

// calls job(i) for i in [0, n) on up to `threads` threads (the caller's is one of them);
// every job runs even when one throws, then the first exception is rethrown
void parallel_for(int n, int threads, const std::function<void(int)>& job);

}  // namespace hapto
