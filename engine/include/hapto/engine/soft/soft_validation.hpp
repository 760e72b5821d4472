// soft_validation.hpp: the FEM against closed-form elasticity (docs/soft.md), the problems
// behind the tests and the `hapto soft` commands (issue 15), keys as the issue names them.
//
//   solve_cantilever  a beam clamped at x = 0, a static tip load F along -z spread over the
//                     end face (its consistent nodal loads); the tip deflection (the load's
//                     work-conjugate average of -u_z) against Euler-Bernoulli F L^3 / (3 E I);
//   solve_indentation a rigid sphere pressed D into a block whose base is fixed (a quarter
//                     of it, with symmetry planes x = 0 and y = 0), frictionless contact solved
//                     exactly on the surface nodes (the compliance of the candidates from one
//                     factorization, then an active-set LCP); the force against Hertz;
//   patch_test        u = G X held on the boundary nodes, solved inside: the worst interior
//                     node's error relative to the largest |G X|;
//   rotation_test     x = Q X + t: the co-rotated elastic force's largest node force relative
//                     to the largest the linear model gives for the same motion;
//   make_jittered_box_tets  the meshes of those two: a box grid with its interior nodes moved
//                     at random (seeded), so that the tests do not pass on a regular grid alone.
// All are small-strain static solves (the beam and Hertz are small-strain theories).
#pragma once

#include <cstddef>
#include <random>

#include <Eigen/Core>

#include "hapto/engine/soft/soft_material.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {

struct BeamDef {
  double length_m = 0.1;
  double width_m = 0.01;
  double height_m = 0.01;
  double youngs_modulus_pa = 100e3;
  double poisson_ratio = 0.3;
  double load_n = 0.01;
  double resolution_m = 0.0;  // the cell edge; <= 0: the default, height / 2
  int nodes_per_element = TetMesh::kQuadratic;
};

struct BeamResult {
  double tip_deflection_m = 0.0;
  double euler_bernoulli_m = 0.0;
  double relative_error = 0.0;  // (tip - euler_bernoulli) / euler_bernoulli
  std::size_t elements = 0, nodes = 0;
  double solve_ms = 0.0;  // assembly, factorization and solve
};

// throws hapto::InputError (file "beam") naming a bad field
BeamResult solve_cantilever(const BeamDef& def);

struct IndentDef {
  double youngs_modulus_pa = 10e3;
  double poisson_ratio = 0.3;
  double indenter_radius_m = 0.01;
  double depth_m = 0.0005;
  double block_size_m = 0.0;  // the quarter block's edge (half the full block's width and
                              // its depth); <= 0: 40 sqrt(R D) (a rigid base nearer
                              // stiffens the block: docs/soft.md)
  double resolution_m = 0.0;  // the cell edge under the indenter; <= 0: sqrt(R D) / 2
  double grading = 2.0;       // the growth of the cells beyond 1.2 sqrt(R D) (>= 1)
  int nodes_per_element = TetMesh::kQuadratic;
};

struct IndentResult {
  double force_n = 0.0;
  double hertz_n = 0.0;  // 4/3 E / (1 - nu^2) sqrt(R) D^(3/2)
  double relative_error = 0.0;
  double contact_radius_m = 0.0;        // the outermost surface node in contact
  double hertz_contact_radius_m = 0.0;  // sqrt(R D)
  std::size_t contact_nodes = 0;        // in the quarter model
  std::size_t elements = 0, nodes = 0;  // of the quarter model
  double solve_ms = 0.0;
};

// throws hapto::InputError (file "indent") naming a bad field
IndentResult solve_indentation(const IndentDef& def);

// the largest relative error at the nodes that are not on the mesh's bounding box
// (a box mesh: its boundary) with u = gradient * X held on the box's faces
double patch_test(const TetMesh& mesh, const SoftMaterialDef& material,
                  const Eigen::Matrix3d& gradient);
double rotation_test(const TetMesh& mesh, const SoftMaterialDef& material,
                     const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

// make_box_tets(lo, hi, resolution_m) with every node off the box's faces moved by
// jitter * resolution_m * (u, v, w), u, v, w uniform in [-1, 1) drawn from rng in node order
// (x, then y, then z of each node); 10-node elements get their mid-edge nodes after the move
// (straight edges). The tests and `hapto soft patch` use jitter 0.2. A jitter that inverts an
// element is refused by TetMesh (the element named); throws hapto::InputError (file
// "jittered box", field "jitter") for a jitter < 0 or not finite, and (field
// "nodes_per_element") for anything but 4 or 10.
TetMesh make_jittered_box_tets(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               double resolution_m, double jitter, int nodes_per_element,
                               std::mt19937& rng);

}  // namespace hapto::engine
