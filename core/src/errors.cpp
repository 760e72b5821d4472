// errors.cpp: located input errors, and the invariant check's last words.
#include "hapto/core/errors.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hapto {

namespace {

std::string located_message(const std::string& file, int line, int column, const std::string& field,
                            const std::string& what) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line << ':' << column;
  os << ": ";
  if (!field.empty()) os << field << ": ";
  os << what;
  return os.str();
}

}  // namespace

InputError::InputError(std::string file, int line, int column, std::string field, std::string what)
    : std::runtime_error(located_message(file, line, column, field, what)),
      file_(std::move(file)),
      field_(std::move(field)),
      line_(line),
      column_(column) {}

void invariant_failed(const char* file, int line, const char* condition,
                      const char* what) noexcept {
  std::fprintf(stderr, "hapto: invariant broken at %s:%d: %s (%s)\n", file, line, condition, what);
  std::fflush(stderr);
  std::abort();
}

}  // namespace hapto
