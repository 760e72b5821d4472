// output_files.cpp: files written whole or not at all.
#include "hapto/core/output_files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hapto {

namespace {

std::string fail_message(const std::string& path, const char* what) {
  return "cannot write '" + path + "': " + what;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  // a name of its own beside path (PATH.XXXXXX): no file already there is touched
  std::string tmp = path + ".XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (f == nullptr) {
    const int err = errno;
    if (fd >= 0) {
      ::close(fd);
      std::remove(tmp.c_str());
    }
    throw std::runtime_error(fail_message(path, std::strerror(err)));
  }
  (void)::fchmod(fd, 0644);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fail_message(path, std::strerror(wrote ? errno : saved)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(fail_message(path, std::strerror(err)));
  }
}

}  // namespace hapto
