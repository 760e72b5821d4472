// volume_mesh_file_test.cpp: reading volume meshes that other tools wrote.
//
//   a 3 x 2 x 2 box grid of 72 tetrahedra (make_box_tets, linear and 10-node), written by
//   meshio (Debian's python3-meshio) as gmsh 2.2 and 4.1, VTK legacy 4.2 and 5.1, and
//   TetGen; and a unit cube tetrahedralized by TetGen itself (tetgen -pq, and -o2)
//
// Expected properties: every file reads back to the mesh that was written (each node where
// it was to 1e-12 m, each element's nodes the same, the mid-edge nodes on their edges in
// TetMesh's order however the writer ordered them); TetGen's cube has volume 1 and every
// element positive; every bad file is refused with its file, line and field, and the
// reason; nothing crashes.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"
#include "tests/scratch_dir.hpp"

namespace hapto::engine {
namespace {

namespace fs = std::filesystem;

TetMesh box(int nodes_per_element) {
  return make_box_tets({0.0, 0.0, 0.0}, {0.03, 0.02, 0.02}, 0.01, nodes_per_element);
}

// points.txt and cells.txt beside the files, then meshio writes FORMAT into each path
void write_with_meshio(const TetMesh& m, const fs::path& dir,
                       const std::vector<std::pair<std::string, std::string>>& outputs) {
  {
    std::ofstream points(dir / "points.txt"), cells(dir / "cells.txt");
    points.precision(17);
    for (const Eigen::Vector3d& p : m.nodes())
      points << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (std::size_t e = 0; e < m.element_count(); ++e) {
      for (const std::uint32_t v : m.element(e)) cells << v << ' ';
      cells << '\n';
    }
  }
  std::ofstream script(dir / "write.py");
  script << "import sys, numpy, meshio\n"
         << "d = sys.argv[1]\n"
         << "p = numpy.loadtxt(d + '/points.txt').reshape(-1, 3)\n"
         << "c = numpy.loadtxt(d + '/cells.txt', dtype=int, ndmin=2)\n"
         << "kind = 'tetra' if c.shape[1] == 4 else 'tetra10'\n"
         << "m = meshio.Mesh(p, [(kind, c)])\n";
  for (const auto& [path, format] : outputs) {
    script << "meshio.write(d + '/" << path << "', m, file_format='" << format << "'"
           << (format.rfind("gmsh", 0) == 0 || format.rfind("vtk", 0) == 0 ? ", binary=False" : "")
           << ")\n";
  }
  script.close();
  const std::string cmd = "/usr/bin/python3 " + (dir / "write.py").string() + " " + dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

void expect_same_mesh(const TetMesh& read, const TetMesh& written, const std::string& what) {
  ASSERT_EQ(read.nodes_per_element(), written.nodes_per_element()) << what;
  ASSERT_EQ(read.node_count(), written.node_count()) << what;
  ASSERT_EQ(read.element_count(), written.element_count()) << what;
  for (std::size_t i = 0; i < read.node_count(); ++i) {
    ASSERT_LT((read.nodes()[i] - written.nodes()[i]).norm(), 1e-12) << what << " node " << i;
  }
  for (std::size_t e = 0; e < read.element_count(); ++e) {
    for (int k = 0; k < read.nodes_per_element(); ++k) {
      ASSERT_EQ(read.element(e)[k], written.element(e)[k]) << what << " element " << e;
    }
  }
}

TEST(VolumeMeshFile, WhatMeshioWritesReadsBackInEveryFormat) {
  hapto_test::ScratchDir dir("volume_meshio");
  for (const int npe : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    const TetMesh m = box(npe);
    const std::string k = std::to_string(npe);
    std::vector<std::pair<std::string, std::string>> outputs = {{"m" + k + "_v2.msh", "gmsh22"},
                                                                {"m" + k + "_v4.msh", "gmsh"},
                                                                {"m" + k + "_42.vtk", "vtk42"},
                                                                {"m" + k + "_51.vtk", "vtk"}};
    std::vector<std::string> files = {"_v2.msh", "_v4.msh", "_42.vtk", "_51.vtk"};
    // meshio writes TetGen files of linear tetrahedra only (TetGen's own -o2 is below)
    if (npe == TetMesh::kLinear) {
      outputs.emplace_back("m" + k + ".node", "tetgen");
      files.push_back(".ele");
    }
    write_with_meshio(m, dir.path, outputs);
    for (const std::string& f : files) {
      const std::string path = (dir.path / ("m" + k + f)).string();
      expect_same_mesh(read_volume_mesh(path), m, path);
    }
  }
}

// a unit cube as an OFF surface, tetrahedralized by TetGen into cube.1.node / cube.1.ele
fs::path tetgen_cube(const fs::path& dir, const std::string& flags) {
  std::ofstream off(dir / "cube.off");
  off << "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      << "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
      << "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
  off.close();
  const std::string cmd = "cd " + dir.string() + " && tetgen " + flags + " cube.off >/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return dir / "cube.1.ele";
}

TEST(VolumeMeshFile, TetgensOwnMeshOfACubeHasItsVolume) {
  hapto_test::ScratchDir dir("volume_tetgen");
  const TetMesh linear = read_volume_mesh(tetgen_cube(dir.path, "-pqa0.05Q").string());
  EXPECT_EQ(linear.nodes_per_element(), 4);
  EXPECT_GT(linear.element_count(), 20u);
  EXPECT_NEAR(linear.total_volume(), 1.0, 1e-12);
  for (std::size_t e = 0; e < linear.element_count(); ++e) EXPECT_GT(linear.volume(e), 0.0);

  // second order: the same corners, and each mid-edge node where TetMesh's order says
  const TetMesh quad = read_volume_mesh(tetgen_cube(dir.path, "-pqa0.05o2Q").string());
  ASSERT_EQ(quad.nodes_per_element(), 10);
  EXPECT_NEAR(quad.total_volume(), 1.0, 1e-12);
  for (std::size_t e = 0; e < quad.element_count(); ++e) {
    const auto n = quad.element(e);
    for (int k = 0; k < 6; ++k) {
      const auto [a, b] = kTet10Edges[static_cast<std::size_t>(k)];
      const Eigen::Vector3d mid = 0.5 * (quad.nodes()[n[a]] + quad.nodes()[n[b]]);
      ASSERT_LT((quad.nodes()[n[4 + k]] - mid).norm(), 1e-12) << "element " << e;
    }
  }
}

// the file's error: its message must name the file and the line:column, the field and
// the reason
void expect_refused(const fs::path& path, const std::string& text, int line,
                    const std::string& field, const std::string& reason) {
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    read_volume_mesh(path.string());
    ADD_FAILURE() << path << " was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

const char* kGmshHead = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const char* kGmshNodes =
    "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";  // lines 4 .. 10

TEST(VolumeMeshFile, BadGmshFilesAreRefusedAtTheirLine) {
  hapto_test::ScratchDir dir("volume_bad_gmsh");
  const fs::path f = dir.path / "bad.msh";
  const std::string head = kGmshHead, nodes = kGmshNodes;
  expect_refused(f, "$MeshFormat\n2.2 1 8\n", 2, "file-type", "binary");
  expect_refused(f, "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", 2, "version", "not read");
  // (the fuzz target's first finding: a version beyond any int was cast to one)
  expect_refused(f, "$MeshFormat\n4e+16 0 8\n$EndMeshFormat\n", 2, "version", "not read");
  expect_refused(f, head + nodes + "$Elements\n1\n1 4 2 0 1 1 2 3 9\n$EndElements\n", 13,
                 "$Elements node", "node 9 is not in $Nodes");
  expect_refused(f, head + nodes + "$Elements\n1\n1 5 2 0 1 1 2 3 4 1 2 3 4\n$EndElements\n", 13,
                 "$Elements type", "element type 5 is not read");
  // inverted: corners 1 and 2 swapped
  expect_refused(f, head + nodes + "$Elements\n1\n7 4 2 0 1 2 1 3 4\n$EndElements\n", 13, "element",
                 "inverted");
  expect_refused(f, head + "$Nodes\n2\n1 0 0 x\n", 6, "coordinate", "is not a number");
  expect_refused(f, head + nodes + "$Elements\n2\n1 4 2 0 1 1 2 3 4\n", 14, "$Elements",
                 "the file ends");
  expect_refused(f, head + "$Nodes\n1\n1 0 0 0\n1 1 1 1\n$EndNodes\n", 7, "$Nodes",
                 "expected '$EndNodes'");
  expect_refused(f, "$Nodes\n", 1, "$MeshFormat", "does not start with $MeshFormat");
}

TEST(VolumeMeshFile, BadVtkAndTetgenFilesAreRefusedAtTheirLine) {
  hapto_test::ScratchDir dir("volume_bad_vtk");
  const std::string head =
      "# vtk DataFile Version 4.2\n\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "POINTS 4 double\n0 0 0 1 0 0\n0 1 0 0 0 1\n";  // lines 1 .. 7 (an empty title)
  const fs::path v = dir.path / "bad.vtk";
  expect_refused(v, head + "CELLS 1 9\n8 0 1 2 3 0 1 2 3\nCELL_TYPES 1\n12\n", 11, "CELL_TYPES",
                 "cell type 12 is not read");
  expect_refused(v, head + "CELLS 1 5\n4 0 1 2 7\nCELL_TYPES 1\n10\n", 9, "CELLS",
                 "point index 7 is out of range");
  expect_refused(v, head + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 2\n10\n", 10, "CELL_TYPES count",
                 "differs from the number of cells");
  expect_refused(v, "# vtk DataFile Version 4.2\nt\nBINARY\n", 3, "format", "binary");
  expect_refused(v, "solid x\n", 1, "header", "not a VTK legacy file");
  expect_refused(v, "# vtk DataFile Version 1e300\n", 1, "version", "not a VTK legacy version");

  // TetGen: a point no tetrahedron uses is refused at its line of the .node file
  const fs::path node = dir.path / "bad.node", ele = dir.path / "bad.ele";
  {
    std::ofstream n(node);
    n << "# five points\n5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 5 5 5\n";
  }
  expect_refused(ele, "1 4 0\n0 0 1 2 3\n", 7, "point", "used by no tetrahedron");
  try {
    read_volume_mesh(ele.string());
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), node.string());  // the .node file, where the point is
  }
  expect_refused(ele, "1 4 0\n0 0 1 2 9\n", 2, "tetrahedron node", "point 9 is not in");
  expect_refused(ele, "1 8 0\n", 1, "nodes per tetrahedron", "4 or 10");
}

TEST(VolumeMeshFile, ANameWithoutAKnownExtensionIsRefused) {
  EXPECT_FALSE(is_volume_mesh_file("liver.stl"));
  EXPECT_TRUE(is_volume_mesh_file("liver.MSH"));
  EXPECT_THROW(read_volume_mesh("liver.stl"), InputError);
  EXPECT_THROW(read_volume_mesh("/nonexistent/liver.msh"), InputError);
}

}  // namespace
}  // namespace hapto::engine
