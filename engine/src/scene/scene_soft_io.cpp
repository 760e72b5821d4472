// scene_soft_io.cpp: an object's `soft:` map -> SoftObjectDef, every key located and bounded.
#include <cmath>
#include <memory>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/soft_object_def.hpp"
#include "scene_located.hpp"

namespace hapto::engine {

namespace {

constexpr double kLen = 100.0;  // [m] bound on positions and sizes, as scene_io.cpp's
constexpr double kPi = 3.14159265358979323846;
// `damping` is the damping ratio of a mode at this frequency; it sets Rayleigh's beta
constexpr double kDampingFrequencyHz = 10.0;

using detail::where;

// E and nu of the body or an inclusion, bounded as tissue and rubber are
double read_youngs(MapReader& m) { return m.number("youngs_modulus_pa", 10.0, 1e9, "Pa"); }
double read_poisson(MapReader& m, double fallback) {
  return m.number_or("poisson_ratio", fallback, -0.99, 0.499, "");
}

SoftFixedDef read_fixed(MapReader f) {
  SoftFixedDef d;
  const int kinds = int(f.has("below_z_m")) + int(f.has("box")) + int(f.has("touching"));
  if (kinds != 1) f.fail("", "needs exactly one of below_z_m, box or touching");
  if (f.has("below_z_m")) {
    d.kind = SoftFixedDef::Kind::below_z;
    d.at = where(f, "below_z_m");
    d.below_z_m = f.number("below_z_m", -kLen, kLen, "m");
  } else if (f.has("box")) {
    d.kind = SoftFixedDef::Kind::box;
    d.at = where(f, "box");
    MapReader b = f.child("box");
    d.min_m = b.vec3("min_m", -kLen, kLen, "m");
    d.max_m = b.vec3("max_m", -kLen, kLen, "m");
    if (!(d.min_m.array() < d.max_m.array()).all()) {
      b.fail("max_m", "must be above min_m along every axis");
    }
    b.finish();
  } else {
    d.kind = SoftFixedDef::Kind::touching;
    d.at = where(f, "touching");
    d.touching = f.text("touching");
  }
  f.finish();
  return d;
}

SoftInclusionDef read_inclusion(MapReader m, double poisson) {
  SoftInclusionDef d;
  d.at = where(m, "");
  d.shape = m.choice_or("shape", "sphere", {"sphere", "box"}) == "sphere"
                ? SoftInclusionDef::Shape::sphere
                : SoftInclusionDef::Shape::box;
  d.centre_m = m.vec3("centre_m", -kLen, kLen, "m");
  if (d.shape == SoftInclusionDef::Shape::sphere) {
    if (m.has("half_extent_m")) m.fail("half_extent_m", "is for a box: a sphere takes radius_m");
    d.radius_m = m.number("radius_m", 1e-5, kLen, "m");
  } else {
    if (m.has("radius_m")) m.fail("radius_m", "is for a sphere: a box takes half_extent_m");
    d.half_extent_m = m.vec3("half_extent_m", 1e-5, kLen, "m");
  }
  d.youngs_modulus_pa = read_youngs(m);
  d.poisson_ratio = read_poisson(m, poisson);
  m.finish();
  return d;
}

}  // namespace

void read_soft_object(MapReader& o, ObjectDef& obj) {
  auto def = std::make_shared<SoftObjectDef>();
  SoftObjectDef& d = *def;
  d.at = where(o, "soft");
  MapReader s = o.child("soft");
  // a soft object is moved by its own nodes, not by Bullet
  if (obj.body.dynamic) {
    s.fail("",
           "a soft object cannot also be a dynamic body: leave out body (or give "
           "body.dynamic: false)");
  }
  if (obj.source == ObjectDef::Source::primitive && obj.primitive.kind != ShapeKind::box &&
      obj.primitive.kind != ShapeKind::sphere) {
    s.fail("", "a soft primitive must be a box or a sphere (" + obj.name + " is not a solid one)");
  }
  SoftMaterialDef& m = d.material;
  m.youngs_modulus_pa = read_youngs(s);
  m.poisson_ratio = read_poisson(s, m.poisson_ratio);
  m.density_kg_m3 = s.number_or("density_kg_m3", m.density_kg_m3, 1.0, 1e5, "kg/m^3");
  if (s.has("damping") && s.has("rayleigh_beta_s")) {
    s.fail("damping", "gives both damping and rayleigh_beta_s (damping sets beta): keep one");
  }
  if (s.has("damping")) {
    const double zeta = s.number("damping", 0.0, 10.0, "");
    m.rayleigh_beta_s = zeta / (kPi * kDampingFrequencyHz);  // zeta = beta w / 2 at 10 Hz
  }
  m.rayleigh_beta_s = s.number_or("rayleigh_beta_s", m.rayleigh_beta_s, 0.0, 10.0, "s");
  m.rayleigh_alpha_per_s = s.number_or("rayleigh_alpha_per_s", 0.0, 0.0, 1e4, "1/s");
  // the volume mesh: a lattice at resolution_m, or a file
  if (s.has("resolution_m") == s.has("volume_mesh")) {
    s.fail("",
           "needs exactly one of resolution_m (a lattice clipped to the surface) or "
           "volume_mesh (a file)");
  }
  if (s.has("resolution_m")) {
    d.resolution_at = where(s, "resolution_m");
    d.resolution_m = s.number("resolution_m", 1e-4, 1.0, "m");
  } else {
    d.volume_mesh_at = where(s, "volume_mesh");
    d.volume_mesh = s.text("volume_mesh");
    if (d.volume_mesh.empty()) s.fail("volume_mesh", "is empty");
  }
  d.element_at = where(s, "element");
  d.nodes_per_element = s.choice_or("element", "tet4", {"tet4", "tet10"}) == "tet4" ? 4 : 10;
  d.step_at = where(s, "step_s");
  d.step_s = s.number_or("step_s", 0.0, 1e-4, 0.1, "s");
  if (s.has("fixed")) {
    for (MapReader& f : s.maps("fixed")) d.fixed.push_back(read_fixed(std::move(f)));
  }
  for (MapReader& i : s.maps("inclusions")) {
    d.inclusions.push_back(read_inclusion(std::move(i), m.poisson_ratio));
  }
  s.finish();
  obj.soft = std::move(def);
}

}  // namespace hapto::engine
