// passivity_sim.cpp: contact runs (stability): the plant against the wall.
#include "hapto/lab/passivity_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapto::lab::passivity {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// the plant between two samples: exact steps, or substeps with Coulomb friction
struct Stepper {
  Zoh z;
  int substeps = 1;
  double coulomb = 0.0, stiffness = 0.0, direct = 0.0;  // f_c, k_h, constant direct force
  bool lag = false;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();  // x, v, u

  // one period holding the motor command F; returns the work of the motor force on the
  // plant, the integral of u dx (exact without a lag, trapezoidal per substep with one)
  double period(double F) noexcept {
    double work = 0.0;
    for (int i = 0; i < substeps; ++i) {
      const Eigen::Vector3d old = s;
      if (coulomb <= 0.0) {
        s = z.Phi * s + z.Gamma * Eigen::Vector2d(F, direct);
      } else {
        coulomb_substep(F);
      }
      const double u_old = lag ? old[2] : F, u_new = lag ? s[2] : F;
      work += 0.5 * (u_old + u_new) * (s[0] - old[0]);
    }
    return work;
  }

  void coulomb_substep(double F) noexcept {
    const double v = s[1];
    double friction = 0.0;
    if (v == 0.0) {
      // at rest: it stays stuck while the net applied force is within f_c
      const double net = (lag ? s[2] : F) + direct - stiffness * s[0];
      if (std::abs(net) <= coulomb) {
        if (lag) s[2] = z.Phi(2, 2) * s[2] + z.Gamma(2, 0) * F;
        return;
      }
      friction = net > 0.0 ? -coulomb : coulomb;
    } else {
      friction = v > 0.0 ? -coulomb : coulomb;
    }
    Eigen::Vector3d next = z.Phi * s + z.Gamma * Eigen::Vector2d(F, direct + friction);
    // friction stops the plant; it cannot drive it backwards
    if (next[1] * friction > 0.0) next[1] = 0.0;
    s = next;
  }
};

// least-squares slope of ln(value) over time
double log_slope(const std::vector<double>& t, const std::vector<double>& a, std::size_t from) {
  const std::size_t n = t.size() - from;
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = from; i < t.size(); ++i) {
    const double y = std::log(a[i]);
    st += t[i];
    sy += y;
    stt += t[i] * t[i];
    sty += t[i] * y;
  }
  const double den = static_cast<double>(n) * stt - st * st;
  return den > 0.0 ? (static_cast<double>(n) * sty - st * sy) / den : 0.0;
}

}  // namespace

void EnvelopeTracker::add(double time, double value) {
  // v1_ (at t1_) is an extremum when it beats both neighbours
  if (n_ >= 2) {
    const int kind = (v1_ >= v2_ && v1_ > value) ? 1 : (v1_ <= v2_ && v1_ < value) ? -1 : 0;
    if (kind != 0 && kind != last_kind_) {
      if (last_kind_ != 0) {
        t.push_back(0.5 * (t1_ + last_t_));
        a.push_back(0.5 * std::abs(v1_ - last_));
      }
      last_kind_ = kind;
      last_ = v1_;
      last_t_ = t1_;
    } else if (kind != 0 && kind * (v1_ - last_) > 0.0) {
      last_ = v1_;  // a higher max (lower min) of the same kind: keep the extreme one
      last_t_ = t1_;
    }
  }
  v2_ = v1_;
  v1_ = value;
  t1_ = time;
  ++n_;
}

double envelope_growth(const std::vector<double>& pt, const std::vector<double>& pa, double t_end,
                       double floor, int& used) {
  std::vector<double> t, a;
  for (std::size_t i = 0; i < pt.size(); ++i) {
    if (pa[i] > floor) {
      t.push_back(pt[i]);
      a.push_back(pa[i]);
    }
  }
  std::size_t from = 0;
  while (from < t.size() && t[from] < 0.25 * t_end) ++from;
  if (t.size() - from < 3) from = 0;  // short or early-stopped run: every peak
  used = static_cast<int>(t.size() - from);
  if (used >= 2) return log_slope(t, a, from);
  return -kInf;  // nothing oscillates above the floor: it has died out
}

const char* to_string(Regime r) {
  switch (r) {
    case Regime::decay:
      return "decay";
    case Regime::growth:
      return "growth";
    case Regime::limit_cycle:
      return "limit_cycle";
    case Regime::stick:
      return "stick";
  }
  return "?";
}

ContactRun run_contact(const AxisPlantDef& plant, const RenderDef& render,
                       const ContactRunDef& run) {
  check(plant);
  check(render);
  if (!(run.duration_s > 0.0) || !(run.duration_s <= 1e5))
    throw std::invalid_argument("ContactRunDef.duration_s must be within (0, 1e5] s");
  if (!(run.perturbation_m > 0.0) || !(run.perturbation_m < 0.1))
    throw std::invalid_argument("ContactRunDef.perturbation_m must be within (0, 0.1) m");
  if (!(run.perturbation_rel >= -1.0) || !(run.perturbation_rel < 10.0))
    throw std::invalid_argument("ContactRunDef.perturbation_rel must be within [-1, 10)");
  if (!std::isfinite(run.initial_velocity_m_per_s) || std::abs(run.initial_velocity_m_per_s) > 10.0)
    throw std::invalid_argument("ContactRunDef.initial_velocity_m_per_s must be within +-10 m/s");
  if (!(run.push_n >= 0.0) || !std::isfinite(run.push_n))
    throw std::invalid_argument("ContactRunDef.push_n must be >= 0");
  if (run.substeps < 0 || run.substeps > 1000)
    throw std::invalid_argument("ContactRunDef.substeps must be within 0 .. 1000");
  if (!(run.stop_growth > 1.0))
    throw std::invalid_argument("ContactRunDef.stop_growth must be > 1");

  const double T = render.period_s, K = render.stiffness_n_per_m;
  const bool wall_mode = render.mode == ContactMode::wall;
  const LinearPlant lp = linear_part(plant);
  // the constant direct force: the hand's pull to its target, and the push into the wall
  double direct = plant.hand.active ? lp.stiffness_n_per_m * plant.hand.target_m : 0.0;
  if (wall_mode) direct -= run.push_n;
  const double k_total = K + lp.stiffness_n_per_m;
  const double x_eq = k_total > 0.0 ? direct / k_total : 0.0;
  if (wall_mode && !(x_eq < 0.0)) {
    throw std::invalid_argument(
        "wall mode needs the plant pressed into the wall: push_n > 0 or a hand target inside "
        "(target_m < 0)");
  }
  const double x0 = wall_mode ? x_eq * (1.0 + run.perturbation_rel) : x_eq + run.perturbation_m;
  const double v0 = run.initial_velocity_m_per_s;
  const double omega = std::sqrt(k_total / lp.mass_kg);
  // the size of the initial disturbance, as a displacement and a speed
  const double amp0 = std::max(std::abs(x0 - x_eq), omega > 0.0 ? std::abs(v0) / omega : 0.0);
  const double v_ref = std::max(amp0 * std::max(omega, 1.0 / run.duration_s), std::abs(v0));
  if (!(amp0 > 0.0)) throw std::invalid_argument("ContactRunDef: no initial disturbance");
  // peaks below the encoder's reach (3 delta omega) or numerical noise do not count
  const double v_floor = std::max(3.0 * plant.quantum_m * omega, 1e-8 * v_ref);

  const BenchWall wall(render);
  VelocityEstimator est(render.estimator, T);
  const double y0 = quantize(x0, plant.quantum_m);
  est.reset(y0);
  const double F0 = wall.force(y0, 0.0);
  const int d = render.delay_samples;
  std::vector<double> line(static_cast<std::size_t>(d + 1), F0);
  // the run starts in contact: the wall's spring already holds K x0^2 / 2, and the
  // observer knows it (and the force it holds)
  const double stored0 = 0.5 * K * x0 * x0;
  engine::PassivityController pc{render.pc};
  pc.energy_j = pc.past_energy_j = stored0;
  pc.held.x() = F0;

  Stepper st;
  st.substeps = run.substeps > 0 ? run.substeps : (plant.coulomb_n > 0.0 ? 20 : 1);
  st.z = zoh_discretise(plant, T / st.substeps);
  st.coulomb = plant.coulomb_n;
  st.stiffness = lp.stiffness_n_per_m;
  st.direct = direct;
  st.lag = plant.current_lag_s > 0.0;
  st.s = Eigen::Vector3d(x0, v0, F0);

  ContactRun out;
  out.equilibrium_m = x_eq;
  const long n = std::max(1L, std::lround(std::ceil(run.duration_s / T - 1e-9)));
  if (run.record) {
    for (std::vector<double>* h : {&out.t, &out.x, &out.v, &out.f, &out.energy, &out.observed})
      h->reserve(static_cast<std::size_t>(n));
  }
  EnvelopeTracker env;
  double energy = stored0, a_late = 0.0, a_prev = 0.0, t_moving = 0.0;
  out.true_energy_min_j = out.observed_energy_min_j = stored0;
  long k = 0;
  bool touched = false;  // wall: contact has begun
  for (; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    const double x = st.s[0], v = st.s[1];
    if (!std::isfinite(x) || !std::isfinite(v) || !std::isfinite(st.s[2])) {
      out.finite = false;
      break;
    }
    // the envelope of v, and its size in the last two fifths
    const double av = std::abs(v);
    env.add(t, v);
    if (t >= 0.8 * run.duration_s) {
      a_late = std::max(a_late, av);
    } else if (t >= 0.6 * run.duration_s) {
      a_prev = std::max(a_prev, av);
    }
    if (v != 0.0) t_moving = t;
    if (av > run.stop_growth * v_ref || std::abs(x - x_eq) > run.stop_growth * amp0 ||
        std::abs(x) > 1.0) {
      out.diverged = true;
      break;
    }
    // died out: nothing is left to grow (the state is below the numerical floor)
    if (env.a.size() >= 3 && env.a.back() < 1e-9 * v_ref && av < 1e-9 * v_ref &&
        std::abs(x - x_eq) < 1e-9 * amp0) {
      break;
    }

    // the tick: encoder, estimator, the engine's wall, PC, delay, hold
    const double y = quantize(x, plant.quantum_m);
    const double ve = est.update(y);
    double F = wall.force(y, ve);
    const bool in = wall.penetrating(y);
    if (wall_mode && touched && !in) out.contact_lost = true;
    touched = touched || in;
    F = pc.step(F, ve, T);
    if (render.pc.enabled)
      out.observed_energy_min_j = std::min(out.observed_energy_min_j, pc.energy_j);
    line[static_cast<std::size_t>(k % (d + 1))] = F;
    const double F_applied = line[static_cast<std::size_t>((k + 1) % (d + 1))];
    if (run.record) {
      out.t.push_back(t);
      out.x.push_back(x);
      out.v.push_back(v);
      out.f.push_back(F_applied);
      out.energy.push_back(energy);
      out.observed.push_back(pc.energy_j);
    }
    // energy into the wall: minus the work its force does on the plant
    energy -= st.period(F_applied);
    out.true_energy_min_j = std::min(out.true_energy_min_j, energy);
  }
  out.duration_s = static_cast<double>(k) * T;
  out.growth_per_s = envelope_growth(env.t, env.a, out.duration_s, v_floor, out.peaks);
  if (out.diverged && !(out.growth_per_s > 0.0)) out.growth_per_s = kInf;
  if (!env.a.empty()) {
    out.first_peak_m_per_s = env.a.front();
    out.last_peak_m_per_s = env.a.back();
  }
  out.stable =
      out.finite && !out.diverged && !(out.growth_per_s > 0.0) && !(wall_mode && out.contact_lost);

  // how it ended
  const bool nonlinear = plant.quantum_m > 0.0 || plant.coulomb_n > 0.0 || out.contact_lost;
  if (!out.finite || out.diverged) {
    out.regime = Regime::growth;
  } else if (plant.coulomb_n > 0.0 && t_moving < 0.9 * out.duration_s) {
    out.regime = Regime::stick;
  } else if (a_late <= 1e-8 * v_ref) {
    out.regime = Regime::decay;
  } else if (nonlinear) {
    const double r = a_prev > 0.0 ? a_late / a_prev : kInf;
    out.regime = r > 1.25 ? Regime::growth : r < 0.8 ? Regime::decay : Regime::limit_cycle;
  } else {
    out.regime = out.growth_per_s > 0.0 ? Regime::growth : Regime::decay;
  }
  return out;
}

}  // namespace hapto::lab::passivity
