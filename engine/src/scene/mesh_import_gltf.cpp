// mesh_import_gltf.cpp: the glTF node graph, checked before assimp expands it.
//
// assimp 5.2 copies a node's subtree once for every parent that lists it, so nodes that
// share children level after level (a DAG) double the scene per level: 20 levels of a
// 1.5 kB file took 2.5 GB. A node listing itself as an ancestor recurses without end. The
// JSON (of a .gltf, or the JSON chunk of a .glb) is scanned here, keeping only the node
// graph (glTF 2: integer indices in arrays; glTF 1: string ids in objects), and a node
// with more than one parent, a root that is also a child, or a cycle is refused at its
// line and column. JSON that does not scan is left to assimp's parser to refuse.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hapto/core/errors.hpp"
#include "hapto/core/input_files.hpp"
#include "hapto/engine/scene/asset_files.hpp"
#include "mesh_import_internal.hpp"

namespace hapto::engine::detail {

namespace {

constexpr int kMaxJsonDepth = 256;  // deeper JSON is left to assimp (which refuses it)

bool one_of(const char* set, char c) { return c != '\0' && std::strchr(set, c) != nullptr; }

// a reference to a node: its id, where it is written
struct NodeRef {
  std::string id;
  std::size_t at = 0;
};

struct NodeGraph {
  std::vector<std::string> nodes;                        // ids in file order
  std::map<std::string, std::vector<NodeRef>> children;  // by parent id
  std::vector<std::vector<NodeRef>> scene_roots;
};

// a forward scan over JSON text; every function returns false on malformed JSON
class JsonScan {
 public:
  explicit JsonScan(const std::string& text) : s_(text) {}

  std::size_t at() const { return i_; }

  bool skip_value(int depth) {
    space();
    if (depth > kMaxJsonDepth || i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '"') return string(nullptr);
    if (c == '{') return object(depth, [&](const std::string&) { return skip_value(depth + 1); });
    if (c == '[') return array(depth, [&] { return skip_value(depth + 1); });
    // a number, true, false or null
    const std::size_t start = i_;
    while (i_ < s_.size() && one_of("+-.0123456789eEtruefalsn", s_[i_])) ++i_;
    return i_ > start;
  }

  // an id: a string (glTF 1) or a whole number (glTF 2); anything else is skipped
  bool id(std::optional<std::string>& out) {
    space();
    out.reset();
    if (i_ < s_.size() && s_[i_] == '"') {
      std::string v;
      if (!string(&v)) return false;
      out = v;
      return true;
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
    if (i_ > start && (i_ >= s_.size() || !one_of(".eE", s_[i_]))) {
      out = s_.substr(start, i_ - start);
      return true;
    }
    i_ = start;
    return skip_value(1);
  }

  // an array of ids with where each is written (a non-array is skipped)
  bool ids(std::vector<NodeRef>& out, int depth) {
    space();
    if (i_ >= s_.size() || s_[i_] != '[') return skip_value(depth);
    return array(depth, [&] {
      space();
      const std::size_t where = i_;
      std::optional<std::string> v;
      if (!id(v)) return false;
      if (v) out.push_back({*v, where});
      return true;
    });
  }

  // { "key": value, ... }: on_key(key) reads the value
  template <class OnKey>
  bool object(int depth, OnKey on_key) {
    space();
    if (depth > kMaxJsonDepth || i_ >= s_.size() || s_[i_] != '{') return false;
    ++i_;
    space();
    if (close('}')) return true;
    for (;;) {
      std::string key;
      space();
      if (!string(&key)) return false;
      space();
      if (i_ >= s_.size() || s_[i_++] != ':') return false;
      if (!on_key(key)) return false;
      space();
      if (i_ >= s_.size()) return false;
      if (close('}')) return true;
      if (s_[i_++] != ',') return false;
    }
  }

  // [ value, ... ]: on_item() reads each
  template <class OnItem>
  bool array(int depth, OnItem on_item) {
    space();
    if (depth > kMaxJsonDepth || i_ >= s_.size() || s_[i_] != '[') return false;
    ++i_;
    space();
    if (close(']')) return true;
    for (;;) {
      if (!on_item()) return false;
      space();
      if (i_ >= s_.size()) return false;
      if (close(']')) return true;
      if (s_[i_++] != ',') return false;
    }
  }

  bool is_next(char c) {
    space();
    return i_ < s_.size() && s_[i_] == c;
  }

 private:
  // the closing bracket c, consumed
  bool close(char c) {
    if (i_ >= s_.size() || s_[i_] != c) return false;
    ++i_;
    return true;
  }

  void space() {
    while (i_ < s_.size() && one_of(" \t\r\n", s_[i_])) ++i_;
  }

  // a string; escapes are kept as written (ids are compared as written)
  bool string(std::string* out) {
    if (i_ >= s_.size() || s_[i_] != '"') return false;
    const std::size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != '"') i_ += s_[i_] == '\\' ? 2 : 1;
    if (i_ >= s_.size()) return false;
    if (out != nullptr) *out = s_.substr(start, i_ - start);
    ++i_;
    return true;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

// the node graph of the JSON text (nullopt when it does not scan)
std::optional<NodeGraph> scan_node_graph(const std::string& json) {
  JsonScan js(json);
  NodeGraph g;
  // one node: its "children"
  const auto node = [&](const std::string& id) {
    g.nodes.push_back(id);
    return js.object(2, [&](const std::string& key) {
      return key == "children" ? js.ids(g.children[id], 3) : js.skip_value(3);
    });
  };
  // one scene: its "nodes"
  const auto scene = [&] {
    g.scene_roots.emplace_back();
    return js.object(2, [&](const std::string& key) {
      return key == "nodes" ? js.ids(g.scene_roots.back(), 3) : js.skip_value(3);
    });
  };
  const bool ok = js.object(0, [&](const std::string& key) {
    if (key == "nodes" && js.is_next('[')) {
      return js.array(1, [&] { return node(std::to_string(g.nodes.size())); });
    }
    if (key == "nodes" && js.is_next('{')) return js.object(1, node);
    if (key == "scenes" && js.is_next('[')) return js.array(1, scene);
    if (key == "scenes" && js.is_next('{')) {
      return js.object(1, [&](const std::string&) { return scene(); });
    }
    return js.skip_value(1);
  });
  if (!ok) return std::nullopt;
  return g;
}

// the JSON of a .gltf, or the JSON chunk of a binary glTF ("" when it has none). Of a
// binary glTF only the 20-byte header and the JSON chunk are read, never the binary chunk
// after it (a 1M-triangle GLB is 18 MB of buffer and a few hundred bytes of JSON)
std::string gltf_json(const std::string& path, std::size_t& offset) {
  offset = 0;
  const InputFile f = open_input_file(path, kMaxMeshFileBytes, "mesh file");
  std::string head(20, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f.get()));
  if (head.compare(0, 4, "glTF") != 0) return read_whole_file(path);
  const auto u32 = [&](std::size_t k) {
    std::uint32_t v = 0;
    for (int b = 3; b >= 0; --b) v = v << 8 | static_cast<unsigned char>(head[k + b]);
    return v;
  };
  if (head.size() < 20) return {};
  const std::uint32_t version = u32(4);
  // glTF 2: chunk length, type, data; glTF 1: content length, format 0, content
  offset = 20;
  const std::uint64_t length = std::min<std::uint64_t>(u32(12), kMaxMeshFileBytes);
  if (version == 2 && u32(16) != 0x4E4F534Au) return {};  // "JSON"
  if (version != 1 && version != 2) return {};
  // at most what the file holds, and never beyond the size limit
  std::string json;
  char buf[1 << 16];
  while (json.size() < length) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(sizeof buf, length - json.size()));
    const std::size_t n = std::fread(buf, 1, want, f.get());
    if (n == 0) break;
    json.append(buf, n);
  }
  if (std::ferror(f.get()) != 0) throw InputError(path, 0, 0, "", "cannot read the mesh file");
  return json;
}

}  // namespace

void check_gltf_node_graph(const std::string& path) {
  std::size_t offset = 0;
  const std::string json = gltf_json(path, offset);
  const std::optional<NodeGraph> g = scan_node_graph(json);
  if (!g) return;  // assimp's parser refuses it
  const auto fail = [&](const NodeRef& at, const std::string& field, const std::string& what) {
    int line = 1, column = 1;
    for (std::size_t k = 0; k < at.at && k < json.size(); ++k) {
      column = json[k] == '\n' ? 1 : column + 1;
      line += json[k] == '\n' ? 1 : 0;
    }
    if (offset > 0) {  // binary glTF: the JSON chunk's byte instead
      throw InputError(path, 0, 0, field, what + " (byte " + std::to_string(offset + at.at) + ")");
    }
    throw InputError(path, line, column, field, what);
  };
  // every node has one parent at most
  struct Parent {
    std::string id;
    NodeRef ref;  // where the parent lists the child
  };
  std::map<std::string, Parent> parent;
  for (const std::string& p : g->nodes) {
    const auto kids = g->children.find(p);
    if (kids == g->children.end()) continue;
    for (const NodeRef& c : kids->second) {
      const auto [first, fresh] = parent.emplace(c.id, Parent{p, c});
      if (!fresh) {
        fail(c, "nodes[" + p + "].children",
             "node " + c.id + " has several parents (nodes " + first->second.id + " and " + p +
                 "): a glTF node may have one parent");
      }
    }
  }
  // no node is its own ancestor: walk up from each node, marking the walk, until a node
  // already cleared (or a root); meeting the walk itself is a cycle
  enum class Mark { walking, cleared };
  std::map<std::string, Mark> mark;
  for (const auto& start : parent) {
    std::vector<std::string> walk;
    std::string n = start.first;
    while (mark.count(n) == 0) {
      mark[n] = Mark::walking;
      walk.push_back(n);
      const auto up = parent.find(n);
      if (up == parent.end()) break;
      n = up->second.id;
      if (mark.count(n) > 0 && mark[n] == Mark::walking) {
        const Parent& p = parent[n];
        fail(p.ref, "nodes[" + p.id + "].children",
             "node " + n + " is its own ancestor: the node graph has a cycle");
      }
    }
    for (const std::string& w : walk) mark[w] = Mark::cleared;
  }
  // a scene's roots are distinct and nobody's child
  for (std::size_t s = 0; s < g->scene_roots.size(); ++s) {
    const std::string field = "scenes[" + std::to_string(s) + "].nodes";
    std::map<std::string, int> seen;
    for (const NodeRef& r : g->scene_roots[s]) {
      const auto p = parent.find(r.id);
      if (p != parent.end()) {
        fail(r, field, "node " + r.id + " is a scene's root and a child of node " + p->second.id);
      }
      if (++seen[r.id] > 1) fail(r, field, "node " + r.id + " is listed twice among the roots");
    }
  }
}

}  // namespace hapto::engine::detail
