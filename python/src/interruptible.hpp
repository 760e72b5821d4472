// interruptible.hpp: a long C++ call that Ctrl-C stops. The call runs on a thread of its
// own while the calling thread, without the GIL, waits for it and looks for a signal every
// 20 ms; on Ctrl-C the caller raises KeyboardInterrupt at once and the call finishes in the
// background, its result thrown away. So the call must own everything it uses: capture by
// value, never a reference into the caller's frame. The interpreter's exit waits for such
// calls (join_abandoned, registered with atexit by the module), so none runs on while the
// process tears down.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

namespace hapto::python {

// the threads of interrupted calls, still running; joined by join_abandoned()
struct Abandoned {
  std::mutex m;
  std::vector<std::thread> threads;
};
inline Abandoned& abandoned() {
  static Abandoned* a = new Abandoned;  // never destroyed: a call may end at any time
  return *a;
}
inline void join_abandoned() {
  std::vector<std::thread> ts;
  {
    const std::lock_guard<std::mutex> lock(abandoned().m);
    ts.swap(abandoned().threads);
  }
  pybind11::gil_scoped_release nogil;
  for (std::thread& t : ts) t.join();
}

template <typename F>
std::invoke_result_t<F&> interruptible(F f) {
  namespace py = pybind11;
  using R = std::invoke_result_t<F&>;
  struct Shared {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::optional<R> result;
    std::exception_ptr error;
  };
  auto sh = std::make_shared<Shared>();
  std::thread worker([sh, f = std::move(f)]() mutable {
    std::optional<R> r;
    std::exception_ptr e;
    try {
      r.emplace(f());
    } catch (...) {
      e = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(sh->m);
    sh->result = std::move(r);
    sh->error = e;
    sh->done = true;
    sh->cv.notify_all();
  });
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::mutex> lock(sh->m);
      done = sh->cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return sh->done; });
    }
    if (done) break;
    if (PyErr_CheckSignals() != 0) {
      {  // it finishes on its own (sh keeps what it writes alive); the exit joins it
        const std::lock_guard<std::mutex> lock(abandoned().m);
        abandoned().threads.push_back(std::move(worker));
      }
      throw py::error_already_set();
    }
  }
  worker.join();
  if (sh->error) std::rethrow_exception(sh->error);
  return std::move(*sh->result);
}

}  // namespace hapto::python
