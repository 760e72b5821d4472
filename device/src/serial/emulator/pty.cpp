// pty.cpp: opening the pseudo-terminal pair.
#include "pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hapto::emulator {

namespace {

[[noreturn]] void fail(const char* call) {
  throw std::runtime_error(std::string("hapto-emulator: ") + call + ": " + std::strerror(errno));
}

}  // namespace

PtyMaster::PtyMaster() {
  // the pair
  fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) fail("posix_openpt");
  try {
    if (::grantpt(fd_) != 0) fail("grantpt");
    if (::unlockpt(fd_) != 0) fail("unlockpt");
    std::array<char, 128> name{};
    if (::ptsname_r(fd_, name.data(), name.size()) != 0) fail("ptsname_r");
    slave_ = name.data();

    // raw bytes both ways (termios calls on the master act on the slave's settings)
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) fail("tcgetattr");
    ::cfmakeraw(&t);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::tcsetattr(fd_, TCSANOW, &t) != 0) fail("tcsetattr");
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) != 0) fail("fcntl O_NONBLOCK");

    // open and close the slave once: until a host opens it, the master sees a hang-up
    const int s = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (s < 0) fail("open slave");
    ::close(s);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

PtyMaster::~PtyMaster() { close(); }

void PtyMaster::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool PtyMaster::host_present() const noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return true;  // EINTR: ask again next tick
  return (p.revents & POLLHUP) == 0;
}

}  // namespace hapto::emulator
