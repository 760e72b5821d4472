// passivity_exact.cpp: characteristic polynomials, root-locus crossing, Colgate condition.
#include "hapto/lab/passivity_exact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace hapto::lab::passivity {

namespace {

constexpr double kPi = 3.141592653589793;

using Poly = std::vector<double>;  // coefficients of q^0, q^1, ...

Poly mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly add(Poly a, const Poly& b) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  return a;
}

Poly scale(Poly a, double s) {
  for (double& c : a) c *= s;
  return a;
}

// the plant's pulse transfer function from the motor command to x, in q: D(q), N(q)
void plant_transfer(const AxisPlantDef& plant, double T, Poly& D, Poly& N) {
  const Zoh z = zoh_discretise(plant, T);
  const int n = z.n;
  const Eigen::MatrixXd A = z.Phi.topLeftCorner(n, n);
  const Eigen::VectorXd g = z.Gamma.col(0).head(n);
  // Faddeev-LeVerrier: det(zI - A) = sum c_k z^(n-k), adj(zI - A) = sum M_k z^(n-k)
  std::vector<double> c(static_cast<std::size_t>(n + 1), 0.0);
  c[0] = 1.0;
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  std::vector<double> num(static_cast<std::size_t>(n), 0.0);  // C adj Gamma, z^(n-1-k)
  for (int k = 1; k <= n; ++k) {
    num[static_cast<std::size_t>(k - 1)] = (M * g)(0);  // C = [1 0 ...]
    const Eigen::MatrixXd AM = A * M;
    c[static_cast<std::size_t>(k)] = -AM.trace() / k;
    M = AM + c[static_cast<std::size_t>(k)] * Eigen::MatrixXd::Identity(n, n);
  }
  // in q = 1/z: D(q) = sum c_k q^k; N(q) = sum num_k q^(k+1)
  D = c;
  N.assign(static_cast<std::size_t>(n + 1), 0.0);
  for (int k = 0; k < n; ++k) N[static_cast<std::size_t>(k + 1)] = num[static_cast<std::size_t>(k)];
}

Poly characteristic(const AxisPlantDef& plant, const RenderDef& render) {
  Poly D, N, En, Ed;
  plant_transfer(plant, render.period_s, D, N);
  VelocityEstimator(render.estimator, render.period_s).transfer(En, Ed);
  Poly qd(static_cast<std::size_t>(render.delay_samples + 1), 0.0);
  qd.back() = 1.0;
  const Poly ctrl = add(scale(Ed, render.stiffness_n_per_m), scale(En, render.damping_n_s_per_m));
  Poly P = add(mul(D, Ed), mul(qd, mul(N, ctrl)));
  while (P.size() > 1 && P.back() == 0.0) P.pop_back();
  return P;  // P[0] = 1
}

}  // namespace

std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& c) {
  if (c.empty() || c[0] == 0.0) throw std::invalid_argument("polynomial_roots: leading zero");
  const int n = static_cast<int>(c.size()) - 1;
  if (n == 0) return {};
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) C(0, j) = -c[static_cast<std::size_t>(j + 1)] / c[0];
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues();
  return std::vector<std::complex<double>>(ev.data(), ev.data() + n);
}

std::vector<std::complex<double>> closed_loop_poles(const AxisPlantDef& plant,
                                                    const RenderDef& render) {
  check(plant);
  check(render);
  // z^deg P(1/z) has the coefficients of P in descending order of z
  return polynomial_roots(characteristic(plant, render));
}

double spectral_radius(const AxisPlantDef& plant, const RenderDef& render) {
  double r = 0.0;
  for (const auto& p : closed_loop_poles(plant, render)) r = std::max(r, std::abs(p));
  return r;
}

double exact_k_crit(const AxisPlantDef& plant, const RenderDef& render, double rel_tol) {
  RenderDef r = render;
  const auto stable = [&](double K) {
    r.stiffness_n_per_m = K;
    return spectral_radius(plant, r) < 1.0;
  };
  // bracket from a rough guess, then bisect
  const TheoryBounds tb = theory_bounds(plant, render);
  double hi = std::max({tb.gil_n_per_m, tb.two_b_over_t_n_per_m, 1.0});
  double lo = 0.0;
  for (int i = 0; i < 60 && stable(hi); ++i) {
    lo = hi;
    hi *= 2.0;
  }
  if (lo == 0.0) {
    // unstable at the guess: look below it, down to a millionth
    double k = hi;
    for (int i = 0; i < 20 && !stable(k); ++i) k /= 2.0;
    if (!stable(k)) return 0.0;
    lo = k;
    hi = 2.0 * k;
  }
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

double exact_k_passive(const AxisPlantDef& plant, const RenderDef& render) {
  check(plant);
  check(render);
  Poly En, Ed;
  VelocityEstimator(render.estimator, render.period_s).transfer(En, Ed);
  const auto eval = [](const Poly& p, std::complex<double> q) {
    std::complex<double> s = 0.0, qk = 1.0;
    for (const double c : p) {
      s += c * qk;
      qk *= q;
    }
    return s;
  };
  const double T = render.period_s, B = render.damping_n_s_per_m, b = plant.damping_n_s_per_m;
  const int d = render.delay_samples;
  // a current lag: the mean of the lagged force over a period is L(q) times the command
  const bool lag = plant.current_lag_s > 0.0;
  const double e = lag ? std::exp(-T / plant.current_lag_s) : 0.0;
  const double cl = lag ? plant.current_lag_s / T * (1.0 - e) : 0.0;
  double k_max = std::numeric_limits<double>::infinity();
  const int n = 20000;
  for (int i = 1; i <= n; ++i) {
    const double th = kPi * i / n;
    const std::complex<double> q = std::polar(1.0, -th);
    std::complex<double> h = std::pow(q, d) * (1.0 - q) / (1.0 - std::cos(th)) * (0.5 * T);
    if (lag) h *= ((1.0 - cl) * (1.0 - e * q) + cl * (1.0 - e) * q) / (1.0 - e * q);
    const double gK = h.real(), gB = (h * eval(En, q) / eval(Ed, q)).real();
    // b >= K gK + B gB
    const double slack = b - B * gB;
    if (gK > 0.0) {
      k_max = std::min(k_max, slack / gK);
    } else if (slack < 0.0) {
      return 0.0;
    }
  }
  return std::max(0.0, k_max);
}

}  // namespace hapto::lab::passivity
