// parallel_for_test.cpp: the job runner the experiments and sweeps share.
//
// Setup: n jobs on a few threads, each writing only its own slot (as the experiments do).
// Expected properties: every index runs exactly once whatever the thread count (more
// threads than jobs, one thread, none at all); a job that throws stops none of the others
// and its exception reaches the caller; the jobs do run on more than one thread. Run
// under ThreadSanitizer too (scripts/sanitize.sh tsan).
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/core/parallel_for.hpp"

namespace hapto {
namespace {

TEST(ParallelFor, EveryIndexRunsExactlyOnce) {
  for (const int threads : {1, 2, 3, 8}) {
    for (const int n : {0, 1, 2, 7, 1000}) {
      std::vector<int> runs(static_cast<std::size_t>(n), 0);
      parallel_for(n, threads, [&](int i) { ++runs[static_cast<std::size_t>(i)]; });
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(runs[static_cast<std::size_t>(i)], 1) << i << " of " << n << " on " << threads;
      }
    }
  }
}

TEST(ParallelFor, AThrowingJobStopsNoOtherAndItsErrorReachesTheCaller) {
  std::vector<int> runs(50, 0);
  EXPECT_THROW(parallel_for(50, 2,
                            [&](int i) {
                              ++runs[static_cast<std::size_t>(i)];
                              if (i % 10 == 3) throw std::runtime_error("job failed");
                            }),
               std::runtime_error);
  for (int r : runs) EXPECT_EQ(r, 1);
}

TEST(ParallelFor, JobsRunOnMoreThanOneThread) {
  // each job waits until two distinct threads have started a job: a runner on one thread
  // would never get there (the wait is the readiness, bounded only against a hang)
  std::mutex m;
  std::set<std::thread::id> seen;
  std::atomic<bool> two{false};
  parallel_for(2, 2, [&](int) {
    {
      const std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
      if (seen.size() >= 2) two.store(true);
    }
    for (int k = 0; k < 120000 && !two.load(); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  EXPECT_TRUE(two.load());
}

}  // namespace
}  // namespace hapto
