// mesh_import_internal.hpp: helpers shared by the mesh readers (not installed).
#pragma once

#include <string>

namespace hapto::engine::detail {

// the whole file (a regular file within kMaxMeshFileBytes); InputError naming the path
// when it cannot be opened or read
std::string read_whole_file(const std::string& path);

// a .gltf or .glb file's node graph (mesh_import_gltf.cpp): InputError at the reference of a
// node with several parents, of a cycle, or of a scene root that is also a child
void check_gltf_node_graph(const std::string& path);

}  // namespace hapto::engine::detail
