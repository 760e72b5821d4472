// yaml_reader.hpp: checked reading of YAML maps for user files (device models, scenes).
//
// Every error names the file, the line and column (1-based), and the dotted field
// path, e.g. "delta7.yaml:12:5: geometry.a_m: 80 is outside [0.001, 2] m". Unknown
// keys are refused with the nearest valid key suggested.
#pragma once

#include <array>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/core/errors.hpp"
#include "hapto/core/input_files.hpp"

namespace YAML {
class Node;
}

namespace hapto {

// the closest of candidates to word by edit distance ("" when none is within
// max_distance; 0 picks a distance from the word's length)
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates,
                         std::size_t max_distance = 0);

// a YAML map being read; remembers which keys were used so finish() can refuse the rest
class MapReader {
 public:
  // parse a whole file or text; syntax errors become InputError with their position
  static MapReader from_file(const std::string& path);
  static MapReader from_text(const std::string& text, const std::string& file_name);

  MapReader(std::shared_ptr<const YAML::Node> node, std::string file, std::string path);
  ~MapReader();
  MapReader(MapReader&&) noexcept;
  MapReader& operator=(MapReader&&) noexcept;

  bool has(const std::string& key) const;
  MapReader child(const std::string& key);  // a required nested map
  // a list of maps (empty when the key is absent)
  std::vector<MapReader> maps(const std::string& key);
  bool boolean_or(const std::string& key, bool fallback);
  // one of the given words
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed);
  // a list of numbers of any length (empty when absent)
  std::vector<double> numbers(const std::string& key, double lo, double hi, const char* unit);
  double number(const std::string& key, double lo, double hi, const char* unit);
  double number_or(const std::string& key, double fallback, double lo, double hi, const char* unit);
  int integer(const std::string& key, int lo, int hi);
  std::string text(const std::string& key);
  std::string text_or(const std::string& key, const std::string& fallback);
  // a fixed-size list of numbers, each in [lo, hi]
  Eigen::Vector3d vec3(const std::string& key, double lo, double hi, const char* unit);
  std::array<double, 2> pair(const std::string& key, double lo, double hi, const char* unit);

  // throws for keys that were never read, suggesting the nearest known key
  void finish(const std::vector<std::string>& also_allowed = {});

  // the 1-based line and column of key's value (of this map when key is empty or absent)
  void locate(const std::string& key, int& line, int& column) const;

  // an error located at key (or at this map when key is empty)
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node at(const std::string& key) const;  // required key, throws if missing
  std::string field(const std::string& key) const;
  void located(const YAML::Node& n, int& line, int& column) const;
  double scalar_number(const YAML::Node& n, const std::string& key, double lo, double hi,
                       const char* unit) const;

  std::shared_ptr<const YAML::Node> node_;
  std::string file_, path_;
  mutable std::set<std::string> used_;  // keys read or asked for; the rest are unknown
};

}  // namespace hapto
