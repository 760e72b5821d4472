// mesh_import_test.cpp: our PLY and STL readers, the writers, cleaning figures.
//
// Properties: PLY faces and strips (ascii, both binary byte orders, any scalar types)
// read back exactly what was written; igea's strip gives the triangle count derived from
// the strip itself, consistently wound; every malformed, truncated or out-of-range file
// is refused with its path and the reason, and so is every seeded corruption of a valid
// one; the writers' files read back through assimp too; welding keeps every vertex of a
// 1.3M-triangle sphere; the real meshes report what they are (fandisk closed, the bunny
// open); NaN and huge coordinates are refused.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "tests/engine/mesh_refusal.hpp"
#include "tests/scratch_dir.hpp"

namespace hapto::engine {
namespace {

namespace fs = std::filesystem;

// a file in a scratch folder of this process, removed at exit
std::string scratch(const std::string& name) {
  static const hapto_test::ScratchDir s("mesh_import_test");
  return (s.path / name).string();
}

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = scratch(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// little- or big-endian bytes of a value
template <class T>
std::string bytes(T v, bool big = false) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  if (big) std::reverse(s.begin(), s.end());
  return s;
}

using test_support::refusal;

const std::string kSquareHeader =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

// a unit square as two triangles: (0 1 2) and (0 2 3)
const std::vector<std::array<std::uint32_t, 3>> kSquare = {{0, 1, 2}, {0, 2, 3}};
const float kCorners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

void expect_square(const TriangleMesh& m) {
  ASSERT_EQ(m.vertices.size(), 4u);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(m.vertices[static_cast<std::size_t>(i)][k], kCorners[i][k]);
  EXPECT_EQ(m.triangles, kSquare);
}

TEST(PlyReader, AsciiQuadIsFannedAndExtraPropertiesAreSkipped) {
  const std::string path = write("quad.ply",
                                 "ply\r\nformat ascii 1.0\r\ncomment a quad\r\n"
                                 "element vertex 4\r\nproperty double x\r\nproperty float nx\r\n"
                                 "property double y\r\nproperty double z\r\n"
                                 "property list uchar float uv\r\n"
                                 "element face 2\r\nproperty uchar flags\r\n"
                                 "property list uchar int vertex_indices\r\nend_header\r\n"
                                 "0 9 0 0 2 0.5 0.5\n1 9 0 0 0\n1 9 1 0 1 7\n0 9 1 0 0\n"
                                 "5 4 0 1 2 3\n"
                                 "5 2 0 1\n");  // a line: counted, not a triangle
  std::size_t lines = 0;
  expect_square(read_ply(path, &lines));
  EXPECT_EQ(lines, 1u);
  MeshCleanReport rep;
  import_mesh(path, {}, &rep);
  EXPECT_EQ(rep.reader, "ply");
  EXPECT_EQ(rep.non_triangles_dropped, 1u);
  EXPECT_EQ(rep.open_edges, 4u);
}

TEST(PlyReader, BinaryBothByteOrdersAndAllIndexTypes) {
  for (const bool big : {false, true}) {
    std::string body;
    for (const auto& c : kCorners) {
      body += bytes(static_cast<double>(c[0]), big) + bytes(c[1], big) +
              bytes(static_cast<std::int16_t>(c[2]), big);
    }
    body += bytes(std::uint16_t{3}, big) + bytes(std::uint8_t{0}) + bytes(std::uint8_t{1}) +
            bytes(std::uint8_t{2});
    body += bytes(std::uint16_t{3}, big) + bytes(std::uint8_t{0}) + bytes(std::uint8_t{2}) +
            bytes(std::uint8_t{3});
    const std::string path =
        write(big ? "square_be.ply" : "square_le.ply",
              std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty float64 x\nproperty float y\nproperty short z\n"
                  "element face 2\nproperty list ushort uint8 vertex_index\nend_header\n" +
                  body);
    SCOPED_TRACE(path);
    expect_square(read_ply(path));
  }
}

TEST(PlyReader, StripsRestartAndAlternateTheWinding) {
  // two strips over a 3x2 grid of vertices 0 1 2 / 3 4 5: 0 3 1 4 2 5 is four triangles,
  // all counter-clockwise seen from +z; after -1, 0 1 3 is one more (a duplicate of none)
  const std::string grid =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  const std::string path = write("strip.ply", "ply\nformat ascii 1.0\n" + grid +
                                                  "0 1 0\n1 1 0\n2 1 0\n0 0 0\n1 0 0\n2 0 0\n"
                                                  "10 0 3 1 4 2 5 -1 3 4 0\n");
  const TriangleMesh m = read_ply(path);
  const std::vector<std::array<std::uint32_t, 3>> expected = {
      {0, 3, 1}, {1, 3, 4}, {1, 4, 2}, {2, 4, 5}, {3, 4, 0}};
  EXPECT_EQ(m.triangles, expected);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_GT(m.face_normal(t).z(), 0.99) << "triangle " << t << " is wound the other way";
  }
  // the same strip in binary big endian
  std::string body;
  for (const float v :
       {0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 2.f, 1.f, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 2.f, 0.f, 0.f})
    body += bytes(v, true);
  body += bytes(std::int32_t{10}, true);
  for (const std::int32_t i : {0, 3, 1, 4, 2, 5, -1, 3, 4, 0}) body += bytes(i, true);
  const std::string bin =
      write("strip_be.ply", "ply\nformat binary_big_endian 1.0\n" + grid + body);
  EXPECT_EQ(read_ply(bin).triangles, expected);
}

TEST(PlyReader, WrittenMeshReadsBackExactlyAndAssimpAgrees) {
  const TriangleMesh sphere = make_icosphere(0.05, 3);
  const std::string path = scratch("sphere.ply");
  write_ply_binary(path, sphere);
  const TriangleMesh m = read_ply(path);
  EXPECT_EQ(m.vertices, sphere.vertices);
  EXPECT_EQ(m.triangles, sphere.triangles);
  MeshImportDef via_assimp;
  via_assimp.reader = MeshReader::assimp;
  MeshCleanReport rep;
  const TriangleMesh a = import_mesh(path, via_assimp, &rep);
  EXPECT_EQ(rep.reader, "assimp");
  EXPECT_EQ(a.triangles.size(), sphere.triangles.size());
  EXPECT_EQ(a.vertices.size(), sphere.vertices.size());
}

TEST(PlyReader, MalformedFilesAreRefusedWithTheReason) {
  const std::string ascii = "ply\nformat ascii 1.0\n";
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string corners = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  struct Case {
    const char* name;
    std::string text;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"no_magic", "plx\nformat ascii 1.0\nend_header\n", "not a PLY file"},
      {"no_end", ascii + kSquareHeader, "no end_header"},
      {"no_format", "ply\n" + kSquareHeader + faces, "no format line"},
      {"bad_format", "ply\nformat binary_middle_endian 1.0\nend_header\n", "binary_middle_endian"},
      {"orphan_property", ascii + "property float x\nend_header\n", "before any element"},
      {"bad_type", ascii + "element vertex 1\nproperty floaty x\nend_header\n", "unknown type"},
      {"float_count",
       ascii + "element face 1\nproperty list float int vertex_indices\nend_header\n",
       "count type must be an integer"},
      {"bad_count", ascii + "element vertex -4\nend_header\n", "not a non-negative integer"},
      {"no_xyz", ascii + "element vertex 1\nproperty float x\n" + faces + "0\n", "no scalar x, y"},
      {"no_faces", ascii + kSquareHeader + "end_header\n" + corners, "point cloud"},
      {"no_index_list",
       ascii + kSquareHeader + "element face 1\nproperty int i\nend_header\n" + corners + "1\n",
       "no vertex_indices"},
      {"out_of_range", ascii + kSquareHeader + faces + corners + "3 0 1 2\n3 0 2 4\n",
       "vertex index 4 is out of range"},
      {"negative", ascii + kSquareHeader + faces + corners + "3 0 1 2\n3 0 -1 3\n",
       "vertex index -1 is out of range"},
      {"strip_minus_two",
       ascii + kSquareHeader +
           "element tristrips 1\nproperty list int int vertex_indices\n"
           "end_header\n" +
           corners + "5 0 1 2 -2 3\n",
       "vertex index -2 is out of range"},
      {"not_a_number",
       ascii + kSquareHeader + faces + "0 0 0\n1 zero 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
       "'zero' is not a number"},
      {"truncated_ascii", ascii + kSquareHeader + faces + corners + "3 0 1 2\n3 0 2        ",
       "ends early"},
      {"truncated_ascii_short", ascii + kSquareHeader + faces + corners + "3 0 1 2\n3 0 2",
       "truncated"},
      {"truncated_binary",
       "ply\nformat binary_little_endian 1.0\n" + kSquareHeader + faces + std::string(40, '\0'),
       "truncated"},
      {"huge_count",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
       "property float x\nproperty float y\nproperty float z\n" +
           faces,
       "declares 4000000000"},
      {"huge_list",
       "ply\nformat binary_little_endian 1.0\n" + kSquareHeader +
           "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
           std::string(48, '\0') + bytes(std::uint32_t{0xFFFFFFF0}) + "abcd",
       "declares 4294967280"},
      {"fractional_index", ascii + kSquareHeader + faces + corners + "3 0 1 2.5\n3 0 2 3\n",
       "not an integer"},
  };
  for (const Case& c : cases) {
    const std::string path = write(std::string(c.name) + ".ply", c.text);
    const std::string what = refusal(path);
    EXPECT_NE(what.find(path), std::string::npos) << c.name << ": " << what;
    EXPECT_NE(what.find(c.reason), std::string::npos) << c.name << ": " << what;
  }
}

// every seeded corruption of a valid file (truncation, flipped bytes) loads or is refused
// with its path; none crashes or throws anything else
void fuzz(const std::string& name, const std::string& valid, std::uint32_t seed) {
  std::mt19937 rng(seed);
  int refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = valid;
    if (trial % 3 == 0) {
      b.resize(std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng));
    } else {
      for (int k = 0; k < 1 + trial % 5; ++k) {
        const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng);
        b[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
      }
    }
    const std::string path = write(name, b);
    try {
      import_mesh(path);
    } catch (const InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " trial " << trial << ": not an InputError: " << e.what();
    }
  }
  EXPECT_GT(refused, 50) << name;  // the truncations at least
}

TEST(PlyReader, SeededCorruptionsLoadOrAreRefused) {
  const TriangleMesh sphere = make_icosphere(1.0, 1);
  write_ply_binary(scratch("valid.ply"), sphere);
  std::ifstream in(scratch("valid.ply"), std::ios::binary);
  const std::string valid((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fuzz("fuzz.ply", valid, 7);
  write_stl_binary(scratch("valid.stl"), sphere);
  std::ifstream sin(scratch("valid.stl"), std::ios::binary);
  fuzz("fuzz.stl",
       std::string((std::istreambuf_iterator<char>(sin)), std::istreambuf_iterator<char>()), 11);
}

// igea.ply's one strip, counted straight from the bytes: sum over runs of (length - 2)
std::size_t igea_strip_triangles(const std::string& path, std::size_t* repeated) {
  std::ifstream in(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t data = b.find("end_header\n") + 11;
  const std::size_t strip = data + 134345 * 12;  // 134,345 float x y z
  std::int32_t n = 0;
  std::memcpy(&n, b.data() + strip, 4);
  std::size_t count = 0, run = 0;
  std::vector<std::int32_t> w;
  *repeated = 0;
  for (std::int32_t k = 0; k < n; ++k) {
    std::int32_t i = 0;
    std::memcpy(&i, b.data() + strip + 4 + 4 * static_cast<std::size_t>(k), 4);
    if (i < 0) {
      run = 0;
      w.clear();
      continue;
    }
    w.push_back(i);
    if (++run >= 3) {
      ++count;
      const auto e = w.end();
      if (e[-1] == e[-2] || e[-2] == e[-3] || e[-1] == e[-3]) ++*repeated;
    }
  }
  return count;
}

const std::string kShared = std::string(HAPTO_SOURCE_DIR) + "/../shared/meshes/";

TEST(PlyReader, IgeaStripGivesEveryTriangleConsistentlyWound) {
  const std::string path = kShared + "igea.ply";
  ASSERT_TRUE(fs::exists(path)) << path;
  std::size_t repeated = 0;
  const std::size_t expected = igea_strip_triangles(path, &repeated);
  EXPECT_GT(expected, 260000u);
  EXPECT_LT(expected, 280000u);
  EXPECT_EQ(read_ply(path).triangles.size(), expected);
  MeshCleanReport rep;
  const TriangleMesh m = import_mesh(path, {}, &rep);
  EXPECT_EQ(rep.reader, "ply");
  EXPECT_EQ(rep.input_triangles, expected);
  EXPECT_GE(rep.degenerate_dropped, repeated);  // the strip's stitching triangles at least
  EXPECT_EQ(m.triangles.size(), expected - rep.degenerate_dropped - rep.duplicate_dropped);
  EXPECT_GT(m.triangles.size(), 260000u);
  // consistent winding: a directed edge used twice means two neighbours disagree
  std::vector<std::uint64_t> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      directed.push_back(std::uint64_t{t[static_cast<std::size_t>(k)]} << 32 |
                         t[static_cast<std::size_t>((k + 1) % 3)]);
  std::sort(directed.begin(), directed.end());
  std::size_t disagreeing = 0;
  for (std::size_t i = 1; i < directed.size(); ++i) disagreeing += directed[i] == directed[i - 1];
  EXPECT_EQ(disagreeing, 0u);  // igea is closed: every edge is used once each way
  MeshImportDef via_assimp;
  via_assimp.reader = MeshReader::assimp;
  MeshCleanReport arep;
  std::size_t assimp_triangles = 0;
  try {
    assimp_triangles = import_mesh(path, via_assimp, &arep).triangles.size();
  } catch (const InputError&) {
  }
  std::printf(
      "igea.ply: strip %zu triangles (%zu repeat a vertex), %zu after cleaning; "
      "assimp alone: %zu\n",
      expected, repeated, m.triangles.size(), assimp_triangles);
}

TEST(StlReader, BinaryRoundTripWeldsAndAgreesWithAssimp) {
  const TriangleMesh sphere = make_icosphere(0.05, 4);
  const std::string path = scratch("sphere.stl");
  write_stl_binary(path, sphere);
  EXPECT_TRUE(is_binary_stl(path));
  MeshCleanReport rep;
  const TriangleMesh m = import_mesh(path, {}, &rep);
  EXPECT_EQ(rep.reader, "stl");
  EXPECT_EQ(m.vertices.size(), sphere.vertices.size());
  EXPECT_EQ(m.triangles.size(), sphere.triangles.size());
  EXPECT_EQ(rep.vertices_welded, 3 * sphere.triangles.size() - sphere.vertices.size());
  EXPECT_EQ(rep.open_edges, 0u);
  MeshImportDef via_assimp;
  via_assimp.reader = MeshReader::assimp;
  const TriangleMesh a = import_mesh(path, via_assimp, &rep);
  EXPECT_EQ(rep.reader, "assimp");
  EXPECT_EQ(a.vertices, m.vertices);  // same order: first use along the triangles
  EXPECT_EQ(a.triangles, m.triangles);
  // cut short by one byte: refused with the sizes
  std::ifstream in(path, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  b.pop_back();
  const std::string cut = write("cut.stl", b);
  EXPECT_FALSE(is_binary_stl(cut));
  EXPECT_NE(refusal(cut).find(cut), std::string::npos);
  b.resize(84 + 50 * 3);  // the count still says 5120
  const std::string short_path = write("short.bin", b);
  try {
    read_stl_binary(short_path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(Writers, ObjAndGlbReadBackThroughAssimp) {
  const TriangleMesh sphere = make_icosphere(0.05, 3);
  for (const char* name : {"sphere.obj", "sphere.glb"}) {
    const std::string path = scratch(name);
    if (std::string(name).ends_with(".obj")) {
      write_obj(path, sphere);
    } else {
      write_glb(path, sphere);
    }
    MeshCleanReport rep;
    const TriangleMesh m = import_mesh(path, {}, &rep);
    EXPECT_EQ(rep.reader, "assimp") << name;
    EXPECT_EQ(m.triangles.size(), sphere.triangles.size()) << name;
    EXPECT_EQ(m.vertices.size(), sphere.vertices.size()) << name;
    EXPECT_EQ(rep.open_edges, 0u) << name;
    for (std::size_t i = 0; i < m.vertices.size(); i += 97) {
      EXPECT_NEAR(m.vertices[i].norm(), 0.05f, 1e-6f) << name;
    }
  }
}

TEST(Cleaning, WeldingKeepsEveryVertexOfAMillionTriangleSphere) {
  const TriangleMesh sphere = make_icosphere(0.05, 8);  // 1,310,720 triangles
  const std::string path = scratch("sphere8.stl");
  write_stl_binary(path, sphere);
  MeshCleanReport rep;
  const TriangleMesh m = import_mesh(path, {}, &rep);
  fs::remove(path);
  EXPECT_EQ(m.vertices.size(), sphere.vertices.size());
  EXPECT_EQ(m.triangles.size(), sphere.triangles.size());
  EXPECT_EQ(rep.vertices_welded, 3 * sphere.triangles.size() - sphere.vertices.size());
  EXPECT_EQ(rep.degenerate_dropped + rep.duplicate_dropped, 0u);
  EXPECT_EQ(rep.open_edges + rep.non_manifold_edges, 0u);
}

struct Figures {
  const char* file;
  std::size_t input_triangles;
  bool closed;
  int genus;  // of a closed mesh: V - E + F = 2 - 2 genus
};

TEST(Cleaning, RealMeshesReportWhatTheyAre) {
  std::size_t strip = 0, repeated = 0;
  if (fs::exists(kShared + "igea.ply"))
    strip = igea_strip_triangles(kShared + "igea.ply", &repeated);
  const Figures figures[] = {{"stanford-bunny.obj", 69451, false, 0},
                             {"fandisk.obj", 12946, true, 0},
                             {"rocker-arm.obj", 20088, true, 1},  // the through-hole
                             {"igea.ply", strip, true, 0}};
  for (const Figures& f : figures) {
    const std::string path = kShared + f.file;
    ASSERT_TRUE(fs::exists(path)) << path;
    MeshCleanReport rep;
    const TriangleMesh m = import_mesh(path, {}, &rep);
    SCOPED_TRACE(f.file);
    EXPECT_EQ(rep.input_triangles, f.input_triangles);
    EXPECT_EQ(m.triangles.size() + rep.degenerate_dropped + rep.duplicate_dropped,
              rep.input_triangles);
    if (f.closed) {
      EXPECT_EQ(rep.open_edges, 0u);
      EXPECT_EQ(rep.non_manifold_edges, 0u);
      const auto V = static_cast<long>(m.vertices.size()),
                 F = static_cast<long>(m.triangles.size());
      EXPECT_EQ(V - 3 * F / 2 + F, 2 - 2 * f.genus);
    } else {
      EXPECT_GT(rep.open_edges, 0u);
    }
    ASSERT_EQ(m.vertex_normals.size(), m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      ASSERT_TRUE(m.vertices[i].allFinite()) << i;
      // a vertex no triangle uses has no normal; every other one is unit
      if (m.vertex_normals[i].allFinite()) {
        EXPECT_NEAR(m.vertex_normals[i].norm(), 1.0f, 1e-4f);
      }
    }
    for (const auto& t : m.triangles)
      for (const std::uint32_t v : t) ASSERT_LT(v, m.vertices.size());
    std::printf(
        "%s: %zu -> %zu triangles, %zu vertices (%zu welded), %zu degenerate, "
        "%zu duplicate, %zu open edges, %zu non-manifold\n",
        f.file, rep.input_triangles, m.triangles.size(), m.vertices.size(), rep.vertices_welded,
        rep.degenerate_dropped, rep.duplicate_dropped, rep.open_edges, rep.non_manifold_edges);
  }
}

TEST(MeshImport, NanAndHugeCoordinatesAreRefused) {
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string nan_ply = write("nan.ply", "ply\nformat ascii 1.0\n" + kSquareHeader + faces +
                                                   "0 0 0\n1 0 0\nnan 1 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(refusal(nan_ply).find("NaN"), std::string::npos) << refusal(nan_ply);
  const std::string huge_obj = write("huge.obj", "v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(refusal(huge_obj).find("beyond 1000 km"), std::string::npos) << refusal(huge_obj);
  TriangleMesh tri;
  tri.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  tri.vertices[1].x() = std::numeric_limits<float>::infinity();
  write_stl_binary(scratch("inf.stl"), tri);
  EXPECT_NE(refusal(scratch("inf.stl")).find("NaN or infinite"), std::string::npos);
  // fine in millimetres, huge when read as kilometres
  MeshImportDef km;
  km.scale = 1e3;
  tri.vertices[1].x() = 2000.0f;
  write_stl_binary(scratch("km.stl"), tri);
  EXPECT_NO_THROW(import_mesh(scratch("km.stl")));
  EXPECT_THROW(import_mesh(scratch("km.stl"), km), InputError);
}

TEST(MeshImport, OffHeaderDeclaringMoreThanTheFileHoldsIsRefusedAtOnce) {
  const std::string ok = write("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(import_mesh(ok).triangles.size(), 1u);
  // assimp 5.2 would allocate 1.3G vertices for this one (the count wraps to 32 bits)
  const std::string bomb = write("bomb.off", "OFF\n353535235358 6 0\n-0.5 -0.5 0.5\n");
  const std::string what = refusal(bomb);
  EXPECT_NE(what.find(bomb), std::string::npos) << what;
  EXPECT_NE(what.find("more than a file of"), std::string::npos) << what;
}

// found by fuzz_mesh_import (fuzz/, scripts/fuzz.sh): OFF files on which assimp 5.2's
// reader crashed or its triangulation aborted; each is now refused before assimp sees it
TEST(MeshImport, OffFilesThatCrashAssimpAreRefusedWithTheReason) {
  // more face lines without a vertex count of 1..9 than faces: assimp decrements its face
  // count for each, below zero, and then reads 2^32 - 1 faces (SIGSEGV); also by content
  // under a name assimp does not know
  for (const char* name : {"dropped.off", "dropped.txt"}) {
    const std::string dropped = write(name, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nx\ny\n");
    const std::string what = refusal(dropped);
    EXPECT_NE(what.find(dropped + ":7:1: more face lines without a vertex count of 1 to 9"),
              std::string::npos)
        << what;
  }
  // the fuzzer's input: face lines of an STL file pasted in after the first face
  const std::string pasted = write(
      "pasted.off",
      "OFF\n# tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1solid tetra\n facet normal "
      "0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n "
      "endfacet\n");
  EXPECT_NE(refusal(pasted).find("more face lines without"), std::string::npos) << refusal(pasted);
  // a file that ends before its last face: assimp leaves an empty face, on which its
  // triangulation's assertion aborts (SIGABRT); a NUL ends the text for assimp
  const std::string truncated =
      write("truncated.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(refusal(truncated).find("the file ends after 1 of the 2 faces the OFF header declares"),
            std::string::npos)
      << refusal(truncated);
  const std::string nul = write(
      "nul.off", std::string("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\0\0\0\n3 0 2 1\n", 48));
  EXPECT_NE(refusal(nul).find("the file ends after 1 of the 2 faces"), std::string::npos)
      << refusal(nul);
  // a line too long for assimp's 4096-byte line buffer (it writes one byte past it)
  const std::string long_line =
      write("long.off", "OFF\n3 1 0\n0 0 0" + std::string(5000, ' ') + "\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(refusal(long_line).find(long_line + ":3:1: a line of 5005 characters"),
            std::string::npos)
      << refusal(long_line);
  // UTF-16, which assimp would convert first
  const std::string utf16 =
      write("utf16.off", std::string("\xFF\xFEO\0F\0F\0\n\0", 10) + std::string(8, '\0'));
  EXPECT_NE(refusal(utf16).find("not UTF-16 or UTF-32"), std::string::npos) << refusal(utf16);
  // what assimp reads fine still loads: comments in the header, CRLF, a UTF-8 mark, a
  // face line it drops (fewer than the faces), a quad
  const std::string fine = write(
      "fine.off",
      "\xEF\xBB\xBFOFF\r\n# a square\r\n4 2 0\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n\r\n0\r\n"
      "4 0 1 2 3\r\n3 0 2 3\r\n");
  EXPECT_EQ(refusal(fine), "");
}

// found by fuzz_mesh_import: one stray character in a COLLADA index list ("0`1") made
// assimp 5.2's reader ask for 3 GB; index lists are now checked before assimp reads them
TEST(MeshImport, ColladaIndexListsHoldOnlyIntegers) {
  const auto dae = [](const std::string& p) {
    return "<?xml version=\"1.0\"?>\n"
           "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
           "<library_geometries><geometry id=\"t\"><mesh>\n"
           "<source id=\"t-pos\"><float_array id=\"t-a\" count=\"12\">0 0 0 1 0 0 0 1 0 0 0 1"
           "</float_array><technique_common><accessor source=\"#t-a\" count=\"4\" stride=\"3\">"
           "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
           "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
           "<vertices id=\"t-v\"><input semantic=\"POSITION\" source=\"#t-pos\"/></vertices>\n"
           "<triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#t-v\" offset=\"0\"/>\n"
           "<p>" +
           p +
           "</p></triangles>\n"
           "</mesh></geometry></library_geometries>\n"
           "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">"
           "<instance_geometry url=\"#t\"/></node></visual_scene></library_visual_scenes>\n"
           "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
  };
  // the fuzzer's input: refused at the stray character (line 7, column 11)
  const std::string bad = write("stray.dae", dae("0 2 1 0`1 3 0 3 2 1 2 3"));
  const std::string what = refusal(bad);
  EXPECT_NE(what.find(bad + ":7:11: "), std::string::npos) << what;
  EXPECT_NE(what.find("index list holds '`'"), std::string::npos) << what;
  // the same tetrahedron with a clean list loads, line breaks in the list included
  const std::string good = write("clean.dae", dae("0 2 1\n0 1 3\t0 3 2\r\n1 2 3"));
  EXPECT_EQ(refusal(good), "");
  EXPECT_EQ(import_mesh(good).triangles.size(), 4u);
}

// found by fuzz_mesh_import under UndefinedBehaviorSanitizer: a vertex in no triangle left
// an empty edge bucket, and sorting it formed an iterator past its end
TEST(Cleaning, AVertexInNoTriangleLeavesAnEmptyEdgeBucket) {
  TriangleMesh m;
  m.vertices = {{5, 5, 5}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{1, 2, 3}};
  const MeshCleanReport rep = clean_mesh(m);
  EXPECT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(rep.open_edges, 3u);
  EXPECT_EQ(rep.non_manifold_edges, 0u);
}

}  // namespace
}  // namespace hapto::engine
