// passivity_model.cpp: checks, estimators, the exact ZOH plant, the bench wall, bounds.
#include "hapto/lab/passivity_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace hapto::lab::passivity {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const std::string& field, const std::string& what, double value) {
  throw std::invalid_argument(field + " " + what + ", got " + std::to_string(value));
}

void positive(const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) bad(field, "must be positive and finite", v);
}

void non_negative(const std::string& field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) bad(field, "must be >= 0 and finite", v);
}

}  // namespace

void check(const AxisPlantDef& p) {
  positive("AxisPlantDef.mass_kg", p.mass_kg);
  non_negative("AxisPlantDef.damping_n_s_per_m", p.damping_n_s_per_m);
  non_negative("AxisPlantDef.coulomb_n", p.coulomb_n);
  non_negative("AxisPlantDef.quantum_m", p.quantum_m);
  non_negative("AxisPlantDef.current_lag_s", p.current_lag_s);
  if (p.hand.active) {
    non_negative("AxisHandDef.mass_kg", p.hand.mass_kg);
    non_negative("AxisHandDef.stiffness_n_per_m", p.hand.stiffness_n_per_m);
    non_negative("AxisHandDef.damping_n_s_per_m", p.hand.damping_n_s_per_m);
    if (!std::isfinite(p.hand.target_m))
      bad("AxisHandDef.target_m", "must be finite", p.hand.target_m);
  }
}

void check(const RenderDef& r) {
  non_negative("RenderDef.stiffness_n_per_m", r.stiffness_n_per_m);
  if (!std::isfinite(r.damping_n_s_per_m))
    bad("RenderDef.damping_n_s_per_m", "must be finite", r.damping_n_s_per_m);
  positive("RenderDef.period_s", r.period_s);
  if (r.delay_samples < 0 || r.delay_samples > 1000)
    bad("RenderDef.delay_samples", "must be within 0 .. 1000", r.delay_samples);
  const EstimatorDef& e = r.estimator;
  if (e.kind == EstimatorKind::low_pass) positive("EstimatorDef.cutoff_hz", e.cutoff_hz);
  if (e.kind == EstimatorKind::window_difference &&
      (e.window < 1 || e.window > VelocityEstimator::kMaxWindow)) {
    bad("EstimatorDef.window", "must be within 1 .. 64", e.window);
  }
  check(r.pc);
}

const char* to_string(ContactMode mode) {
  return mode == ContactMode::bilateral ? "bilateral" : "wall";
}

const char* to_string(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::backward_difference:
      return "backward_difference";
    case EstimatorKind::low_pass:
      return "low_pass";
    case EstimatorKind::window_difference:
      return "window_difference";
  }
  return "?";
}

// ---- velocity estimators

VelocityEstimator::VelocityEstimator(const EstimatorDef& def, double period_s)
    : def_(def), T_(period_s) {
  if (def_.kind == EstimatorKind::low_pass) a_ = std::exp(-kTwoPi * def_.cutoff_hz * T_);
  if (def_.kind != EstimatorKind::window_difference) def_.window = 1;
}

void VelocityEstimator::reset(double y) noexcept {
  hist_.fill(y);
  head_ = 0;
  v_ = 0.0;
}

double VelocityEstimator::update(double y) noexcept {
  // hist_ is a ring of the last window + 1 readings; head_ holds the newest
  const int n = def_.window + 1;
  head_ = (head_ + 1) % n;
  hist_[static_cast<std::size_t>(head_)] = y;
  const double oldest = hist_[static_cast<std::size_t>((head_ + 1) % n)];
  const double diff = (y - oldest) / (def_.window * T_);
  if (def_.kind == EstimatorKind::low_pass) {
    v_ = a_ * v_ + (1.0 - a_) * diff;
    return v_;
  }
  return diff;
}

void VelocityEstimator::transfer(std::vector<double>& num, std::vector<double>& den) const {
  const int N = def_.window;
  num.assign(static_cast<std::size_t>(N + 1), 0.0);
  num[0] = 1.0 / (N * T_);
  num[static_cast<std::size_t>(N)] = -1.0 / (N * T_);
  den = {1.0};
  if (def_.kind == EstimatorKind::low_pass) {
    for (double& c : num) c *= 1.0 - a_;
    den = {1.0, -a_};
  }
}

// ---- the sampled plant

LinearPlant linear_part(const AxisPlantDef& p) {
  LinearPlant l{p.mass_kg, p.damping_n_s_per_m, 0.0};
  if (p.hand.active) {
    l.mass_kg += p.hand.mass_kg;
    l.damping_n_s_per_m += p.hand.damping_n_s_per_m;
    l.stiffness_n_per_m = p.hand.stiffness_n_per_m;
  }
  return l;
}

Zoh zoh_discretise(const AxisPlantDef& plant, double h) {
  // the exponential of the augmented matrix [[A h, B h], [0, 0]] holds Phi and Gamma
  const LinearPlant l = linear_part(plant);
  const bool lag = plant.current_lag_s > 0.0;
  const int n = lag ? 3 : 2;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
  M(0, 1) = 1.0;
  M(1, 0) = -l.stiffness_n_per_m / l.mass_kg;
  M(1, 1) = -l.damping_n_s_per_m / l.mass_kg;
  M(1, n + 1) = 1.0 / l.mass_kg;  // direct force
  if (lag) {
    M(1, 2) = 1.0 / l.mass_kg;  // the lagged motor force u
    M(2, 2) = -1.0 / plant.current_lag_s;
    M(2, n) = 1.0 / plant.current_lag_s;  // its command
  } else {
    M(1, n) = 1.0 / l.mass_kg;  // the motor command acts at once
  }
  const Eigen::MatrixXd E = (M * h).exp();
  Zoh z;
  z.n = n;
  z.Phi.topLeftCorner(n, n) = E.topLeftCorner(n, n);
  z.Gamma.topRows(n) = E.block(0, n, n, 2);
  return z;
}

// ---- the wall

BenchWall::BenchWall(const RenderDef& render)
    : world_([&] {
        engine::HapticWorldDef def;
        engine::WallDef w;
        w.normal = Eigen::Vector3d::UnitX();
        w.point = Eigen::Vector3d::Zero();
        if (render.mode == ContactMode::bilateral) w.point.x() = kBilateralDepth;
        w.material.stiffness_n_per_m = render.stiffness_n_per_m;
        w.material.damping_n_s_per_m = render.damping_n_s_per_m;
        def.walls.push_back(w);
        return engine::HapticWorldDef(def);
      }()),
      preload_(render.mode == ContactMode::bilateral ? render.stiffness_n_per_m * kBilateralDepth
                                                     : 0.0) {}

double BenchWall::force(double y, double v) const noexcept {
  const engine::ContactForce cf = engine::contact_force(world_, free_, Eigen::Vector3d(y, 0.0, 0.0),
                                                        Eigen::Vector3d(v, 0.0, 0.0));
  return cf.force.x() - (penetrating(y) ? preload_ : 0.0);
}

bool BenchWall::penetrating(double y) const noexcept {
  return preload_ != 0.0 ? y < kBilateralDepth : y < 0.0;
}

double quantize(double x, double quantum) noexcept {
  return quantum > 0.0 ? quantum * std::round(x / quantum) : x;
}

// ---- bounds

TheoryBounds theory_bounds(const AxisPlantDef& plant, const RenderDef& render) {
  const double b = plant.damping_n_s_per_m, B = render.damping_n_s_per_m, T = render.period_s;
  const double b_total = linear_part(plant).damping_n_s_per_m;
  TheoryBounds t;
  t.colgate_n_per_m = std::max(0.0, 2.0 * (b - std::abs(B)) / T);
  t.gil_n_per_m = std::max(0.0, (b_total + B) / (0.5 * T + render.delay_samples * T));
  t.two_b_over_t_n_per_m = 2.0 * b / T;
  const bool ao = plant.coulomb_n > 0.0 && plant.quantum_m > 0.0;
  t.two_fc_over_delta_n_per_m = ao ? 2.0 * plant.coulomb_n / plant.quantum_m : kNaN;
  t.abbott_okamura_n_per_m =
      ao ? std::min(t.two_b_over_t_n_per_m, t.two_fc_over_delta_n_per_m) : kNaN;
  return t;
}

}  // namespace hapto::lab::passivity
