// json.cpp: the report writer, building an nlohmann::ordered_json and printing it.
#include "cli/json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace hapto::cli {

namespace {

using ordered_json = nlohmann::ordered_json;

// the library's text of a scalar: its escaping of strings (UTF-8 kept, a byte that is not
// UTF-8 replaced rather than thrown on) and its shortest round-trip form of numbers
std::string scalar_text(const ordered_json& v) {
  return v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

// one line, ", " between items and ": " after keys: the layout the reports always had
// (nlohmann's compact dump has no blanks, its indented one spans lines)
void print(const ordered_json& v, std::string& out) {
  if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, member] : v.items()) {
      if (!first) out += ", ";
      first = false;
      out += scalar_text(ordered_json(key));
      out += ": ";
      print(member, out);
    }
    out += '}';
  } else if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const ordered_json& item : v) {
      if (!first) out += ", ";
      first = false;
      print(item, out);
    }
    out += ']';
  } else {
    out += scalar_text(v);
  }
}

}  // namespace

struct Json::State {
  struct Open {
    std::string key;  // its name in the enclosing object (unused in an array)
    ordered_json value;
  };
  std::vector<Open> open;  // the objects and arrays not yet closed, outermost first
  ordered_json root;
  bool done = false;

  // the enclosing object needs a key, an array or the top none
  void check_key(const char* key) const {
    if (open.empty() || open.back().value.is_array()) {
      if (key != nullptr)
        throw std::logic_error(std::string("Json: key '") + key + "' outside an object");
    } else if (key == nullptr) {
      throw std::logic_error("Json: a value in an object needs a key");
    }
  }

  void put(const char* key, ordered_json v) {
    check_key(key);
    if (open.empty()) {
      if (done) throw std::logic_error("Json: a second value at the top");
      root = std::move(v);
      done = true;
    } else if (open.back().value.is_object()) {
      open.back().value[key] = std::move(v);  // a key written twice keeps its place
    } else {
      open.back().value.push_back(std::move(v));
    }
  }

  void begin(const char* key, ordered_json empty) {
    check_key(key);
    open.push_back({key != nullptr ? key : "", std::move(empty)});
  }

  void end(bool object) {
    if (open.empty() || open.back().value.is_object() != object)
      throw std::logic_error(object ? "Json: end_object without an open object"
                                    : "Json: end_array without an open array");
    Open top = std::move(open.back());
    open.pop_back();
    put(open.empty() || open.back().value.is_array() ? nullptr : top.key.c_str(),
        std::move(top.value));
  }
};

Json::Json() : s_(std::make_unique<State>()) {}
Json::~Json() = default;
Json::Json(Json&&) noexcept = default;
Json& Json::operator=(Json&&) noexcept = default;

Json& Json::begin_object(const char* key) {
  s_->begin(key, ordered_json::object());
  return *this;
}

Json& Json::end_object() {
  s_->end(true);
  return *this;
}

Json& Json::begin_array(const char* key) {
  s_->begin(key, ordered_json::array());
  return *this;
}

Json& Json::end_array() {
  s_->end(false);
  return *this;
}

Json& Json::value(const char* key, double v) {
  if (!std::isfinite(v)) {
    s_->put(key, nullptr);
    return *this;
  }
  // 10 significant digits, as the reports always carried; the library prints the shortest
  // text that reads back as this double
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  s_->put(key, std::strtod(buf, nullptr));
  return *this;
}

Json& Json::value(const char* key, long long v) {
  s_->put(key, v);
  return *this;
}

Json& Json::value(const char* key, bool v) {
  s_->put(key, v);
  return *this;
}

Json& Json::value(const char* key, const std::string& v) {
  s_->put(key, v);
  return *this;
}

Json& Json::value(const char* key, const Eigen::Vector3d& v) {
  begin_array(key);
  for (int i = 0; i < 3; ++i) value(nullptr, v[i]);
  return end_array();
}

Json& Json::value(const char* key, const Eigen::Matrix3d& m) {
  begin_array(key);
  for (int r = 0; r < 3; ++r) value(nullptr, Eigen::Vector3d(m.row(r).transpose()));
  return end_array();
}

Json& Json::embed(const char* key, const std::string& json_text) {
  s_->put(key, ordered_json::parse(json_text));
  return *this;
}

std::string Json::str() const {
  if (!s_->open.empty())
    throw std::logic_error("Json: str() with " + std::to_string(s_->open.size()) +
                           " object(s) or array(s) still open");
  std::string out;
  if (s_->done) print(s_->root, out);
  return out;
}

}  // namespace hapto::cli
