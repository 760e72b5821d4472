// run_hapto.hpp: the hapto program run as a user runs it, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace hapto_test {

struct Result {
  int status = -1;
  std::string out;  // stdout and stderr together
};

// build/bin/hapto ARGS, with ENV assignments in front (e.g. "VAR=value")
inline Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd =
      env + " " + std::string(HAPTO_BINARY_DIR) + "/bin/hapto " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// the number after "KEY": in a JSON text (-1e300 when the key is missing)
inline double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1e300;
  return std::stod(json.substr(at + key.size() + 4));
}

}  // namespace hapto_test
