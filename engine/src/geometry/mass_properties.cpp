// mass_properties.cpp: volume integrals over closed meshes; analytic primitives.
#include "hapto/engine/geometry/mass_properties.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace hapto::engine {

namespace {

constexpr double kPi = 3.141592653589793;

double mass_from(double volume, double mass_kg, double density) {
  if (mass_kg > 0.0) return mass_kg;
  if (density > 0.0) return density * volume;
  throw std::invalid_argument("mass properties: give a mass or a density");
}

}  // namespace

MassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass_kg,
                                    double density_kg_m3) {
  // signed tetrahedra from the origin: volume, first and second moments
  double V = 0.0;
  Eigen::Vector3d S = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // covariance: integral of x x^T dV
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const double v = a.dot(b.cross(c)) / 6.0;
    V += v;
    S += v * (a + b + c) / 4.0;
    // integral of x x^T over the tetrahedron (0, a, b, c)
    const Eigen::Vector3d sum = a + b + c;
    C += v / 20.0 *
         (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (!(std::abs(V) > 0.0))
    throw std::invalid_argument("mass properties: the mesh encloses no volume");
  if (V < 0.0) {  // inward winding: the same solid
    V = -V;
    S = -S;
    C = -C;
  }
  MassProperties out;
  out.volume_m3 = V;
  out.mass_kg = mass_from(V, mass_kg, density_kg_m3);
  const double rho = out.mass_kg / V;
  const Eigen::Vector3d com = S / V;
  // inertia about the centre of mass: I = rho (tr(C') 1 - C'), C' = C - V com com^T
  const Eigen::Matrix3d Cc = rho * (C - V * com * com.transpose());
  const Eigen::Matrix3d I = Cc.trace() * Eigen::Matrix3d::Identity() - Cc;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  out.inertia_B = eig.eigenvalues();
  out.X_OB.linear() = R;
  out.X_OB.translation() = com;
  return out;
}

MassProperties primitive_mass_properties(const PrimitiveDef& s, double mass_kg,
                                         double density_kg_m3) {
  MassProperties out;
  switch (s.kind) {
    case ShapeKind::sphere: {
      const double r = s.radius;
      out.volume_m3 = 4.0 / 3.0 * kPi * r * r * r;
      out.mass_kg = mass_from(out.volume_m3, mass_kg, density_kg_m3);
      out.inertia_B.setConstant(0.4 * out.mass_kg * r * r);
      break;
    }
    case ShapeKind::box: {
      const Eigen::Vector3d e = 2.0 * s.half_extent;
      out.volume_m3 = e.prod();
      out.mass_kg = mass_from(out.volume_m3, mass_kg, density_kg_m3);
      const double m = out.mass_kg / 12.0;
      out.inertia_B =
          m * Eigen::Vector3d(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                              e.x() * e.x() + e.y() * e.y());
      break;
    }
    case ShapeKind::capsule: {
      // a cylinder of length 2h along z with two half-spheres
      const double r = s.radius, h = s.half_length;
      const double v_cyl = kPi * r * r * 2.0 * h, v_sph = 4.0 / 3.0 * kPi * r * r * r;
      out.volume_m3 = v_cyl + v_sph;
      out.mass_kg = mass_from(out.volume_m3, mass_kg, density_kg_m3);
      const double m_cyl = out.mass_kg * v_cyl / out.volume_m3;
      const double m_sph = out.mass_kg - m_cyl;
      const double L = 2.0 * h;
      const double i_zz = m_cyl * r * r / 2.0 + m_sph * 0.4 * r * r;
      // half-spheres about their own centres of mass (3r/8 from the flat face), shifted
      const double i_hs = 0.4 * r * r - (3.0 * r / 8.0) * (3.0 * r / 8.0);
      const double d = h + 3.0 * r / 8.0;
      const double i_xx = m_cyl * (3.0 * r * r + L * L) / 12.0 + m_sph * (i_hs + d * d);
      out.inertia_B = Eigen::Vector3d(i_xx, i_xx, i_zz);
      break;
    }
    case ShapeKind::plane:
      throw std::invalid_argument("mass properties: a plane cannot be a dynamic body");
  }
  return out;
}

}  // namespace hapto::engine
