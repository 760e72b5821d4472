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

// a shell command line's exit status and what it printed
inline Result run_shell(const std::string& cmd) {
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

// build/bin/hapto ARGS, with ENV assignments in front (e.g. "VAR=value")
inline Result run(const std::string& args, const std::string& env = "") {
  return run_shell(env + " " + std::string(HAPTO_BINARY_DIR) + "/bin/hapto " + args + " 2>&1");
}

// build/bin/hapto ARGS with its stdout into FILE (out holds stderr only)
inline Result run_stdout_to(const std::string& args, const std::string& file) {
  return run_shell(std::string(HAPTO_BINARY_DIR) + "/bin/hapto " + args + " 2>&1 >" + file);
}

// the number after "KEY": in a JSON text (-1e300 when the key is missing)
inline double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1e300;
  return std::stod(json.substr(at + key.size() + 4));
}

}  // namespace hapto_test
