// input_files.hpp: the files hapto reads from users, opened only when they are regular
// files within their size limit (docs/safety.md).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "hapto/core/errors.hpp"

namespace hapto {

// the largest text file hapto reads (a scene, a device model) [bytes]
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{16} << 20;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using InputFile = std::unique_ptr<std::FILE, FileCloser>;

// path opened for reading when it is a regular file of at most max_bytes; anything else (a
// FIFO, a device such as /dev/zero, a folder, a socket, a larger file) is an InputError
// naming the path and `what` (e.g. "mesh file"). A FIFO is refused by stat before any open,
// and the file opened is checked again by fstat, so nothing blocks and nothing unbounded is
// read (docs/safety.md).
InputFile open_input_file(const std::string& path, std::uintmax_t max_bytes,
                          const std::string& what);

// the whole file through open_input_file; InputError when it cannot be read or has grown
// beyond max_bytes while being read
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes,
                            const std::string& what);

// a whole text file (at most kMaxTextFileBytes) through read_input_file
std::string read_text_file(const std::string& path);

}  // namespace hapto
