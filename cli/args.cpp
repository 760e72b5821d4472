// args.cpp: flag parsing with located errors.
#include "cli/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "hapto/core/yaml_reader.hpp"

namespace hapto::cli {

namespace {

std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

double parse_number(const std::string& flag, const std::string& text, double lo, double hi) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v) || v < lo || v > hi) {
    throw UsageError(flag + ": expected a number in [" + shown(lo) + ", " + shown(hi) + "], got '" +
                     text + "'");
  }
  return v;
}

long long parse_integer(const std::string& flag, const std::string& text, long long lo,
                        long long hi) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || v < lo || v > hi) {
    throw UsageError(flag + ": expected a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + text + "'");
  }
  return v;
}

std::vector<double> parse_numbers(const std::string& flag, const std::string& text, std::size_t n,
                                  double lo, double hi) {
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t comma = text.find(',', from);
    parts.push_back(text.substr(from, comma == std::string::npos ? comma : comma - from));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (parts.size() != n) {
    throw UsageError(flag + ": expected " + std::to_string(n) + " comma-separated numbers, got '" +
                     text + "'");
  }
  std::vector<double> v;
  for (const std::string& part : parts) v.push_back(parse_number(flag, part, lo, hi));
  return v;
}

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
    if (!values_.emplace(name, value).second) throw UsageError(name + ": given twice");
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

double Args::number(const std::string& flag, double fallback, double lo, double hi) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : parse_number(flag, it->second, lo, hi);
}

long long Args::integer(const std::string& flag, long long fallback, long long lo,
                        long long hi) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : parse_integer(flag, it->second, lo, hi);
}

Eigen::Vector3d Args::vec3(const std::string& flag, double lo, double hi) const {
  const std::vector<double> v = parse_numbers(flag, text(flag), 3, lo, hi);
  return {v[0], v[1], v[2]};
}

void Args::frame_size(int& width, int& height) const {
  if (!has("--size")) return;
  const std::string s = text("--size");
  const std::size_t x = s.find('x');
  const UsageError bad("--size: expected WxH between 16x16 and 7680x4320, got '" + s + "'");
  if (x == std::string::npos) throw bad;
  try {
    width = static_cast<int>(parse_integer("--size", s.substr(0, x), 16, 7680));
    height = static_cast<int>(parse_integer("--size", s.substr(x + 1), 16, 4320));
  } catch (const UsageError&) {
    throw bad;
  }
}

}  // namespace hapto::cli
