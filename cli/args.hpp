// args.hpp: command-line flags for the hapto subcommands.
//
// Each subcommand declares its flags; anything else is refused with the nearest known
// flag suggested. Values are parsed with the flag named in every error.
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
  double number(const std::string& flag, double fallback) const;
  long long integer(const std::string& flag, long long fallback) const;
  // "A,B,C" into three numbers
  Eigen::Vector3d vec3(const std::string& flag) const;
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
