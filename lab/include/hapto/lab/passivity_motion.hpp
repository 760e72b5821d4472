// passivity_motion.hpp: imposed motions, for passivity: x(t) forced on the rendering.
//
// The motion is piecewise linear between samples: constant speed between samples is the
// least dissipative path through given sample positions, so it is the worst case. The
// energy the hand puts in, exact for the zero-order hold,
//   E_N = sum_k b dx_k^2 / T + f_c |dx_k| - F_k dx_k,   dx_k = x_{k+1} - x_k,
// counts the device's viscous and Coulomb losses and the wall's work (F_k the force held
// over period k). Passive: E never below zero.
#pragma once

#include <vector>

#include "hapto/lab/passivity_model.hpp"

namespace hapto::lab::passivity {

enum class MotionKind { chirp, multisine, slow_sine, nyquist, dither, sine };
const char* to_string(MotionKind k);

struct MotionDef {
  MotionKind kind = MotionKind::chirp;
  double amplitude_m = 0.05;  // large, so Coulomb friction (~ A) is small next to ~ A^2
  double duration_s = 10.0;
  double f_low_hz = 0.5;       // chirp start, multisine lowest; slow_sine frequency is 1 Hz
  int components = 24;         // multisine
  double frequency_hz = 10.0;  // sine
  int half_period = 1;         // dither: samples per half cycle
  unsigned seed = 1;           // multisine phases
};

// sample positions x_k, k = 0 .. N: bilateral motions swing about 0; wall motions stay in
// [-2A, 0], starting at the surface. dither: ramps to the first encoder boundary inside
// (x = -delta/2, or +delta/2 bilateral), flips +-0.005 delta across it, ramps back (its
// own viscous loss lifts the 2 f_c/delta mode by 0.02 b/T).
std::vector<double> motion_samples(const MotionDef& m, ContactMode mode, double period_s,
                                   double quantum_m);

struct EnergyRun {
  double energy_min_j = 0.0;  // min over time of the energy put in (device dissipation + wall)
  double energy_final_j = 0.0;
  double energy_scale_j = 0.0;    // K max|x|^2 / 2, for tolerances
  double observed_min_j = 0.0;    // passivity observer, when on
  std::vector<double> t, energy;  // when recorded
};

// energy the hand puts in: sum of b dx^2/T + f_c |dx| (device) - F dx (rendered wall)
EnergyRun run_imposed_motion(const AxisPlantDef& plant, const RenderDef& render,
                             const std::vector<double>& x, bool record = false);

// the motions the passivity search imposes: chirp 0.5 Hz .. Nyquist, multisine, 1 Hz sine,
// an alternating (Nyquist) motion, 63 sines at i/64 of Nyquist (each from rest, at least
// 1 s), and dithers across an encoder boundary when delta > 0
constexpr int kSteppedSines = 64;
std::vector<MotionDef> standard_motions(const AxisPlantDef& plant, const RenderDef& render);

}  // namespace hapto::lab::passivity
