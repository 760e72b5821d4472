// args.cpp: flag parsing with located errors.
#include "cli/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include <CLI/CLI.hpp>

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

namespace {

// the flag a CLI11 error is about: its message starts with the option's name, with or
// without the dashes ("--out: 1 required DIR missing", "json was given a disallowed flag
// override"); nullptr when it names none of ours
const FlagSpec* flag_of(const std::string& message, const std::vector<FlagSpec>& specs) {
  const std::string word = message.substr(0, message.find_first_of(": "));
  for (const FlagSpec& s : specs)
    if (word == s.name || "--" + word == s.name) return &s;
  return nullptr;
}

}  // namespace

Args::Args(const std::string& command, const std::vector<std::string>& argv,
           std::vector<FlagSpec> specs, int max_positional)
    : command_(command), specs_(std::move(specs)) {
  // CLI11 reads the words; what it leaves (an unknown flag, an argument too many) and what it
  // refuses become hapto's own messages below
  CLI::App app("hapto " + command_, command_);
  app.set_help_flag();  // --help is ours: it may stand anywhere, the rest is still checked
  app.allow_extras();
  CLI::Option* help = app.add_flag("-h,--help")->disable_flag_override();
  std::vector<CLI::Option*> options;
  for (const FlagSpec& s : specs_) {
    if (s.value.empty()) {
      options.push_back(app.add_flag(s.name)->disable_flag_override());
    } else {
      // every occurrence kept, so a flag given twice is refused rather than one dropped
      options.push_back(
          app.add_option(s.name)->type_name(s.value)->expected(1)->multi_option_policy(
              CLI::MultiOptionPolicy::TakeAll));
    }
  }
  // the words that are no flag's value; "--" is not special (it is an unknown flag)
  std::vector<std::string> words;
  app.add_option("positional", words);
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 pops from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    const FlagSpec* spec = flag_of(e.what(), specs_);
    if (spec == nullptr && flag_of(e.what(), {{"--help", "", ""}}) != nullptr)
      throw UsageError("--help: takes no value");
    if (spec != nullptr && spec->value.empty()) throw UsageError(spec->name + ": takes no value");
    if (spec != nullptr) throw UsageError(spec->name + ": needs a value " + spec->value);
    throw UsageError(command_ + ": " + e.what());
  }
  help_ = help->count() > 0;
  std::vector<std::string> names;
  for (const FlagSpec& s : specs_) names.push_back(s.name);
  const auto unknown_flag = [&](const std::string& word) {
    const std::string name = word.substr(0, word.find('='));
    std::string msg = command_ + ": unknown flag '" + name + "'";
    const std::string near = nearest_word(name, names);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    return UsageError(msg);
  };
  // what CLI11 did not take, in command-line order: a "--" word is a flag we do not know
  // ("-x" and the like are arguments), and so is a "---name" CLI11 took for an argument
  for (const std::string& word : app.remaining()) {
    if (word.rfind("--", 0) == 0) throw unknown_flag(word);
    throw UsageError(command_ + ": unexpected argument '" + word + "' (see --help)");
  }
  for (const std::string& word : words) {
    if (word.rfind("--", 0) == 0) throw unknown_flag(word);
    if (static_cast<int>(positional_.size()) >= max_positional)
      throw UsageError(command_ + ": unexpected argument '" + word + "' (see --help)");
    positional_.push_back(word);
  }
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    if (options[k]->count() > 1) throw UsageError(specs_[k].name + ": given twice");
    if (options[k]->count() == 1)
      values_.emplace(specs_[k].name, specs_[k].value.empty() ? "" : options[k]->results()[0]);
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
