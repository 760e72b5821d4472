// mesh_import_refs_test.cpp: what a mesh file makes hapto open and expand.
//
// Properties: a glTF node graph in which nodes share children (a DAG, which assimp 5.2
// expands level by level), a cycle, or a scene root that is also a child is refused at the
// node's reference, while a tree instancing one mesh twice loads both copies; every file a
// mesh references (an OBJ's mtllib, a glTF buffer) must be a regular file (a FIFO with a
// writer waiting on it is never opened) under the asset root (a mtllib beside the root,
// /etc/passwd, a symlink out of the root are refused, naming the mesh and the file).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "tests/engine/mesh_refusal.hpp"
#include "tests/fifo_writer.hpp"
#include "tests/scratch_dir.hpp"

namespace hapto::engine {
namespace {

namespace fs = std::filesystem;

// a scratch folder of this process (with a sub-folder as an asset root), removed at exit
fs::path scratch() {
  static const hapto_test::ScratchDir s("mesh_refs_test");
  fs::create_directories(s.path / "root");
  return s.path;
}

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

using test_support::refusal;

// one triangle (0,0,0) (1,0,0) (0,1,0) as 36 bytes of float positions, base64
const std::string kTriangleBase64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";

// a glTF 2 file of one triangle mesh; nodes and scene roots as given (JSON); buffer_uri
// defaults to the triangle as a data URI
std::string gltf(const std::string& nodes, const std::string& roots,
                 const std::string& buffer_uri = "") {
  const std::string uri =
      buffer_uri.empty() ? "data:application/octet-stream;base64," + kTriangleBase64 : buffer_uri;
  return "{\n\"asset\": {\"version\": \"2.0\"},\n\"scene\": 0,\n\"scenes\": [{\"nodes\": " + roots +
         "}],\n\"nodes\": " + nodes +
         ",\n\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}}]}],\n"
         "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, "
         "\"type\": \"VEC3\", \"min\": [0, 0, 0], \"max\": [1, 1, 0]}],\n"
         "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}],\n"
         "\"buffers\": [{\"byteLength\": 36, \"uri\": \"" +
         uri + "\"}]\n}\n";
}

// levels of two nodes, each listing both nodes of the next level: 2^levels paths to the leaf
std::string dag_nodes(int levels) {
  std::string nodes = "[\n";
  for (int l = 0; l < levels; ++l) {
    const std::string next =
        "{\"children\": [" + std::to_string(2 * l + 2) + ", " + std::to_string(2 * l + 3) + "]}";
    nodes += next + ",\n" + next + ",\n";
  }
  return nodes + "{\"mesh\": 0},\n{\"mesh\": 0}\n]";
}

TEST(GltfNodeGraph, SharedChildrenCyclesAndChildRootsAreRefusedAtTheReference) {
  // 12 levels: 4096 copies of the leaf in assimp 5.2 (20 levels took 2.5 GB and 9.5 s)
  const std::string dag = write(scratch() / "dag.gltf", gltf(dag_nodes(12), "[0, 1]"));
  std::string what = refusal(dag);
  // node 2 is listed by node 0 (line 6) and again by node 1 (line 7, column 15)
  EXPECT_NE(what.find(dag + ":7:15: nodes[1].children: node 2 has several parents (nodes 0 "
                            "and 1)"),
            std::string::npos)
      << what;
  // the same graph as binary glTF: located at the JSON chunk's byte
  std::string json = gltf(dag_nodes(12), "[0, 1]");
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const auto u32 = [](std::size_t v) {
    std::string b(4, '\0');
    for (int k = 0; k < 4; ++k) b[static_cast<std::size_t>(k)] = static_cast<char>(v >> (8 * k));
    return b;
  };
  const std::string glb = write(scratch() / "dag.glb", "glTF" + u32(2) + u32(20 + json.size()) +
                                                           u32(json.size()) + "JSON" + json);
  what = refusal(glb);
  EXPECT_NE(what.find(glb + ": nodes[1].children: node 2 has several parents"), std::string::npos)
      << what;
  EXPECT_NE(what.find("(byte "), std::string::npos) << what;
  // a cycle: node 1 is node 0's child and its parent
  const std::string cycle =
      write(scratch() / "cycle.gltf",
            gltf("[{\"children\": [1]}, {\"children\": [0], \"mesh\": 0}, {\"mesh\": 0}]", "[2]"));
  what = refusal(cycle);
  EXPECT_NE(what.find("its own ancestor: the node graph has a cycle"), std::string::npos) << what;
  EXPECT_NE(what.find(cycle + ":"), std::string::npos) << what;
  // a root that is also a child, and a root listed twice
  const std::string child_root =
      write(scratch() / "child_root.gltf", gltf("[{\"children\": [1]}, {\"mesh\": 0}]", "[0, 1]"));
  what = refusal(child_root);
  EXPECT_NE(what.find("scenes[0].nodes: node 1 is a scene's root and a child of node 0"),
            std::string::npos)
      << what;
  const std::string twice = write(scratch() / "twice.gltf", gltf("[{\"mesh\": 0}]", "[0, 0]"));
  EXPECT_NE(refusal(twice).find("node 0 is listed twice among the roots"), std::string::npos)
      << refusal(twice);
  // a tree instancing the mesh twice (one moved 2 m along x) loads both copies
  const std::string tree = write(
      scratch() / "tree.gltf",
      gltf("[{\"children\": [1, 2]}, {\"mesh\": 0}, {\"mesh\": 0, \"translation\": [2, 0, 0]}]",
           "[0]"));
  ASSERT_EQ(refusal(tree), "");
  EXPECT_EQ(import_mesh(tree).triangles.size(), 2u);
}

TEST(MeshReferences, AGltfBufferThatIsAFifoIsRefusedWithoutOpeningIt) {
  // the writer would hand a reader a valid buffer: a reader that opens the FIFO loads it
  const fs::path dir = scratch() / "root";
  const hapto_test::FifoWriter fifo((dir / "buffer.bin").string(), std::string(36, '\0'));
  const std::string mesh =
      write(dir / "fifo_buffer.gltf", gltf("[{\"mesh\": 0}]", "[0]", "buffer.bin"));
  const std::string what = refusal(mesh);
  EXPECT_NE(what.find(mesh + ": a file it references is refused: " + fifo.path() +
                      ": the mesh file is a FIFO, not a regular file"),
            std::string::npos)
      << what;
}

TEST(MeshReferences, FilesOutsideTheMeshFolderAreNeverOpened) {
  const fs::path dir = scratch() / "root";
  // a material library beside the root: valid, so a reader that opens it loads the mesh
  write(scratch() / "outside.mtl", "newmtl m\nKd 1 0 0\n");
  const std::string obj = write(dir / "mtllib.obj",
                                "mtllib ../outside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\n"
                                "f 1 2 3\n");
  std::string what = refusal(obj);
  EXPECT_NE(what.find(obj + ": a file it references is refused: "), std::string::npos) << what;
  EXPECT_NE(what.find("outside.mtl: outside the asset root " + fs::canonical(dir).string()),
            std::string::npos)
      << what;
  // /etc/passwd as a glTF buffer (assimp puts the mesh's folder in front of a uri)
  const std::string passwd = write(
      dir / "passwd.gltf", gltf("[{\"mesh\": 0}]", "[0]", "../../../../../../../../etc/passwd"));
  what = refusal(passwd);
  EXPECT_NE(what.find("/etc/passwd: outside the asset root"), std::string::npos) << what;
  // a symlink inside the folder that leads out of it
  fs::create_symlink(scratch() / "outside.mtl", dir / "link.mtl");
  const std::string linked =
      write(dir / "link.obj", "mtllib link.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  what = refusal(linked);
  EXPECT_NE(what.find("link.mtl: outside the asset root"), std::string::npos) << what;
  // the same library inside the folder loads
  write(dir / "inside.mtl", "newmtl m\nKd 1 0 0\n");
  const std::string fine = write(dir / "inside.obj",
                                 "mtllib inside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\n"
                                 "f 1 2 3\n");
  EXPECT_EQ(refusal(fine), "");
}

TEST(MeshReferences, TheAssetRootBoundsReferencesAndDevicesAreRefusedUnderIt) {
  // under the root "/" everything lies under the root: /dev/zero is refused as a device
  const std::string mesh =
      write(scratch() / "root" / "zero.gltf",
            gltf("[{\"mesh\": 0}]", "[0]", "../../../../../../../../dev/zero"));
  MeshImportDef def;
  def.asset_root = "/";
  try {
    import_mesh(mesh, def);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dev/zero: the mesh file is a character device"),
              std::string::npos)
        << e.what();
  }
  // a root above the mesh's folder lets it reference a file beside it
  def.asset_root = scratch().string();
  write(scratch() / "beside.mtl", "newmtl m\nKd 1 0 0\n");
  const std::string obj =
      write(scratch() / "root" / "beside.obj",
            "mtllib ../beside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  EXPECT_NO_THROW(import_mesh(obj, def));
}

}  // namespace
}  // namespace hapto::engine
