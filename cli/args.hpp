// args.hpp: command-line flags for the hapto subcommands.
//
// Each subcommand declares its flags; CLI11 reads the command line (cli/args.cpp) and
// anything else is refused with the nearest known flag suggested, and so is a flag given
// twice. Values are parsed strictly, with the flag named in every error (docs/cli.md).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hapto::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The one strict reading of a flag's value, used by every flag: the whole text must be
// the number (no blanks, no trailing characters), finite, and in [lo, hi]; UsageError
// naming the flag, the range and the text otherwise.
double parse_number(const std::string& flag, const std::string& text, double lo, double hi);
// a decimal integer (digits, an optional '-') in [lo, hi]: nothing wraps or is rounded
long long parse_integer(const std::string& flag, const std::string& text, long long lo,
                        long long hi);
// exactly n comma-separated numbers, each in [lo, hi] ("1,2," and "1,,2" are refused)
std::vector<double> parse_numbers(const std::string& flag, const std::string& text, std::size_t n,
                                  double lo, double hi);

struct FlagSpec {
  std::string name;   // "--model"
  std::string value;  // placeholder for the value ("FILE"), empty for a switch
  std::string help;
};

class Args {
 public:
  // argv holds the words after the subcommand; throws UsageError on unknown flags or a
  // missing value
  Args(const std::string& command, const std::vector<std::string>& argv,
       std::vector<FlagSpec> specs, int max_positional = 0);

  bool help() const { return help_; }
  std::string usage(const std::string& summary) const;

  bool has(const std::string& flag) const { return values_.count(flag) > 0; }
  std::string text(const std::string& flag, const std::string& fallback = "") const;
  // the flag's value as parse_number / parse_integer read it; fallback when it is absent
  double number(const std::string& flag, double fallback, double lo, double hi) const;
  long long integer(const std::string& flag, long long fallback, long long lo, long long hi) const;
  // "A,B,C" into three numbers, each in [lo, hi]
  Eigen::Vector3d vec3(const std::string& flag, double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // --size WxH (16x16 .. 7680x4320) into width and height, kept when the flag is absent
  void frame_size(int& width, int& height) const;

 private:
  std::string command_;
  std::vector<FlagSpec> specs_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace hapto::cli
