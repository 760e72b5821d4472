// effects_def.hpp: what an object adds to its contact (scenes' haptic.effects:, evaluated
// by the haptic loop: engine/haptics/haptic_effects.hpp, docs/haptics.md "Effects").
// Each effect is off at its defaults, as Box2D's defs.
#pragma once

#include <memory>

#include "hapto/engine/geometry/height_map.hpp"

namespace hapto::engine {

// a pull towards the surface from within range_m: rising linearly from 0 at the surface to
// max_force_n at range_m / 2 and back to 0 at range_m (continuous everywhere: no jump on
// entering, touching or leaving); the field of a potential, so passive
struct MagnetDef {
  double range_m = 0.0;      // [m]; 0: off
  double max_force_n = 0.0;  // [N]
};

// a drag -B v while the tool is inside the object's solid (v relative to the object)
struct ViscosityDef {
  double damping_n_s_per_m = 0.0;  // B [N s/m]; 0: off
};

// a force A sin(2 pi f t) along the contact normal while in contact
struct VibrationDef {
  double frequency_hz = 0.0;  // f [Hz]; 0: off
  double amplitude_n = 0.0;   // A [N]
};

// in contact, a tangential spring to an anchor on the surface that holds (stick) until its
// force exceeds max_force_n, then jumps to the proxy (slip): a sawtooth of period
// max_force_n / (K v) at sliding speed v, on top of the surface's friction cone
struct StickSlipDef {
  double stiffness_n_per_m = 0.0;  // K [N/m]; 0: off
  double max_force_n = 0.0;        // [N]
};

// in contact, a relief on the surface: the height map raises the surface by
// z = depth_m (h - 1/2) along its normal (h in [0, 1]), felt as the spring's extra K z and
// the tilt of the normal by the relief's slope (-K d grad z at penetration d). The map is
// put on the surface by a planar projection in the object's frame: one tile covers
// tile_u_m x tile_v_m of the projection plane and repeats.
enum class TextureProjection { xy, xz, yz };  // u along the first axis, v along the second
struct TextureDef {
  std::shared_ptr<const HeightMap> height_map;  // decoded when the scene loads; null: off
  double depth_m = 0.0;                         // the relief's peak to peak [m]
  double tile_u_m = 0.01, tile_v_m = 0.01;      // [m]
  TextureProjection projection = TextureProjection::xy;
};

struct EffectsDef {
  MagnetDef magnet;
  ViscosityDef viscosity;
  VibrationDef vibration;
  StickSlipDef stick_slip;
  TextureDef texture;

  bool has_magnet() const noexcept { return magnet.range_m > 0.0 && magnet.max_force_n > 0.0; }
  bool has_viscosity() const noexcept { return viscosity.damping_n_s_per_m > 0.0; }
  bool has_vibration() const noexcept {
    return vibration.frequency_hz > 0.0 && vibration.amplitude_n > 0.0;
  }
  bool has_stick_slip() const noexcept {
    return stick_slip.stiffness_n_per_m > 0.0 && stick_slip.max_force_n > 0.0;
  }
  bool has_texture() const noexcept { return texture.height_map && texture.depth_m > 0.0; }
  bool any() const noexcept {
    return has_magnet() || has_viscosity() || has_vibration() || has_stick_slip() || has_texture();
  }
};

}  // namespace hapto::engine
