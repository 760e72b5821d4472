// emulator_process.hpp: hapto-emulator as a child process on a real pseudo-terminal,
// for the tests that drive the serial link (the pty's path from its first line).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "hapto/core/clock.hpp"

extern char** environ;

namespace hapto::testing_emulator {

inline double now_s() { return hapto::monotonic_seconds(); }

class Emulator {
 public:
  explicit Emulator(const std::vector<std::string>& flags) {
    // stdout to a pipe, for the first line
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe2");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    std::vector<std::string> words{HAPTO_EMULATOR};
    words.insert(words.end(), flags.begin(), flags.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, HAPTO_EMULATOR, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(out[1]);
    if (rc != 0) {
      ::close(out[0]);
      throw std::runtime_error("posix_spawn " HAPTO_EMULATOR " failed");
    }
    // "pty /dev/pts/N", within 10 s
    std::string line;
    const double until = now_s() + 10.0;
    while (line.find('\n') == std::string::npos && now_s() < until) {
      pollfd p{out[0], POLLIN, 100};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[256];
      const ssize_t n = ::read(out[0], buf, sizeof buf);
      if (n <= 0) break;
      line.append(buf, static_cast<std::size_t>(n));
    }
    ::close(out[0]);
    if (line.rfind("pty ", 0) != 0 || line.find('\n') == std::string::npos) {
      stop();
      throw std::runtime_error("hapto-emulator said '" + line + "'");
    }
    path_ = line.substr(4, line.find('\n') - 4);
  }
  ~Emulator() { stop(); }
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  const std::string& path() const { return path_; }
  bool running() {
    if (pid_ <= 0) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      status_ = st;
      pid_ = -1;
    }
    return pid_ > 0;
  }
  // waits up to timeout for it to exit by itself; the raw wait status, -1 if still running
  int wait_exit(double timeout_s) {
    const double until = now_s() + timeout_s;
    while (running() && now_s() < until) usleep(2000);
    return running() ? -1 : status_;
  }
  // SIGTERM, then SIGKILL after 5 s; the raw wait status
  int stop() {
    if (running()) {
      ::kill(pid_, SIGTERM);
      if (wait_exit(5.0) == -1) {
        ::kill(pid_, SIGKILL);
        wait_exit(5.0);
      }
    }
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  std::string path_;
};

}  // namespace hapto::testing_emulator
