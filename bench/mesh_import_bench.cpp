// mesh_import_bench.cpp: the load-to-ready path (import_mesh: read + weld + clean, then
// the Embree BVH) per format and size, and its peak memory.
//
// inputs are closed tori (radius 5 cm and 2 cm, a grid of quads) of exactly 10k, 100k,
// 1M and 4M triangles, written once as OBJ, binary STL, binary PLY and GLB into
// $TMPDIR/hapto_mesh_bench. Each benchmark's peak memory is measured in a fresh process
// (this program run as `bench_mesh_import --peak FILE READER`): VmHWM after the load minus
// VmRSS before it, so one size's allocations do not hide the next one's.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace {

using namespace hapto::engine;
namespace fs = std::filesystem;

enum Format { kObj, kStl, kPly, kGlb };
const char* const kExt[] = {".obj", ".stl", ".ply", ".glb"};

// a torus of nu x nv quads, two triangles each, counter-clockwise from outside
TriangleMesh make_torus(int nu, int nv) {
  constexpr double R = 0.05, r = 0.02;
  TriangleMesh m;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      m.vertices.emplace_back(static_cast<float>((R + r * std::cos(v)) * std::cos(u)),
                              static_cast<float>((R + r * std::cos(v)) * std::sin(u)),
                              static_cast<float>(r * std::sin(v)));
    }
  }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + j % nv); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return m;
}

// nu x nv for each size in thousands of triangles (2 nu nv triangles)
std::pair<int, int> grid(int kilo) {
  switch (kilo) {
    case 10:
      return {100, 50};
    case 100:
      return {250, 200};
    case 1000:
      return {1000, 500};
    default:
      return {2000, 1000};  // 4,000k
  }
}

std::string input(Format f, int kilo) {
  const fs::path dir = fs::temp_directory_path() / "hapto_mesh_bench";
  fs::create_directories(dir);
  const std::string path = (dir / ("torus_" + std::to_string(kilo) + "k" + kExt[f])).string();
  if (fs::exists(path)) return path;
  const auto [nu, nv] = grid(kilo);
  const TriangleMesh m = make_torus(nu, nv);
  const std::string tmp = path + ".part";
  if (f == kObj) write_obj(tmp, m);
  if (f == kStl) write_stl_binary(tmp, m);
  if (f == kPly) write_ply_binary(tmp, m);
  if (f == kGlb) write_glb(tmp, m);
  fs::rename(tmp, path);
  return path;
}

double status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size())) / 1024.0;
  }
  return 0.0;
}

// peak memory of one load-to-ready in a fresh process [MB]
double peak_mb(const std::string& path, bool assimp) {
  static std::map<std::string, double> cache;
  const std::string key = path + (assimp ? " 1" : " 0");
  if (cache.count(key) != 0) return cache[key];
  const std::string cmd = fs::read_symlink("/proc/self/exe").string() + " --peak " + key;
  double mb = -1.0;
  if (std::FILE* p = popen(cmd.c_str(), "r")) {
    if (std::fscanf(p, "%lf", &mb) != 1) mb = -1.0;
    pclose(p);
  }
  return cache[key] = mb;
}

// minor page faults of the calling thread so far (fresh pages the kernel maps: on this
// virtual machine each costs microseconds, so a load into a heap that has to grow is far
// slower than one into memory the process already holds)
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_minflt;
}

MeshImportDef import_def(bool assimp) {
  MeshImportDef def;
  def.reader = assimp ? MeshReader::assimp : MeshReader::automatic;
  return def;
}

// args: format, size in thousands of triangles, 1 to read with assimp
void BM_LoadToReady(benchmark::State& state) {
  const auto format = static_cast<Format>(state.range(0));
  const int kilo = static_cast<int>(state.range(1));
  const bool assimp = state.range(2) != 0;
  const std::string path = input(format, kilo);
  double import_s = 0.0, bvh_s = 0.0;
  long import_faults = 0;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const long f0 = minor_faults();
    const auto t0 = std::chrono::steady_clock::now();
    const TriangleMesh m = import_mesh(path, import_def(assimp));
    const auto t1 = std::chrono::steady_clock::now();
    import_faults += minor_faults() - f0;
    const MeshBvh bvh(m);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(bvh.mesh().triangles.data());
    triangles = m.triangles.size();
    import_s += std::chrono::duration<double>(t1 - t0).count();
    bvh_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["import_s"] = import_s / n;
  state.counters["bvh_s"] = bvh_s / n;
  state.counters["import_faults"] = static_cast<double>(import_faults) / n;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.counters["peak_MB"] = peak_mb(path, assimp);
  state.SetLabel(std::string(kExt[format] + 1) + (assimp ? " assimp" : " ours"));
}

void formats(benchmark::internal::Benchmark* b) {
  for (const int kilo : {10, 100, 1000, 4000}) {
    b->Args({kStl, kilo, 0});
    b->Args({kStl, kilo, 1});
    b->Args({kPly, kilo, 0});
    b->Args({kPly, kilo, 1});
    b->Args({kGlb, kilo, 1});
    b->Args({kObj, kilo, 1});
  }
}
BENCHMARK(BM_LoadToReady)
    ->Apply(formats)
    ->ArgNames({"format", "ktri", "assimp"})
    ->MinTime(0.5)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// clean_mesh alone on a triangle soup (three vertices a triangle, as binary STL gives)
void BM_CleanSoup(benchmark::State& state) {
  const auto [nu, nv] = grid(static_cast<int>(state.range(0)));
  const TriangleMesh torus = make_torus(nu, nv);
  TriangleMesh soup;
  for (const auto& t : torus.triangles) {
    const auto i = static_cast<std::uint32_t>(soup.vertices.size());
    for (const std::uint32_t v : t) soup.vertices.push_back(torus.vertices[v]);
    soup.triangles.push_back({i, i + 1, i + 2});
  }
  for (auto _ : state) {
    state.PauseTiming();
    TriangleMesh m = soup;
    state.ResumeTiming();
    const MeshCleanReport rep = clean_mesh(m);
    benchmark::DoNotOptimize(rep.open_edges);
  }
}
BENCHMARK(BM_CleanSoup)->Arg(1000)->Arg(4000)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--peak") {
    const double before = status_mb("VmRSS:");
    const TriangleMesh m = import_mesh(argv[2], import_def(std::string(argv[3]) == "1"));
    const MeshBvh bvh(m);
    std::printf("%.1f\n", status_mb("VmHWM:") - before);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
