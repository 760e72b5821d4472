// mesh_import_clean.cpp: welding and cleaning, linear in the mesh size.
//
// welding hashes each vertex's grid cell (the tolerance's size) into an open-addressing
// table; duplicate triangles and edges are found by bucketing on their smallest vertex
// (a counting sort), so a 4M-triangle mesh cleans without a node-based hash map.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <tuple>

#include <Eigen/Geometry>

#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine {

namespace {

using Tri = std::array<std::uint32_t, 3>;

struct Cell {
  std::int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};

std::uint64_t mix(std::uint64_t h) {
  // splitmix64's finaliser
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBULL;
  return h ^ (h >> 31);
}

std::uint64_t cell_hash(const Cell& c) {
  return mix(static_cast<std::uint64_t>(c.x) ^
             mix(static_cast<std::uint64_t>(c.y) ^ mix(static_cast<std::uint64_t>(c.z))));
}

// items grouped by a key in [0, n): offsets (n + 1) and the items in key order, stable
struct Buckets {
  std::vector<std::uint32_t> offset, item;
};

template <class KeyOf>
Buckets bucket(std::size_t n_keys, std::size_t n_items, KeyOf key_of) {
  Buckets b;
  b.offset.assign(n_keys + 1, 0);
  for (std::size_t i = 0; i < n_items; ++i) ++b.offset[key_of(i) + 1];
  for (std::size_t k = 0; k < n_keys; ++k) b.offset[k + 1] += b.offset[k];
  b.item.resize(n_items);
  std::vector<std::uint32_t> next(b.offset.begin(), b.offset.end() - 1);
  for (std::size_t i = 0; i < n_items; ++i) {
    b.item[next[key_of(i)]++] = static_cast<std::uint32_t>(i);
  }
  return b;
}

// sort a small range by a key, stable (insertion sort; std::stable_sort for long ranges)
template <class It, class Less>
void sort_small(It first, It last, Less less) {
  if (last - first < 2) return;  // nothing to sort (and first + 1 would leave an empty range)
  if (last - first > 32) {
    std::stable_sort(first, last, less);
    return;
  }
  for (It i = first + 1; i < last; ++i) {
    for (It j = i; j > first && less(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
  }
}

}  // namespace

MeshCleanReport clean_mesh(TriangleMesh& mesh, double weld_tolerance_rel) {
  MeshCleanReport rep;
  rep.input_triangles = mesh.triangles.size();
  // weld: vertices in the same grid cell of the tolerance's size become one. The table
  // holds (hash tag << 32 | kept vertex + 1); slots are prefetched a few vertices ahead,
  // since on a large soup nearly every probe misses the cache
  const double tol = std::max(1e-12, weld_tolerance_rel * mesh.scale());
  const std::size_t nv = mesh.vertices.size();
  auto cell_of = [inv = 1.0 / tol](const Eigen::Vector3f& v) {
    auto q = [inv](float x) {
      const double y = static_cast<double>(x) * inv;
      if (!(std::abs(y) < 9e18)) return std::numeric_limits<std::int64_t>::max();  // NaN, huge
      return static_cast<std::int64_t>(y + (y >= 0.0 ? 0.5 : -0.5));               // as llround
    };
    return Cell{q(v.x()), q(v.y()), q(v.z())};
  };
  std::vector<std::uint64_t> hashes(nv);
  for (std::size_t i = 0; i < nv; ++i) hashes[i] = cell_hash(cell_of(mesh.vertices[i]));
  // sized for a soup (about six uses a vertex), doubled while over half full
  std::size_t cap = 16;
  while (cap < nv / 2) cap *= 2;
  std::vector<std::uint64_t> table(cap, 0);
  std::vector<std::uint64_t> kept_hash;
  std::vector<std::uint32_t> remap(nv);
  std::vector<Eigen::Vector3f> kept;
  constexpr std::size_t kAhead = 16;
  for (std::size_t i = 0; i < nv; ++i) {
    if (2 * kept.size() >= cap) {
      cap *= 2;
      table.assign(cap, 0);
      for (std::size_t k = 0; k < kept.size(); ++k) {
        std::size_t slot = kept_hash[k] & (cap - 1);
        while (table[slot] != 0) slot = (slot + 1) & (cap - 1);
        table[slot] = (kept_hash[k] >> 32) << 32 | (k + 1);
      }
    }
    const std::size_t mask = cap - 1;
    if (i + kAhead < nv) __builtin_prefetch(&table[hashes[i + kAhead] & mask]);
    const Eigen::Vector3f& v = mesh.vertices[i];
    const Cell c = cell_of(v);
    const std::uint64_t tag = hashes[i] >> 32;
    std::size_t slot = hashes[i] & mask;
    for (; table[slot] != 0; slot = (slot + 1) & mask) {
      const std::uint64_t e = table[slot];
      if (e >> 32 == tag && cell_of(kept[(e & 0xFFFFFFFFu) - 1]) == c) break;
    }
    if (table[slot] == 0) {
      kept.push_back(v);
      kept_hash.push_back(hashes[i]);
      table[slot] = tag << 32 | kept.size();
    } else {
      ++rep.vertices_welded;
    }
    remap[i] = static_cast<std::uint32_t>((table[slot] & 0xFFFFFFFFu) - 1);
  }
  kept_hash = {};
  table = {};
  hashes = {};
  // triangles: remap; drop degenerate ones
  std::vector<Tri> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Tri r{remap[t[0]], remap[t[1]], remap[t[2]]};
    const Eigen::Vector3d a = kept[r[0]].cast<double>();
    const double area2 =
        (kept[r[1]].cast<double>() - a).cross(kept[r[2]].cast<double>() - a).norm();
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2] || !(area2 > tol * tol)) {
      ++rep.degenerate_dropped;
      continue;
    }
    tris.push_back(r);
  }
  remap = {};
  // duplicates (the same three vertices in any order): bucket by the smallest vertex,
  // sort each bucket by the other two, keep the first in file order
  {
    std::vector<Tri> sorted(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
      sorted[i] = tris[i];
      std::sort(sorted[i].begin(), sorted[i].end());
    }
    Buckets b = bucket(kept.size(), tris.size(), [&](std::size_t i) { return sorted[i][0]; });
    std::vector<char> dup(tris.size(), 0);
    for (std::size_t k = 0; k + 1 < b.offset.size(); ++k) {
      const auto first = b.item.begin() + b.offset[k], last = b.item.begin() + b.offset[k + 1];
      if (last - first < 2) continue;
      sort_small(first, last, [&](std::uint32_t x, std::uint32_t y) {
        return std::tie(sorted[x][1], sorted[x][2]) < std::tie(sorted[y][1], sorted[y][2]);
      });
      for (auto it = first + 1; it < last; ++it) {
        if (sorted[*it][1] == sorted[*(it - 1)][1] && sorted[*it][2] == sorted[*(it - 1)][2]) {
          // equal runs are in file order (stable), so the earlier one is kept
          dup[*it] = 1;
        }
      }
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (dup[i] != 0) {
        ++rep.duplicate_dropped;
      } else {
        tris[w++] = tris[i];
      }
    }
    tris.resize(w);
  }
  // edges: one triangle is open, three or more is non-manifold
  {
    const std::size_t ne = tris.size() * 3;
    auto lo = [&](std::size_t e) {
      const Tri& t = tris[e / 3];
      return std::min(t[e % 3], t[(e + 1) % 3]);
    };
    auto hi = [&](std::size_t e) {
      const Tri& t = tris[e / 3];
      return std::max(t[e % 3], t[(e + 1) % 3]);
    };
    Buckets b = bucket(kept.size(), ne, lo);
    std::vector<std::uint32_t> other;
    for (std::size_t k = 0; k + 1 < b.offset.size(); ++k) {
      other.clear();
      for (std::uint32_t i = b.offset[k]; i < b.offset[k + 1]; ++i) other.push_back(hi(b.item[i]));
      sort_small(other.begin(), other.end(), std::less<>());
      for (std::size_t i = 0; i < other.size();) {
        std::size_t j = i + 1;
        while (j < other.size() && other[j] == other[i]) ++j;
        if (j - i == 1) ++rep.open_edges;
        if (j - i >= 3) ++rep.non_manifold_edges;
        i = j;
      }
    }
  }
  mesh.vertices.swap(kept);
  mesh.triangles.swap(tris);
  compute_vertex_normals(mesh);
  return rep;
}

}  // namespace hapto::engine
