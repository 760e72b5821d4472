// mesh_import_robustness_test.cpp: every file of Debian's assimp-testmodels loads or is
// refused with an InputError naming it.
//
// Each import runs in a child process (fork) with a 10 s limit and a 4 GiB address-space
// limit, so a crash, a hang or a runaway allocation fails the test with the file's name
// instead of taking the suite down. Every file's outcome goes to
// <build>/mesh_import_robustness.txt; a summary by reason is printed.
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModels = "/usr/share/assimp/models";  // dpkg -L assimp-testmodels
constexpr int kTimeoutMs = 10000;

enum class Kind { loaded, refused, wrong_exception, crashed, hung };

struct Outcome {
  Kind kind = Kind::crashed;
  std::string detail;  // triangles and reader, or the message
};

// import_mesh(path) in a child process; its verdict comes back through a pipe
Outcome import_in_child(const std::string& path) {
  int fd[2];
  if (pipe(fd) != 0) return {Kind::crashed, "pipe failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const rlimit mem{rlim_t{4} << 30, rlim_t{4} << 30};
    setrlimit(RLIMIT_AS, &mem);
    std::string msg;
    try {
      MeshCleanReport rep;
      const TriangleMesh m = import_mesh(path, {}, &rep);
      msg = "L" + std::to_string(m.triangles.size()) + " triangles (" + rep.reader + ")";
    } catch (const InputError& e) {
      msg = std::string("R") + e.what();
    } catch (const std::exception& e) {
      msg = std::string("X") + e.what();
    } catch (...) {
      msg = "Xan exception of unknown type";
    }
    const ssize_t written = write(fd[1], msg.data(), msg.size());
    _exit(written == static_cast<ssize_t>(msg.size()) ? 0 : 1);
  }
  close(fd[1]);
  std::string msg;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kTimeoutMs);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd[0], POLLIN, 0};
    if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) == 0) {
      timed_out = true;
      break;
    }
    char buf[4096];
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if (n <= 0) break;  // the child has exited (or closed the pipe)
    msg.append(buf, static_cast<std::size_t>(n));
  }
  close(fd[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  if (timed_out) return {Kind::hung, "no verdict within 10 s"};
  if (WIFSIGNALED(status)) return {Kind::crashed, strsignal(WTERMSIG(status))};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || msg.empty()) {
    return {Kind::crashed, "the child exited without a verdict"};
  }
  const Kind k = msg[0] == 'L'   ? Kind::loaded
                 : msg[0] == 'R' ? Kind::refused
                                 : Kind::wrong_exception;
  return {k, msg.substr(1)};
}

// the reason without the path, to group refusals by (numbers too, with digits = true)
std::string reason_of(const std::string& message, const std::string& path, bool digits = false) {
  std::string r = message;
  for (std::size_t at; (at = r.find(path)) != std::string::npos;)
    r.replace(at, path.size(), "FILE");
  if (r.rfind("FILE: ", 0) == 0) r = r.substr(6);
  if (r.rfind("FILE:", 0) == 0) r = r.substr(r.find(": ") + 2);  // FILE:LINE:COLUMN:
  if (digits) {
    std::string d;
    for (const char c : r) {
      if (!std::isdigit(static_cast<unsigned char>(c))) {
        d += c;
      } else if (d.empty() || d.back() != 'N') {
        d += 'N';
      }
    }
    r = d;
  }
  return r.substr(0, 90);
}

TEST(AssimpTestModels, EveryFileLoadsOrIsRefusedWithItsPath) {
  ASSERT_TRUE(fs::is_directory(kModels))
      << kModels << " is missing: install assimp-testmodels (scripts/install-deps.sh)";
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(kModels)) {
    if (e.is_regular_file()) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 500u);
  std::ofstream log(std::string(HAPTO_BINARY_DIR) + "/mesh_import_robustness.txt");
  std::map<std::string, int> reasons;
  std::map<std::string, std::string> outcome_of;
  int loaded = 0, refused = 0;
  for (const std::string& path : files) {
    const Outcome o = import_in_child(path);
    const std::string rel = path.substr(std::strlen(kModels) + 1);
    switch (o.kind) {
      case Kind::loaded:
        ++loaded;
        outcome_of[rel] = "loaded " + o.detail;
        break;
      case Kind::refused:
        ++refused;
        EXPECT_NE(o.detail.find(path), std::string::npos) << path << ": " << o.detail;
        ++reasons[reason_of(o.detail, path, true)];
        outcome_of[rel] = "refused: " + reason_of(o.detail, path);
        break;
      case Kind::wrong_exception:
        ADD_FAILURE() << path << ": threw something other than InputError: " << o.detail;
        outcome_of[rel] = "FAILED, wrong exception: " + o.detail;
        break;
      case Kind::crashed:
        ADD_FAILURE() << path << ": the import crashed: " << o.detail;
        outcome_of[rel] = "FAILED, crashed: " + o.detail;
        break;
      case Kind::hung:
        ADD_FAILURE() << path << ": the import hung: " << o.detail;
        outcome_of[rel] = "FAILED, hung";
        break;
    }
    log << rel << ": " << outcome_of[rel] << '\n';
  }
  std::printf("assimp-testmodels: %zu files, %d loaded, %d refused (per file: %s)\n", files.size(),
              loaded, refused,
              (std::string(HAPTO_BINARY_DIR) + "/mesh_import_robustness.txt").c_str());
  std::vector<std::pair<int, std::string>> by_count;
  for (const auto& [r, n] : reasons) by_count.emplace_back(n, r);
  std::sort(by_count.rbegin(), by_count.rend());
  for (const auto& [n, r] : by_count) std::printf("  %4d refused: %s\n", n, r.c_str());
  // assimp 5.2 alone finds triangles in 340 of these files
  EXPECT_GT(loaded, 300);
  EXPECT_EQ(outcome_of["PLY/cube_binary.ply"], "loaded 12 triangles (ply)");
  EXPECT_EQ(outcome_of["PLY/pond.0.ply"].rfind("refused", 0), 0u);  // a point cloud
  EXPECT_NE(outcome_of["invalid/OutOfMemory.off"].find("OFF header declares"), std::string::npos)
      << outcome_of["invalid/OutOfMemory.off"];
}

}  // namespace
}  // namespace hapto::engine
