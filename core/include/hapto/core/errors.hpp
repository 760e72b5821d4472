// errors.hpp: the two kinds of failure hapto tells apart (as Drake's THROW_UNLESS and
// DEMAND do).
//
//   bad input (a file, a flag, a value a user gave): throw InputError, located at the
//   file, line, column and field, and the program says so and exits 3;
//   a broken invariant (a bug of hapto's own): HAPTO_ASSERT, which prints where and aborts.
//
// Neither is used inside the haptic tick: there every fault is counted and gives zero force.
#pragma once

#include <stdexcept>
#include <string>

namespace hapto {

// bad user input: a file, a flag or a value; what() is the full located message
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, int column, std::string field, std::string what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based, 0 if unknown
  int column() const { return column_; }  // 1-based, 0 if unknown
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
  int line_, column_;
};

// prints "hapto: invariant broken at FILE:LINE: CONDITION (WHAT)" and aborts
[[noreturn]] void invariant_failed(const char* file, int line, const char* condition,
                                   const char* what) noexcept;

}  // namespace hapto

// an invariant of hapto's own code (never bad input): checked in every build
#define HAPTO_ASSERT(condition, what)                                                  \
  do {                                                                                 \
    if (!(condition)) ::hapto::invariant_failed(__FILE__, __LINE__, #condition, what); \
  } while (false)
