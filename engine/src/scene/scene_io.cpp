// scene_io.cpp: YAML -> SceneDef, every key checked and located.
#include <cmath>
#include <filesystem>
#include <limits>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/engine/scene/scene_def.hpp"
#include "hapto/engine/scene/soft_object_def.hpp"
#include "scene_located.hpp"

namespace hapto::engine {

namespace {

constexpr double kLen = 100.0;      // [m] bound on positions and sizes
constexpr double kStiffness = 1e6;  // [N/m]
constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d rotation_deg(const Eigen::Vector3d& deg) {
  // Rot(x) Rot(y) Rot(z), as the wrist of eq. (3)
  return (Eigen::AngleAxisd(deg.x() * kPi / 180.0, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(deg.y() * kPi / 180.0, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg.z() * kPi / 180.0, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

using detail::where;

// a device name device::parse_device_spec takes (sim, sim:MODEL.yaml, ideal, serial:PATH)
void check_device_name(const MapReader& d, const std::string& name) {
  int line = 0, column = 0;
  d.locate("name", line, column);
  device::parse_device_spec(name, d.file(), line, column, d.path() + ".name");
}

// `color` (linear RGB in [0, 1]) of a display or a light map into color. The old spelling
// `colour` still loads, the same value, with a warning naming its file, line and field; a
// map that gives both is refused.
void read_color(MapReader& m, Eigen::Vector3d& color, std::vector<std::string>& warnings) {
  const bool has_color = m.has("color");
  const bool has_colour = m.has("colour");
  if (has_color && has_colour) {
    m.fail("colour", "gives both color and colour (the old spelling): keep only color");
  }
  if (has_color) color = m.vec3("color", 0.0, 1.0, "");
  if (has_colour) {
    const SourceLocation at = where(m, "colour");
    warnings.emplace_back(InputError(at.file, at.line, at.column, at.field,
                                     "'colour' is the old spelling of 'color' (it still loads, "
                                     "the same value): write color")
                              .what());
    color = m.vec3("colour", 0.0, 1.0, "");
  }
}

Eigen::Isometry3d read_pose(MapReader& o) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!o.has("pose")) return X;
  MapReader p = o.child("pose");
  if (p.has("position_m")) X.translation() = p.vec3("position_m", -kLen, kLen, "m");
  if (p.has("rotation_deg"))
    X.linear() = rotation_deg(p.vec3("rotation_deg", -360.0, 360.0, "deg"));
  p.finish();
  return X;
}

// haptic.effects: each effect a map of its own, every value bounded (effects_def.hpp)
EffectsDef read_effects(MapReader e, ObjectDef& obj) {
  EffectsDef fx;
  if (e.has("magnet")) {
    MapReader m = e.child("magnet");
    fx.magnet.range_m = m.number("range_m", 1e-6, 1.0, "m");
    fx.magnet.max_force_n = m.number("max_force_n", 0.0, 50.0, "N");
    m.finish();
  }
  if (e.has("viscosity")) {
    MapReader v = e.child("viscosity");
    fx.viscosity.damping_n_s_per_m = v.number("damping_n_s_per_m", 0.0, 1e3, "N s/m");
    v.finish();
  }
  if (e.has("vibration")) {
    MapReader v = e.child("vibration");
    // below the Nyquist frequency of a 1 kHz loop, with margin
    fx.vibration.frequency_hz = v.number("frequency_hz", 1e-3, 400.0, "Hz");
    fx.vibration.amplitude_n = v.number("amplitude_n", 0.0, 10.0, "N");
    v.finish();
  }
  if (e.has("stick_slip")) {
    MapReader t = e.child("stick_slip");
    fx.stick_slip.stiffness_n_per_m = t.number("stiffness_n_per_m", 0.0, kStiffness, "N/m");
    fx.stick_slip.max_force_n = t.number("max_force_n", 0.0, 50.0, "N");
    t.finish();
  }
  if (e.has("texture")) {
    MapReader t = e.child("texture");
    obj.height_map = t.text("height_map");
    obj.height_map_at = where(t, "height_map");
    fx.texture.depth_m = t.number("depth_m", 1e-6, 0.01, "m");
    if (t.has("tile_m")) {
      const std::vector<double> tile = t.numbers("tile_m", 1e-4, 1.0, "m");
      if (tile.size() != 2) t.fail("tile_m", "needs two sizes [u, v]");
      fx.texture.tile_u_m = tile[0];
      fx.texture.tile_v_m = tile[1];
    }
    const std::string plane = t.choice_or("projection", "xy", {"xy", "xz", "yz"});
    fx.texture.projection = plane == "xy"   ? TextureProjection::xy
                            : plane == "xz" ? TextureProjection::xz
                                            : TextureProjection::yz;
    t.finish();
  }
  e.finish();
  return fx;
}

Material read_material(MapReader m, ObjectDef& obj) {
  Material mat;
  obj.haptic = m.boolean_or("enabled", true);
  mat.stiffness_n_per_m =
      m.number_or("stiffness_n_per_m", mat.stiffness_n_per_m, 0.0, kStiffness, "N/m");
  mat.damping_n_s_per_m = m.number_or("damping_n_s_per_m", 0.0, 0.0, 1e4, "N s/m");
  mat.static_friction = m.number_or("static_friction", 0.0, 0.0, 10.0, "");
  mat.dynamic_friction = m.number_or("dynamic_friction", mat.static_friction, 0.0, 10.0, "");
  if (mat.dynamic_friction > mat.static_friction) {
    m.fail("dynamic_friction", "must not exceed static_friction");
  }
  mat.force_shading = m.boolean_or("force_shading", false);
  mat.two_sided = m.choice_or("faces", "both", {"both", "front"}) == "both";
  mat.surface = m.boolean_or("surface", true);
  if (m.has("effects")) mat.effects = read_effects(m.child("effects"), obj);
  m.finish();
  return mat;
}

// what an object is made of and where: its source (mesh, generated or primitive), its
// pose, and what the hand feels (objects and forbidden regions share these keys)
void read_shape(MapReader& o, ObjectDef& obj) {
  // exactly one source: a mesh file, a generated mesh, or a primitive
  const int sources = int(o.has("mesh")) + int(o.has("generated")) + int(o.has("primitive"));
  if (sources != 1) o.fail("", "needs exactly one of mesh, generated or primitive");
  if (o.has("mesh")) {
    obj.source = ObjectDef::Source::mesh;
    obj.mesh = o.text("mesh");
    obj.mesh_at = where(o, "mesh");
    obj.scale = o.number_or("scale", 1.0, 1e-9, 1e6, "");
    obj.up_axis = o.choice_or("up_axis", "z", {"y", "z"})[0];
  } else if (o.has("generated")) {
    obj.source = ObjectDef::Source::generated;
    MapReader g = o.child("generated");
    obj.generated.shape = g.choice_or("shape", "organ", {"organ", "icosphere"});
    obj.generated.radius_m = g.number_or("radius_m", 0.04, 1e-4, 10.0, "m");
    obj.generated.subdivisions = g.has("subdivisions") ? g.integer("subdivisions", 0, 9) : 5;
    obj.generated_at = where(g, g.has("subdivisions") ? "subdivisions" : "");
    if (g.has("squash")) obj.generated.squash = g.vec3("squash", 0.05, 20.0, "");
    obj.generated.bumps = g.number_or("bumps", 0.08, 0.0, 0.5, "");
    obj.generated.seed = g.has("seed") ? g.integer("seed", 0, 1 << 30) : 1;
    g.finish();
  } else {
    obj.source = ObjectDef::Source::primitive;
    const std::string kind = o.choice_or("primitive", "box", {"sphere", "box", "capsule", "plane"});
    PrimitiveDef& p = obj.primitive;
    p.kind = kind == "sphere"    ? ShapeKind::sphere
             : kind == "box"     ? ShapeKind::box
             : kind == "capsule" ? ShapeKind::capsule
                                 : ShapeKind::plane;
    p.radius = o.number_or("radius_m", 0.01, 1e-5, kLen, "m");
    if (o.has("half_extent_m")) p.half_extent = o.vec3("half_extent_m", 1e-5, kLen, "m");
    p.half_length = o.number_or("half_length_m", 0.01, 0.0, kLen, "m");
  }
  obj.X_WO = read_pose(o);
  obj.haptic = true;
  if (o.has("haptic")) obj.material = read_material(o.child("haptic"), obj);
}

void read_object(MapReader o, ObjectDef& obj, std::vector<std::string>& warnings) {
  obj.name = o.text("name");
  read_shape(o, obj);
  if (o.has("display")) {
    MapReader d = o.child("display");
    read_color(d, obj.display.color, warnings);
    obj.display.mesh = d.text_or("mesh", "");
    obj.display.texture = d.text_or("texture", "");
    obj.display.mesh_at = where(d, "mesh");
    obj.display.texture_at = where(d, "texture");
    if (!obj.display.texture.empty() && obj.source != ObjectDef::Source::mesh) {
      d.fail("texture", "a display texture needs a mesh file with UVs (" + obj.name +
                            " is generated or a primitive)");
    }
    obj.display.decimate_to = d.has("decimate_to") ? d.integer("decimate_to", 0, 100000000) : 0;
    d.finish();
  }
  if (o.has("body")) {
    MapReader b = o.child("body");
    obj.body.dynamic = b.boolean_or("dynamic", true);
    obj.body.mass_kg = b.number_or("mass_kg", 0.0, 0.0, 1e4, "kg");
    obj.body.density_kg_m3 = b.number_or("density_kg_m3", 0.0, 0.0, 1e5, "kg/m^3");
    obj.body.shape = b.choice_or(
        "shape", obj.source == ObjectDef::Source::primitive ? "primitive" : "convex_hull",
        {"primitive", "static_mesh", "convex_hull", "compound", "box", "sphere"});
    obj.body.at = where(b, "");
    obj.body.shape_at = where(b, "shape");
    if (obj.body.dynamic && obj.body.mass_kg <= 0.0 && obj.body.density_kg_m3 <= 0.0) {
      b.fail("", "a dynamic body needs mass_kg or density_kg_m3");
    }
    if (obj.body.dynamic && obj.source == ObjectDef::Source::primitive &&
        obj.primitive.kind == ShapeKind::plane) {
      b.fail("", "a plane cannot be a dynamic body (it has no volume): leave out body");
    }
    // a field's reaction is not yet pushed onto a moving body: refused, not dropped
    if (obj.body.dynamic &&
        (obj.material.effects.has_magnet() || obj.material.effects.has_viscosity())) {
      b.fail("",
             "a magnet or viscosity effect on a dynamic body is not supported (its reaction "
             "would not reach the body): put it on a static object");
    }
    b.finish();
  }
  if (o.has("soft")) read_soft_object(o, obj);  // scene_soft_io.cpp
  o.finish();
}

// a device's keys (name, workspace, passivity_control), not finished (devices[i] has more)
void read_device(MapReader& d, std::string& name, SourceLocation& at, WorkspaceMap& workspace,
                 PassivityControlDef& passivity) {
  name = d.text_or("name", "sim");
  check_device_name(d, name);
  at = where(d, "name");
  if (d.has("workspace")) {
    MapReader ws = d.child("workspace");
    workspace.scale = ws.number_or("scale", 1.0, 1e-3, 1e3, "");
    if (ws.has("rotation_deg"))
      workspace.rotation = rotation_deg(ws.vec3("rotation_deg", -360, 360, "deg"));
    if (ws.has("offset_m")) workspace.offset = ws.vec3("offset_m", -kLen, kLen, "m");
    ws.finish();
  }
  if (d.has("passivity_control")) {
    MapReader pc = d.child("passivity_control");
    passivity.enabled = pc.boolean_or("enabled", true);
    passivity.max_damping_n_s_per_m = pc.number_or(
        "max_damping_n_s_per_m", std::numeric_limits<double>::infinity(), 0.0, 1e6, "N s/m");
    pc.finish();
  }
}

// a scripted hand (run.hand, or devices[i].hand): its grip and its waypoints
void read_hand(MapReader h, RunDef& run) {
  run.hand_stiffness_n_per_m = h.number_or("stiffness_n_per_m", 300.0, 0.0, 1e5, "N/m");
  run.hand_damping_n_s_per_m = h.number_or("damping_n_s_per_m", 8.0, 0.0, 1e3, "N s/m");
  double last_t = -1.0;
  for (MapReader& w : h.maps("trajectory")) {
    HandWaypoint p;
    p.t_s = w.number("t_s", 0.0, 86400.0, "s");
    if (p.t_s <= last_t) w.fail("t_s", "waypoint times must increase");
    last_t = p.t_s;
    p.position_m = w.vec3("position_m", -kLen, kLen, "m");
    p.at = where(w, "position_m");
    p.gripper_force_n = w.number_or("gripper_force_n", 0.0, -20.0, 20.0, "N");
    w.finish();
    run.hand.push_back(p);
  }
  h.finish();
}

// a guidance fixture's guide: exactly one of line, polyline or plane
void read_guide(MapReader g, GuidanceDef& guide) {
  const int shapes = int(g.has("line")) + int(g.has("polyline")) + int(g.has("plane"));
  if (shapes != 1) g.fail("", "needs exactly one of line, polyline or plane");
  if (g.has("polyline")) {
    MapReader l = g.child("polyline");
    guide.shape = GuideShape::polyline;
    const std::vector<double> xyz = l.numbers("points_m", -kLen, kLen, "m");
    if (xyz.size() < 6 || xyz.size() % 3 != 0)
      l.fail("points_m", "needs at least two points, three numbers each [x, y, z, x, y, z, ...]");
    guide.points_W.clear();
    for (std::size_t i = 0; i < xyz.size(); i += 3)
      guide.points_W.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
    for (std::size_t i = 0; i + 1 < guide.points_W.size(); ++i)
      if ((guide.points_W[i + 1] - guide.points_W[i]).norm() < 1e-9)
        l.fail("points_m", "point " + std::to_string(i + 1) + " repeats the point before it");
    l.finish();
  } else {
    const bool line = g.has("line");
    MapReader l = g.child(line ? "line" : "plane");
    guide.shape = line ? GuideShape::line : GuideShape::plane;
    guide.points_W = {l.vec3("point_m", -kLen, kLen, "m")};
    const char* axis = line ? "direction" : "normal";
    guide.direction_W = l.vec3(axis, -1.0, 1.0, "");
    if (guide.direction_W.norm() < 1e-6) l.fail(axis, "must not be zero");
    guide.direction_W.normalize();
    l.finish();
  }
  g.finish();
}

// fixtures: guidance (a spring onto a line, polyline or plane) or a forbidden region (a
// shape the proxy is kept out of, neither drawn nor simulated)
void read_fixture(MapReader f, SceneDef& s) {
  const std::string name = f.text("name");
  if (f.has("guidance") == f.has("forbidden"))
    f.fail("", "needs exactly one of guidance or forbidden");
  if (f.has("forbidden")) {
    ObjectDef region;
    region.name = name;
    MapReader r = f.child("forbidden");
    read_shape(r, region);
    r.finish();
    f.finish();
    s.forbidden.push_back(std::move(region));
    return;
  }
  GuidanceDef guide;
  guide.name = name;
  read_guide(f.child("guidance"), guide);
  guide.stiffness_n_per_m = f.number("stiffness_n_per_m", 0.0, kStiffness, "N/m");
  guide.damping_n_s_per_m = f.number_or("damping_n_s_per_m", 0.0, 0.0, 1e3, "N s/m");
  guide.range_m = f.number_or("range_m", 0.0, 0.0, kLen, "m");
  guide.max_force_n = f.number_or("max_force_n", guide.max_force_n, 0.0, 100.0, "N");
  f.finish();
  s.guidance.push_back(std::move(guide));
}

}  // namespace

SceneDef parse_scene_text(const std::string& text, const std::string& file_name) {
  MapReader root = MapReader::from_text(text, file_name);
  SceneDef s;
  s.file = file_name;
  s.name = root.text_or("name", std::filesystem::path(file_name).stem().string());
  // assets resolve under the scene's folder unless an explicit root is given
  const std::filesystem::path folder = std::filesystem::path(file_name).parent_path();
  s.asset_root = (folder / root.text_or("asset_root", ".")).lexically_normal().string();
  // objects
  for (MapReader& o : root.maps("objects")) {
    ObjectDef obj;
    read_object(std::move(o), obj, s.warnings);
    for (const ObjectDef& other : s.objects) {
      if (other.name == obj.name) root.fail("objects", "two objects are named '" + obj.name + "'");
    }
    s.objects.push_back(std::move(obj));
  }
  // walls
  for (MapReader& w : root.maps("walls")) {
    WallDef wall;
    wall.point = w.vec3("point_m", -kLen, kLen, "m");
    wall.normal = w.vec3("normal", -1.0, 1.0, "");
    if (wall.normal.norm() < 1e-6) w.fail("normal", "must not be zero");
    wall.normal.normalize();
    wall.material.stiffness_n_per_m = w.number("stiffness_n_per_m", 0.0, kStiffness, "N/m");
    wall.material.damping_n_s_per_m = w.number_or("damping_n_s_per_m", 0.0, -1e4, 1e4, "N s/m");
    w.finish();
    s.walls.push_back(wall);
  }
  // virtual fixtures
  for (MapReader& f : root.maps("fixtures")) read_fixture(std::move(f), s);
  // the device and its workspace in the world: one `device`, or a list of `devices`
  s.device_at = where(root, "device");
  if (root.has("device") && root.has("devices"))
    root.fail("devices", "give device or devices, not both");
  if (root.has("device")) {
    MapReader d = root.child("device");
    read_device(d, s.device, s.device_at, s.workspace, s.passivity);
    d.finish();
  }
  std::vector<MapReader> devices = root.maps("devices");
  if (root.has("devices") && (devices.empty() || devices.size() > kMaxHands))
    root.fail("devices", "lists 1 to " + std::to_string(kMaxHands) + " devices");
  for (std::size_t i = 0; i < devices.size(); ++i) {
    MapReader& d = devices[i];
    SceneHandDef hand;
    read_device(d, hand.device, hand.device_at, hand.workspace, hand.passivity);
    if (d.has("hand")) read_hand(d.child("hand"), hand.run);
    d.finish();
    if (i == 0) {  // the first is the scene's device, as `device:` and `run.hand` give it
      s.device = hand.device;
      s.device_at = hand.device_at;
      s.workspace = hand.workspace;
      s.passivity = hand.passivity;
      s.run.hand = hand.run.hand;
      s.run.hand_stiffness_n_per_m = hand.run.hand_stiffness_n_per_m;
      s.run.hand_damping_n_s_per_m = hand.run.hand_damping_n_s_per_m;
    } else {
      s.more_hands.push_back(std::move(hand));
    }
  }
  // cameras and lights
  for (MapReader& c : root.maps("cameras")) {
    CameraDef cam;
    cam.name = c.text_or("name", "camera" + std::to_string(s.cameras.size()));
    cam.eye = c.vec3("eye_m", -kLen, kLen, "m");
    cam.target = c.vec3("target_m", -kLen, kLen, "m");
    if (c.has("up")) cam.up = c.vec3("up", -1.0, 1.0, "");
    cam.fov_deg = c.number_or("fov_deg", 45.0, 1.0, 170.0, "deg");
    if ((cam.eye - cam.target).norm() < 1e-9) c.fail("target_m", "equals eye_m");
    // the renderer needs an up that gives the view a roll
    if (cam.up.norm() < 1e-3) c.fail("up", "must not be zero");
    if ((cam.target - cam.eye).normalized().cross(cam.up.normalized()).norm() < 1e-6) {
      c.fail("up", "is parallel to the view direction (eye_m to target_m)");
    }
    c.finish();
    s.cameras.push_back(cam);
  }
  if (s.cameras.empty()) s.cameras.push_back(CameraDef{});
  for (MapReader& l : root.maps("lights")) {
    LightDef light;
    light.directional =
        l.choice_or("type", "directional", {"directional", "point"}) == "directional";
    if (l.has("direction")) light.direction = l.vec3("direction", -1.0, 1.0, "");
    if (light.directional && light.direction.norm() < 1e-6) l.fail("direction", "must not be zero");
    if (l.has("position_m")) light.position = l.vec3("position_m", -kLen, kLen, "m");
    read_color(l, light.color, s.warnings);
    light.intensity = l.number_or("intensity", 1.0, 0.0, 100.0, "");
    l.finish();
    s.lights.push_back(light);
  }
  if (s.lights.size() > 4) root.fail("lights", "at most 4 lights");
  if (s.lights.empty()) s.lights.push_back(LightDef{});
  if (root.has("background")) s.background = root.vec3("background", 0.0, 1.0, "");
  // the physics thread
  if (root.has("physics")) {
    MapReader ph = root.child("physics");
    s.physics.enabled = ph.boolean_or("enabled", true);
    s.physics.step_s = ph.number_or("step_s", 1e-3, 1e-4, 0.02, "s");
    if (ph.has("gravity_m_s2"))
      s.physics.gravity_m_s2 = ph.vec3("gravity_m_s2", -100.0, 100.0, "m/s^2");
    ph.finish();
  }
  // headless runs
  if (root.has("run")) {
    MapReader r = root.child("run");
    s.run.duration_s = r.number_or("duration_s", 5.0, 0.0, 86400.0, "s");
    if (!(s.run.duration_s > 0.0)) r.fail("duration_s", "must be more than 0 s");
    s.run.haptic_rate_hz = r.number_or("haptic_rate_hz", 1000.0, 500.0, 4000.0, "Hz");
    s.run.frame_rate_hz = r.number_or("frame_rate_hz", 30.0, 1.0, 240.0, "Hz");
    if (r.has("hand") && !devices.empty())
      r.fail("hand", "with devices:, each device's hand is devices[i].hand");
    if (r.has("hand")) read_hand(r.child("hand"), s.run);
    r.finish();
  }
  root.finish();
  return s;
}

SceneDef parse_scene_file(const std::string& path) {
  return parse_scene_text(read_text_file(path), path);
}

}  // namespace hapto::engine
