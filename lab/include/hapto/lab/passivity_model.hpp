// passivity_model.hpp: the 1-DOF passivity bench's plant, wall, velocity estimators, the
// exact sampled plant, and the textbook bounds.
//
//   hand (optional): m_h, k_h, b_h towards a fixed target
//         |
//   [ m ] -- b, f_c -- x     read by an encoder of quantum delta every T
//     ^
//     F: the wall force F_k = -K y - B v (engine wall code), held for T (ZOH), d samples late
//
// Between samples the plant is linear,
//   (m + m_h) x'' + (b + b_h) x' + k_h x = u + f,
// with u the motor force (u = F, or u following F through a first-order current lag) and
// f the hand's pull towards its target plus any constant push; Coulomb friction -f_c sgn(x')
// joins f on a finer step. The plant's x is the x axis of the haptic world.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/haptics/passivity_control.hpp"
#include "hapto/engine/haptics/proxy.hpp"

namespace hapto::lab::passivity {

struct AxisHandDef {
  bool active = false;
  double mass_kg = 0.3;              // moves with the handle
  double stiffness_n_per_m = 300.0;  // grip spring to the target
  double damping_n_s_per_m = 8.0;
  double target_m = 0.0;  // where the hand pulls the handle (< 0: into a wall) [m]
};

struct AxisPlantDef {
  double mass_kg = 0.1;            // m
  double damping_n_s_per_m = 1.0;  // b, the device's viscous friction
  double coulomb_n = 0.0;          // f_c
  double quantum_m = 0.0;          // encoder resolution delta; 0: exact positions
  double current_lag_s = 0.0;      // motor force lag (time constant); 0: none
  AxisHandDef hand;
};

// bilateral: a spring that is always in contact (the linear case of the theory);
// wall: one-sided, a force only while the plant penetrates (x < 0)
enum class ContactMode { bilateral, wall };

enum class EstimatorKind {
  backward_difference,  // v_k = (y_k - y_{k-1}) / T
  low_pass,             // the backward difference through a first-order low-pass filter
  window_difference,    // v_k = (y_k - y_{k-N}) / (N T)
};

struct EstimatorDef {
  EstimatorKind kind = EstimatorKind::backward_difference;
  double cutoff_hz = 100.0;  // low_pass
  int window = 4;            // window_difference, 1 .. 64 samples
};

struct RenderDef {
  double stiffness_n_per_m = 1000.0;  // K
  double damping_n_s_per_m = 0.0;     // B
  double period_s = 1e-3;             // T
  int delay_samples = 0;              // d: the force of sample k is applied from sample k + d
  ContactMode mode = ContactMode::bilateral;
  EstimatorDef estimator;
  engine::PassivityControlDef pc;  // the passivity observer/controller, off by default
};

// throw std::invalid_argument naming the field
void check(const AxisPlantDef& plant);
void check(const RenderDef& render);

const char* to_string(ContactMode mode);
const char* to_string(EstimatorKind kind);

// velocity from sampled positions, one update per tick; no allocation
class VelocityEstimator {
 public:
  static constexpr int kMaxWindow = 64;
  VelocityEstimator(const EstimatorDef& def, double period_s);
  void reset(double y) noexcept;  // at rest at y
  double update(double y) noexcept;
  // v = num(q) / den(q) y with q the one-sample delay; coefficients of q^0, q^1, ...
  void transfer(std::vector<double>& num, std::vector<double>& den) const;

 private:
  EstimatorDef def_;
  double T_ = 1e-3;
  double a_ = 0.0;  // low-pass pole
  std::array<double, kMaxWindow + 1> hist_{};
  int head_ = 0;
  double v_ = 0.0;
};

// exact zero-order-hold model over h: s' = Phi s + Gamma (u_cmd, f), s = (x, v[, u])
struct Zoh {
  int n = 2;  // 3 with a current lag
  Eigen::Matrix3d Phi = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 2> Gamma = Eigen::Matrix<double, 3, 2>::Zero();
};
Zoh zoh_discretise(const AxisPlantDef& plant, double h);

// the plant with the hand folded in: total mass, damping and stiffness
struct LinearPlant {
  double mass_kg = 0.0, damping_n_s_per_m = 0.0, stiffness_n_per_m = 0.0;
};
LinearPlant linear_part(const AxisPlantDef& plant);

// the wall's world (one WallDef, normal along x) and its force through contact_force.
// wall mode: the wall's surface is x = 0, the plant penetrates at x < 0. bilateral: the
// same wall with its surface moved kBilateralDepth along +x, so the plant is always
// inside it (no one-sided contact test can trigger); the constant K kBilateralDepth
// preload is subtracted, which leaves F = -K y - B v for every y.
class BenchWall {
 public:
  static constexpr double kBilateralDepth = 10.0;  // [m]
  explicit BenchWall(const RenderDef& render);
  // the force on the hand [N] at measured position y and estimated velocity v
  double force(double y, double v) const noexcept;
  bool penetrating(double y) const noexcept;

 private:
  engine::HapticWorld world_;
  engine::ProxyState free_;  // no proxy contact: only the wall acts
  double preload_ = 0.0;
};

// encoder reading: delta * round(x / delta), or x itself
double quantize(double x, double quantum) noexcept;

// the closed-form bounds, for comparison with what the bench measures
struct TheoryBounds {
  double colgate_n_per_m = 0.0;  // Colgate-Schenkel passivity: b > K T / 2 + |B|
  double gil_n_per_m = 0.0;      // Gil et al. small-T stability: K < (b + B) / (T/2 + d T)
  double two_b_over_t_n_per_m = 0.0;
  double two_fc_over_delta_n_per_m = 0.0;  // NaN unless f_c and delta are given
  double abbott_okamura_n_per_m = 0.0;     // min(2b/T, 2 f_c/delta); NaN unless both given
};
TheoryBounds theory_bounds(const AxisPlantDef& plant, const RenderDef& render);

}  // namespace hapto::lab::passivity
