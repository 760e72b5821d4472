// passivity_exact.hpp: the exact boundaries of the linear sampled-data loop.
//
// Stability: the plant's exact ZOH model (zoh_discretise) gives G(q) = N(q)/D(q) in the
// one-sample delay q = 1/z (Faddeev-LeVerrier: characteristic polynomial and adjugate of
// Phi, so no cancellation). The controller is C(q) = q^d (K + B E(q)), E = En/Ed the
// velocity estimator (backward difference: E = (1 - q)/T, i.e. F_k = -K x_{k-d}
// - B (x_{k-d} - x_{k-d-1})/T). The closed-loop characteristic polynomial is
//   P(q) = D Ed + q^d N (K Ed + B En),
// whose roots in z (z^deg P(1/z), monic) are the eigenvalues of its companion matrix. The
// largest stable K is where the largest root crosses the unit circle, found by bisection.
// Coulomb friction and quantization are not in it (the linear part only).
//
// Passivity (Colgate & Schenkel 1997): the device with damping b and the wall H(q) =
// q^d (K + B E(q)) is passive iff for all 0 < wT <= pi
//   b >= T/2 Re{(1 - e^{-jwT}) H(e^{-jwT})} / (1 - cos wT),
// which for d = 0 and the backward difference is b > K T/2 + |B|.
#pragma once

#include <complex>
#include <vector>

#include "hapto/lab/passivity_model.hpp"

namespace hapto::lab::passivity {

// closed-loop poles (the roots in z) for the render's K
std::vector<std::complex<double>> closed_loop_poles(const AxisPlantDef& plant,
                                                    const RenderDef& render);
// the largest |z| over them
double spectral_radius(const AxisPlantDef& plant, const RenderDef& render);

// the largest K with every pole inside the unit circle (0 when none); K of render ignored
double exact_k_crit(const AxisPlantDef& plant, const RenderDef& render, double rel_tol = 1e-10);

// the largest K that satisfies the Colgate-Schenkel condition (with the device's b)
double exact_k_passive(const AxisPlantDef& plant, const RenderDef& render);

// the roots of c[0] z^n + c[1] z^(n-1) + ... + c[n] (c[0] != 0), by companion eigenvalues
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& c);

}  // namespace hapto::lab::passivity
