// json.hpp: the JSON writer of the command-line reports, over nlohmann-json.
//
// A streaming front (begin_object / value / end_object, as the reports are written) that
// builds an nlohmann::ordered_json document, so keys keep the order they are written in.
// Keys are written as given (snake_case with units in the name, e.g. "force_mean_n"). The
// library escapes every string and key (quotes, backslashes, control characters; UTF-8
// passes through, a byte that is not UTF-8 becomes U+FFFD) and formats the numbers:
// doubles rounded to 10 significant digits, non-finite numbers null, so the output always
// parses. str() prints the document on one line with ", " and ": " between items
// (docs/cli.md).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

namespace hapto::cli {

class Json {
 public:
  Json();
  ~Json();
  Json(Json&&) noexcept;
  Json& operator=(Json&&) noexcept;
  Json(const Json&) = delete;
  Json& operator=(const Json&) = delete;

  // key: the member's name inside an object, nullptr inside an array or at the top
  Json& begin_object(const char* key = nullptr);
  Json& end_object();
  Json& begin_array(const char* key = nullptr);
  Json& end_array();

  Json& value(const char* key, double v);
  Json& value(const char* key, int v) { return value(key, static_cast<long long>(v)); }
  Json& value(const char* key, long long v);
  Json& value(const char* key, bool v);
  Json& value(const char* key, const std::string& v);
  Json& value(const char* key, const char* v) { return value(key, std::string(v)); }
  Json& value(const char* key, const Eigen::Vector3d& v);
  // three rows of three numbers
  Json& value(const char* key, const Eigen::Matrix3d& m);
  // a whole JSON text (another report's str()) as the value, parsed by the library: an
  // invalid text is an error, never spliced in
  Json& embed(const char* key, const std::string& json_text);

  // the document on one line; std::logic_error while an object or array is still open
  std::string str() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace hapto::cli
