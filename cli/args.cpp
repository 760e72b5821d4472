// args.cpp: flag parsing with located errors.
#include "cli/args.hpp"

#include <cstdio>

#include <cmath>
#include <sstream>

#include "hapto/device/yaml_reader.hpp"

namespace hapto::cli {

namespace {

double parse_number(const std::string& flag, const std::string& s) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v)) {
    throw UsageError(flag + ": expected a finite number, got '" + s + "'");
  }
  return v;
}

}  // namespace

Args::Args(const std::string& command, const std::vector<std::string>& argv,
           std::vector<FlagSpec> specs, int max_positional)
    : command_(command), specs_(std::move(specs)) {
  std::vector<std::string> names;
  for (const FlagSpec& s : specs_) names.push_back(s.name);
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& word = argv[i];
    if (word == "--help" || word == "-h") {
      help_ = true;
      continue;
    }
    if (word.rfind("--", 0) != 0) {
      if (static_cast<int>(positional_.size()) >= max_positional) {
        throw UsageError(command_ + ": unexpected argument '" + word + "' (see --help)");
      }
      positional_.push_back(word);
      continue;
    }
    // --flag=value or --flag value
    std::string name = word, value;
    const std::size_t eq = word.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      name = word.substr(0, eq);
      value = word.substr(eq + 1);
    }
    const FlagSpec* spec = nullptr;
    for (const FlagSpec& s : specs_)
      if (s.name == name) spec = &s;
    if (spec == nullptr) {
      std::string msg = command_ + ": unknown flag '" + name + "'";
      const std::string near = nearest_word(name, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      throw UsageError(msg);
    }
    if (!spec->value.empty() && !inline_value) {
      if (i + 1 >= argv.size()) throw UsageError(name + ": needs a value " + spec->value);
      value = argv[++i];
    }
    if (spec->value.empty() && inline_value) throw UsageError(name + ": takes no value");
    values_[name] = value;
  }
}

std::string Args::usage(const std::string& summary) const {
  std::ostringstream os;
  os << "usage: hapto " << command_ << " [flags]\n\n" << summary << "\n\nflags:\n";
  for (const FlagSpec& s : specs_) {
    std::string left = "  " + s.name + (s.value.empty() ? "" : " " + s.value);
    if (left.size() < 28) left.resize(28, ' ');
    os << left << " " << s.help << "\n";
  }
  os << "  --help                     show this help\n";
  return os.str();
}

std::string Args::text(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& flag, double fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : parse_number(flag, it->second);
}

long long Args::integer(const std::string& flag, long long fallback) const {
  const double v = number(flag, static_cast<double>(fallback));
  if (v != std::floor(v)) throw UsageError(flag + ": expected a whole number");
  return static_cast<long long>(v);
}

Eigen::Vector3d Args::vec3(const std::string& flag) const {
  const std::string s = text(flag);
  Eigen::Vector3d v;
  std::stringstream ss(s);
  std::string part;
  int k = 0;
  while (std::getline(ss, part, ',')) {
    if (k >= 3) break;
    v[k++] = parse_number(flag, part);
  }
  if (k != 3 || std::getline(ss, part, ',')) {
    throw UsageError(flag + ": expected three comma-separated numbers, got '" + s + "'");
  }
  return v;
}

void Args::frame_size(int& width, int& height) const {
  if (!has("--size")) return;
  const std::string s = text("--size");
  if (std::sscanf(s.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 ||
      width > 7680 || height > 4320) {
    throw UsageError("--size: expected WxH between 16x16 and 7680x4320, got '" + s + "'");
  }
}

}  // namespace hapto::cli
