// yaml_reader.cpp: located, checked reads from yaml-cpp nodes.
#include "hapto/core/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace hapto {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// yaml-cpp keeps both entries of a key given twice and finds the first: refused here, in
// every map of the tree, at the second one
void refuse_duplicate_keys(const YAML::Node& node, const std::string& file,
                           const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      refuse_duplicate_keys(node[i], file, path + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  std::unordered_map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;
    const std::string& key = kv.first.Scalar();
    const std::string field = path.empty() ? key : path + "." + key;
    const YAML::Mark at = kv.first.Mark();
    const auto [first, fresh] = seen.emplace(key, at);
    if (!fresh) {
      throw InputError(file, at.line + 1, at.column + 1, field,
                       "duplicate key '" + key + "' (first at line " +
                           std::to_string(first->second.line + 1) + ")");
    }
    refuse_duplicate_keys(kv.second, file, field);
  }
}

// the events of a document, of which only where it starts is kept
class DocumentStart : public YAML::EventHandler {
 public:
  YAML::Mark mark = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& m) override { mark = m; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// YAML::Load reads the first document and ignores the rest: a second one is refused. The
// parser is asked for two documents only (yaml-cpp 0.7's LoadAll loops without end on a
// stray '}', found by fuzz_scene)
void refuse_second_document(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStart second;
  try {
    if (!parser.HandleNextDocument(second) || !parser.HandleNextDocument(second)) return;
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
  const YAML::Mark& m = second.mark;
  throw InputError(file, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, "",
                   "a second YAML document: the file must hold one");
}

}  // namespace

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates,
                         std::size_t max_distance) {
  std::string best;
  std::size_t best_d =
      (max_distance > 0 ? max_distance : std::max<std::size_t>(3, word.size() / 2)) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

MapReader MapReader::from_file(const std::string& path) {
  return from_text(read_text_file(path), path);
}

MapReader MapReader::from_text(const std::string& text, const std::string& file_name) {
  // parse; yaml-cpp marks are 0-based
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, e.mark.line + 1, e.mark.column + 1, "",
                     "YAML syntax error: " + e.msg);
  }
  refuse_duplicate_keys(root, file_name, "");
  if (!root.IsMap()) {
    throw InputError(file_name, 1, 1, "", "expected a YAML map at the top level");
  }
  refuse_second_document(text, file_name);
  return MapReader(std::make_shared<const YAML::Node>(root), file_name, "");
}

MapReader::MapReader(std::shared_ptr<const YAML::Node> node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
MapReader::~MapReader() = default;
MapReader::MapReader(MapReader&&) noexcept = default;
MapReader& MapReader::operator=(MapReader&&) noexcept = default;

std::string MapReader::field(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::located(const YAML::Node& n, int& line, int& column) const {
  const YAML::Mark m = n.Mark();
  line = m.is_null() ? 0 : m.line + 1;
  column = m.is_null() ? 0 : m.column + 1;
}

void MapReader::locate(const std::string& key, int& line, int& column) const {
  const YAML::Node n = (!key.empty() && has(key)) ? (*node_)[key] : *node_;
  located(n, line, column);
}

void MapReader::fail(const std::string& key, const std::string& what) const {
  int line = 0, column = 0;
  const YAML::Node n = (!key.empty() && has(key)) ? (*node_)[key] : *node_;
  located(n, line, column);
  throw InputError(file_, line, column, field(key), what);
}

bool MapReader::has(const std::string& key) const {
  used_.insert(key);  // an optional key asked for is a known key
  const YAML::Node& n = *node_;
  return n.IsMap() && static_cast<bool>(n[key]);
}

YAML::Node MapReader::at(const std::string& key) const {
  if (!has(key)) {
    // a misspelt key nearby is the likely cause: point at it
    std::vector<std::string> present;
    for (const auto& kv : *node_) present.push_back(kv.first.Scalar());
    const std::string near = nearest_word(key, present, 2);
    if (!near.empty()) {
      fail(near, "unknown key '" + near + "' (did you mean '" + key + "'?)");
    }
    fail("", "missing required field '" + field(key) + "'");
  }
  return (*node_)[key];
}

MapReader MapReader::child(const std::string& key) {
  YAML::Node n = at(key);
  used_.insert(key);
  if (!n.IsMap()) fail(key, "expected a map");
  return MapReader(std::make_shared<const YAML::Node>(n), file_, field(key));
}

std::vector<MapReader> MapReader::maps(const std::string& key) {
  used_.insert(key);
  std::vector<MapReader> out;
  if (!has(key)) return out;
  const YAML::Node n = (*node_)[key];
  if (!n.IsSequence()) fail(key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = field(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      int line = 0, column = 0;
      located(n[i], line, column);
      throw InputError(file_, line, column, item, "expected a map");
    }
    out.emplace_back(std::make_shared<const YAML::Node>(n[i]), file_, item);
  }
  return out;
}

bool MapReader::boolean_or(const std::string& key, bool fallback) {
  used_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = (*node_)[key];
  const std::string v = n.IsScalar() ? n.Scalar() : "";
  if (v == "true" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "no" || v == "off") return false;
  fail(key, "expected true or false, got '" + v + "'");
}

std::string MapReader::choice_or(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& allowed) {
  const std::string v = text_or(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return v;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string what = "'" + v + "' is not one of " + list;
  const std::string near = nearest_word(v, allowed);
  if (!near.empty()) what += " (did you mean '" + near + "'?)";
  fail(key, what);
}

std::vector<double> MapReader::numbers(const std::string& key, double lo, double hi,
                                       const char* unit) {
  used_.insert(key);
  std::vector<double> out;
  if (!has(key)) return out;
  const YAML::Node n = (*node_)[key];
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(scalar_number(n[i], key + "[" + std::to_string(i) + "]", lo, hi, unit));
  }
  return out;
}

double MapReader::scalar_number(const YAML::Node& n, const std::string& key, double lo, double hi,
                                const char* unit) const {
  int line = 0, column = 0;
  located(n, line, column);
  if (!n.IsScalar()) throw InputError(file_, line, column, field(key), "expected a number");
  double v = 0.0;
  const std::string s = n.Scalar();
  // yaml-cpp accepts .nan/.inf; refuse them and anything that is not a number
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    throw InputError(file_, line, column, field(key), "expected a number, got '" + s + "'");
  }
  if (!std::isfinite(v)) {
    throw InputError(file_, line, column, field(key), "must be finite, got '" + s + "'");
  }
  if (v < lo || v > hi) {
    throw InputError(
        file_, line, column, field(key),
        s + " is outside [" + format_number(lo) + ", " + format_number(hi) + "] " + unit);
  }
  return v;
}

double MapReader::number(const std::string& key, double lo, double hi, const char* unit) {
  const YAML::Node n = at(key);
  used_.insert(key);
  return scalar_number(n, key, lo, hi, unit);
}

double MapReader::number_or(const std::string& key, double fallback, double lo, double hi,
                            const char* unit) {
  used_.insert(key);  // known even when absent, for suggestions
  if (!has(key)) return fallback;
  return number(key, lo, hi, unit);
}

int MapReader::integer(const std::string& key, int lo, int hi) {
  const double v = number(key, lo, hi, "");
  if (v != std::floor(v)) fail(key, "expected a whole number");
  return static_cast<int>(v);
}

std::string MapReader::text(const std::string& key) {
  const YAML::Node n = at(key);
  used_.insert(key);
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string MapReader::text_or(const std::string& key, const std::string& fallback) {
  used_.insert(key);
  return has(key) ? text(key) : fallback;
}

Eigen::Vector3d MapReader::vec3(const std::string& key, double lo, double hi, const char* unit) {
  const YAML::Node n = at(key);
  used_.insert(key);
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<int>(i)] = scalar_number(n[i], key + "[" + std::to_string(i) + "]", lo, hi, unit);
  }
  return v;
}

std::array<double, 2> MapReader::pair(const std::string& key, double lo, double hi,
                                      const char* unit) {
  const YAML::Node n = at(key);
  used_.insert(key);
  if (!n.IsSequence() || n.size() != 2) fail(key, "expected a list [min, max]");
  std::array<double, 2> v{};
  for (std::size_t i = 0; i < 2; ++i) {
    v[i] = scalar_number(n[i], key + "[" + std::to_string(i) + "]", lo, hi, unit);
  }
  if (!(v[0] < v[1])) fail(key, "min must be below max");
  return v;
}

void MapReader::finish(const std::vector<std::string>& also_allowed) {
  std::vector<std::string> known(used_.begin(), used_.end());
  known.insert(known.end(), also_allowed.begin(), also_allowed.end());
  for (const auto& kv : *node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    int line = 0, column = 0;
    located(kv.first, line, column);
    std::string what = "unknown key '" + key + "'";
    const std::string near = nearest_word(key, known);
    if (!near.empty()) what += " (did you mean '" + near + "'?)";
    throw InputError(file_, line, column, field(key), what);
  }
}

}  // namespace hapto
