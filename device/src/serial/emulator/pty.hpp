// pty.hpp: the pseudo-terminal the emulator serves, as a USB CDC device would.
#pragma once

#include <string>

namespace hapto::emulator {

// the master side, raw and non-blocking; closes on destruction
class PtyMaster {
 public:
  // posix_openpt, grantpt, unlockpt, raw mode (which the slave side shares); the slave
  // is opened and closed once so that the master reports a hang-up until a host opens
  // it. Throws std::runtime_error naming the failing call.
  PtyMaster();
  ~PtyMaster();
  PtyMaster(const PtyMaster&) = delete;
  PtyMaster& operator=(const PtyMaster&) = delete;

  int fd() const noexcept { return fd_; }
  const std::string& slave_path() const noexcept { return slave_; }
  // a host has the slave open (no hang-up on the master)
  bool host_present() const noexcept;
  void close() noexcept;

 private:
  int fd_ = -1;
  std::string slave_;
};

}  // namespace hapto::emulator
