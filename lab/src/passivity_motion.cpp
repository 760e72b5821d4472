// passivity_motion.cpp: imposed motions and the energy they put into the rendering.
#include "hapto/lab/passivity_motion.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace hapto::lab::passivity {

namespace {

constexpr double kPi = 3.141592653589793;

}  // namespace

const char* to_string(MotionKind k) {
  switch (k) {
    case MotionKind::chirp:
      return "chirp";
    case MotionKind::multisine:
      return "multisine";
    case MotionKind::slow_sine:
      return "slow_sine";
    case MotionKind::nyquist:
      return "nyquist";
    case MotionKind::dither:
      return "dither";
    case MotionKind::sine:
      return "sine";
  }
  return "?";
}

std::vector<double> motion_samples(const MotionDef& m, ContactMode mode, double T, double quantum) {
  if (!(m.amplitude_m > 0.0) || !(m.amplitude_m < 10.0))
    throw std::invalid_argument("MotionDef.amplitude_m must be within (0, 10) m");
  if (!(m.duration_s > 0.0) || !(m.duration_s <= 1e4))
    throw std::invalid_argument("MotionDef.duration_s must be within (0, 1e4] s");
  if (!(T > 0.0)) throw std::invalid_argument("motion_samples: period must be positive");
  const bool wall = mode == ContactMode::wall;
  const double A = m.amplitude_m, nyquist = 0.5 / T;
  const long n = std::max(4L, std::lround(m.duration_s / T));
  std::vector<double> x(static_cast<std::size_t>(n + 1), 0.0);
  // a raised-cosine ramp-in over the first 0.5 s (or fifth of the run)
  const double ramp = std::min(0.5, 0.2 * m.duration_s);
  const auto window = [&](double t) {
    return t >= ramp ? 1.0 : 0.5 - 0.5 * std::cos(kPi * t / ramp);
  };
  switch (m.kind) {
    case MotionKind::chirp:
    case MotionKind::slow_sine:
    case MotionKind::sine: {
      // exponential sweep f_low .. 0.98 Nyquist, or one frequency
      const double f0 = m.kind == MotionKind::chirp  ? m.f_low_hz
                        : m.kind == MotionKind::sine ? m.frequency_hz
                                                     : 1.0;
      const double f1 = m.kind == MotionKind::chirp ? 0.98 * nyquist : f0;
      if (!(f0 > 0.0) || !(f1 <= nyquist))
        throw std::invalid_argument("MotionDef: frequencies must be within (0, Nyquist]");
      const double rate = std::log(f1 / f0) / m.duration_s;
      for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) * T;
        const double phase =
            rate > 0.0 ? 2.0 * kPi * f0 * std::expm1(rate * t) / rate : 2.0 * kPi * f0 * t;
        x[static_cast<std::size_t>(k)] = wall ? -A * (1.0 - std::cos(phase)) : A * std::sin(phase);
      }
      break;
    }
    case MotionKind::multisine: {
      std::mt19937 rng(m.seed);
      std::uniform_real_distribution<double> uni(0.0, 2.0 * kPi);
      const int c = std::max(1, m.components);
      std::vector<double> f(static_cast<std::size_t>(c)), ph(f.size());
      for (int i = 0; i < c; ++i) {
        const double s = c > 1 ? static_cast<double>(i) / (c - 1) : 1.0;
        f[static_cast<std::size_t>(i)] = m.f_low_hz * std::pow(nyquist / m.f_low_hz, s);
        ph[static_cast<std::size_t>(i)] = uni(rng);
      }
      double peak = 0.0;
      std::vector<double> s(x.size(), 0.0);
      for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) * T;
        double sum = 0.0;
        for (std::size_t i = 0; i < f.size(); ++i) sum += std::sin(2.0 * kPi * f[i] * t + ph[i]);
        s[static_cast<std::size_t>(k)] = sum;
        peak = std::max(peak, std::abs(sum));
      }
      for (long k = 0; k <= n; ++k) {
        const double u = s[static_cast<std::size_t>(k)] / peak,
                     w = window(static_cast<double>(k) * T);
        x[static_cast<std::size_t>(k)] = wall ? -A * w * (1.0 + 0.98 * u) : A * w * u;
      }
      break;
    }
    case MotionKind::nyquist: {
      for (long k = 0; k <= n; ++k) {
        const double w = window(static_cast<double>(k) * T), sign = (k % 2 == 0) ? 1.0 : -1.0;
        x[static_cast<std::size_t>(k)] = wall ? -A * w * (1.0 + 0.98 * sign) : A * w * sign;
      }
      break;
    }
    case MotionKind::dither: {
      if (!(quantum > 0.0)) throw std::invalid_argument("a dither motion needs an encoder quantum");
      if (m.half_period < 1) throw std::invalid_argument("MotionDef.half_period must be >= 1");
      const double boundary = wall ? -0.5 * quantum : 0.5 * quantum, s = 0.005 * quantum;
      const long ramp_n = std::min(100L, n / 4);
      for (long k = 0; k <= n; ++k) {
        double xk;
        if (k < ramp_n) {
          xk = boundary * static_cast<double>(k) / ramp_n;
        } else if (k > n - ramp_n) {
          xk = boundary * static_cast<double>(n - k) / ramp_n;
        } else {
          const bool hi = ((k - ramp_n) / m.half_period) % 2 == 0;
          xk = boundary + (hi ? s : -s);
        }
        x[static_cast<std::size_t>(k)] = xk;
      }
      break;
    }
  }
  return x;
}

EnergyRun run_imposed_motion(const AxisPlantDef& plant, const RenderDef& render,
                             const std::vector<double>& x, bool record) {
  check(plant);
  check(render);
  if (x.size() < 2) throw std::invalid_argument("run_imposed_motion: need at least two samples");
  const double T = render.period_s, b = plant.damping_n_s_per_m, fc = plant.coulomb_n;
  const BenchWall wall(render);
  VelocityEstimator est(render.estimator, T);
  est.reset(quantize(x[0], plant.quantum_m));
  const int d = render.delay_samples;
  std::vector<double> line(static_cast<std::size_t>(d + 1),
                           wall.force(quantize(x[0], plant.quantum_m), 0.0));
  engine::PassivityController pc{render.pc};
  // current lag: u follows the held command; its mean over a period acts on the linear path
  const bool lag = plant.current_lag_s > 0.0;
  const double e = lag ? std::exp(-T / plant.current_lag_s) : 0.0;
  const double c = lag ? plant.current_lag_s / T * (1.0 - e) : 0.0;
  double u = line[0];

  EnergyRun out;
  double energy = 0.0, x_max = 0.0;
  if (record) {
    out.t.reserve(x.size());
    out.energy.reserve(x.size());
  }
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double y = quantize(x[k], plant.quantum_m);
    const double ve = est.update(y);
    const double F = pc.step(wall.force(y, ve), ve, T);
    out.observed_min_j = std::min(out.observed_min_j, pc.energy_j);
    line[k % static_cast<std::size_t>(d + 1)] = F;
    const double held = line[(k + 1) % static_cast<std::size_t>(d + 1)];
    double mean = held;
    if (lag) {
      mean = held + (u - held) * c;
      u = e * u + (1.0 - e) * held;
    }
    const double dx = x[k + 1] - x[k];
    energy += b * dx * dx / T + fc * std::abs(dx) - mean * dx;
    out.energy_min_j = std::min(out.energy_min_j, energy);
    x_max = std::max(x_max, std::abs(x[k]));
    if (record) {
      out.t.push_back(static_cast<double>(k + 1) * T);
      out.energy.push_back(energy);
    }
  }
  out.energy_final_j = energy;
  out.energy_scale_j = 0.5 * render.stiffness_n_per_m * x_max * x_max;
  return out;
}

std::vector<MotionDef> standard_motions(const AxisPlantDef& plant, const RenderDef& render) {
  std::vector<MotionDef> m;
  MotionDef chirp;
  m.push_back(chirp);
  MotionDef multi;
  multi.kind = MotionKind::multisine;
  m.push_back(multi);
  MotionDef slow;
  slow.kind = MotionKind::slow_sine;
  slow.duration_s = 5.0;
  m.push_back(slow);
  MotionDef nyq;
  nyq.kind = MotionKind::nyquist;
  nyq.duration_s = 2.0;
  m.push_back(nyq);
  // stepped sines, each from rest: the chirp banks what low frequencies dissipate, so a
  // deficit at one frequency can hide in it; alone, it shows within a few cycles
  for (int i = 1; i < kSteppedSines; ++i) {
    MotionDef sine;
    sine.kind = MotionKind::sine;
    sine.frequency_hz = 0.5 / render.period_s * i / kSteppedSines;
    sine.duration_s = std::max(1.0, 8.0 / sine.frequency_hz);
    m.push_back(sine);
  }
  if (plant.quantum_m > 0.0) {
    // Abbott-Okamura's mode: small flips across one encoder boundary, in phase with the
    // sampling and the delay
    for (int h = 1; h <= render.delay_samples + 2; ++h) {
      MotionDef dither;
      dither.kind = MotionKind::dither;
      dither.half_period = h;
      dither.duration_s = 10.0;
      m.push_back(dither);
    }
  }
  return m;
}

}  // namespace hapto::lab::passivity
