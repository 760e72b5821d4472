// triangle_mesh.hpp: an indexed triangle mesh in metres, and generated test shapes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace hapto::engine {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;                // [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<Eigen::Vector3f> vertex_normals;          // optional, unit, for force shading

  // length of the bounding-box diagonal [m]: the scale tolerances are relative to
  double scale() const;
  Eigen::Vector3d face_normal(std::uint32_t t) const;  // unit, from the winding
};

// area-weighted vertex normals from the faces
void compute_vertex_normals(TriangleMesh& mesh);

// a geodesic sphere: the icosahedron subdivided `levels` times (20 * 4^levels triangles),
// vertices on the sphere
TriangleMesh make_icosphere(double radius, int levels,
                            const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

// an axis-aligned box (12 triangles), normals outwards
TriangleMesh make_box(const Eigen::Vector3d& half_extent,
                      const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

// a square open shell in the plane z = z0 (two triangles per cell, n x n cells)
TriangleMesh make_plate(double half_size, double z0, int n = 1);

}  // namespace hapto::engine
