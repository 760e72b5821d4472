// input_files.cpp: regular files within their limit, or a located InputError.
#include "hapto/core/input_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hapto {

namespace {

// what a file that is not a regular file is, for the message
std::string file_kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// InputError unless st is a regular file of at most max_bytes
void check_regular(const std::string& path, const struct stat& st, std::uintmax_t max_bytes,
                   const std::string& what) {
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path, 0, 0, "",
                     "the " + what + " is " + file_kind(st.st_mode) + ", not a regular file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    throw InputError(path, 0, 0, "",
                     "the " + what + " has " + std::to_string(st.st_size) +
                         " bytes, more than the limit of " + std::to_string(max_bytes));
  }
}

}  // namespace

InputFile open_input_file(const std::string& path, std::uintmax_t max_bytes,
                          const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno));
  }
  check_regular(path, st, max_bytes, what);
  // non-blocking, so that a FIFO swapped in after the stat cannot block the open either
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno));
  }
  InputFile file(::fdopen(fd, "rb"));
  if (!file) {
    ::close(fd);
    throw InputError(path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno));
  }
  if (::fstat(fd, &st) != 0) {
    throw InputError(path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno));
  }
  check_regular(path, st, max_bytes, what);
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return file;
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes,
                            const std::string& what) {
  const InputFile file = open_input_file(path, max_bytes, what);
  std::string data;
  char buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file.get())) > 0;) {
    if (data.size() + n > max_bytes) {  // grown since the check (or /proc-like)
      throw InputError(
          path, 0, 0, "",
          "the " + what + " holds more than the limit of " + std::to_string(max_bytes) + " bytes");
    }
    data.append(buf, n);
  }
  if (std::ferror(file.get()) != 0) throw InputError(path, 0, 0, "", "cannot read the " + what);
  return data;
}

std::string read_text_file(const std::string& path) {
  return read_input_file(path, kMaxTextFileBytes, "file");
}

}  // namespace hapto
