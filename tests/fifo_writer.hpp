// fifo_writer.hpp: a real FIFO with a writer waiting on it, for the tests that FIFOs are
// refused.
//
// The writer thread opens the FIFO for writing, which blocks until a reader opens it, then
// writes `content` and closes it. Code that (wrongly) opens the FIFO therefore reads the
// content and goes on, so its test fails instead of hanging; code that refuses the FIFO
// never opens it, and the destructor releases the writer by opening the FIFO itself
// (non-blocking). content must fit a pipe's buffer (64 KiB).
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <thread>

namespace hapto_test {

class FifoWriter {
 public:
  FifoWriter(std::string path, std::string content) : path_(std::move(path)) {
    ::unlink(path_.c_str());
    if (::mkfifo(path_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path_);
    writer_ = std::thread([this, content = std::move(content)] {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) return;
      for (std::size_t at = 0; at < content.size();) {
        const ssize_t n = ::write(fd, content.data() + at, content.size() - at);
        if (n <= 0) break;
        at += static_cast<std::size_t>(n);
      }
      ::close(fd);
    });
  }
  ~FifoWriter() {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    writer_.join();
    if (fd >= 0) ::close(fd);
    ::unlink(path_.c_str());
  }
  FifoWriter(const FifoWriter&) = delete;
  FifoWriter& operator=(const FifoWriter&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::thread writer_;
};

}  // namespace hapto_test
