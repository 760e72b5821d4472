// haptic_effects_test.cpp: the effects' physics, in the haptic loop.
//
// Setup: a tool moved along a prescribed path (PathDevice: position and velocity of the
// path at each tick, in virtual time, no dynamics), so each tick's force is a function of
// where the tool is, compared with the effect's law written out here; the fade-in ramp is
// off (force_ramp_s = 0).
// Expected properties:
//   - magnet: along a line towards a 1 cm sphere the pull follows its profile (0 at the
//     surface, max at range/2, 0 at range) towards the centre, and nothing beyond range;
//     over a path in and back out its work is zero (a potential field: passive);
//   - viscosity: in a region with no surface (surface: false) the force is -B v exactly
//     inside, its power never positive, and outside nothing; the region is never touched;
//   - vibration: pressed on a plane, the force's spectrum peaks at the vibration's
//     frequency, A sin(2 pi f t) on top of the spring;
//   - stick-slip: sliding at constant speed v on a plane, the tangential force is a
//     sawtooth rising at K v to max_force_n, of period max_force_n / (K v);
//   - the passive effects (viscosity, stick-slip) seen by the passivity observer (its
//     zero-order-hold energy of the force on the hand): never below zero over the run;
//   - texture: the height map's gradient is the finite difference of its height, and it
//     tiles; the shipped sine grating (assets/textures/ridges.png, 8 periods a tile) slid
//     over at constant speed gives normal and tangential forces whose dominant spatial
//     frequency is the grating's (within 5 %, the bound); a height map that is not
//     a PNG is refused naming the scene file, its line and the field;
//   - a magnet or viscosity on a dynamic body is refused naming the file and the field.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/device/haptic_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/haptics/passivity_control.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/engine/scene/texture_check.hpp"
#include "path_device.hpp"

namespace hapto::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;
using hapto_test::kTick;
using hapto_test::PathDevice;
using hapto_test::run_path;
using hapto_test::world_of;

TEST(HapticEffects, TheMagnetPullsAsItsProfileAndDoesNoWorkOverAClosedPath) {
  PrimitiveDef ball;
  ball.kind = ShapeKind::sphere;
  ball.radius = 0.01;
  ball.material.effects.magnet = {0.01, 2.0};  // 1 cm range, 2 N at 5 mm
  const HapticWorld world = world_of(ball);
  // in along x from 3 cm to 1.05 cm from the centre over 1 s, and back out over 1 s
  const auto path = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double s = t < 1.0 ? t : 2.0 - t;
    p = Eigen::Vector3d(0.03 - 0.0195 * s, 0.0, 0.0);
    v = Eigen::Vector3d((t < 1.0 ? -1.0 : 1.0) * 0.0195, 0.0, 0.0);
  };
  double work = 0.0, scale = 0.0, worst = 0.0;
  Eigen::Vector3d last_p(0.03, 0, 0), last_f = Eigen::Vector3d::Zero();
  int pulled = 0;
  run_path(world, path, 2000,
           [&](const Eigen::Vector3d& p, const Eigen::Vector3d&, const Eigen::Vector3d& f,
               const HapticState& s) {
             const double d = p.norm() - 0.01;
             // the profile, written out: 0 at the surface, 2 N at 5 mm, 0 from 1 cm
             const double pull = d >= 0.01    ? 0.0
                                 : d <= 0.005 ? 2.0 * d / 0.005
                                              : 2.0 * (0.01 - d) / 0.005;
             const Eigen::Vector3d expected = -pull * p.normalized();
             worst = std::max(worst, (f - expected).norm());
             if (pull > 0.1) ++pulled;
             EXPECT_FALSE(s.in_contact);
             // the work the field does on the hand, trapezoidal
             work += 0.5 * (f + last_f).dot(p - last_p);
             scale += 0.5 * (f + last_f).norm() * (p - last_p).norm();
             last_p = p;
             last_f = f;
           });
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(pulled, 500);
  ASSERT_GT(scale, 0.01);  // it pulled along the way
  EXPECT_LT(std::abs(work), 1e-3 * scale);
}

TEST(HapticEffects, ViscosityIsMinusBVInsideAndNeverDoesPositiveWork) {
  PrimitiveDef box;
  box.kind = ShapeKind::box;
  box.half_extent = Eigen::Vector3d(0.05, 0.05, 0.05);
  box.material.surface = false;  // a fluid region: no surface, only the drag
  box.material.effects.viscosity.damping_n_s_per_m = 4.0;
  const HapticWorld world = world_of(box);
  // from outside along x into the box and out of the far side, swaying in y and z
  const auto path = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double w = 2.0 * kPi;
    p = Eigen::Vector3d(-0.08 + 0.16 * t, 0.02 * std::sin(2 * w * t), 0.01 * std::cos(w * t));
    v = Eigen::Vector3d(0.16, 0.04 * w * std::cos(2 * w * t), -0.01 * w * std::sin(w * t));
  };
  int inside = 0, outside = 0;
  run_path(world, path, 1000,
           [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& f,
               const HapticState& s) {
             EXPECT_FALSE(s.in_contact);  // no surface to meet
             if ((p.cwiseAbs().array() < 0.05).all()) {
               ++inside;
               EXPECT_LT((f + 4.0 * v).norm(), 1e-9);
               EXPECT_LE(f.dot(v), 0.0);
             } else {
               ++outside;
               EXPECT_EQ(f.norm(), 0.0);
             }
           });
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 300);
}

// the DFT magnitude of x at frequency f (sampled every kTick)
double dft_at(const std::vector<double>& x, double f) {
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sum += x[k] * std::polar(1.0, -2.0 * kPi * f * static_cast<double>(k) * kTick);
  return std::abs(sum) / static_cast<double>(x.size());
}

TEST(HapticEffects, VibrationInContactPeaksAtItsFrequency) {
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;  // z = 0, normal +z
  plane.material.stiffness_n_per_m = 1000.0;
  plane.material.effects.vibration = {150.0, 0.5};
  const HapticWorld world = world_of(plane);
  // from 1 cm above down to 2 mm in, over 0.1 s, then held for 1 s
  const auto path = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double z = t < 0.1 ? 0.01 - 0.12 * t : -0.002;
    p = Eigen::Vector3d(0.0, 0.0, z);
    v = Eigen::Vector3d(0.0, 0.0, t < 0.1 ? -0.12 : 0.0);
  };
  std::vector<double> fz;
  int k = 0;
  run_path(world, path, 1100,
           [&](const Eigen::Vector3d&, const Eigen::Vector3d&, const Eigen::Vector3d& f,
               const HapticState& s) {
             if (++k > 100) {
               EXPECT_TRUE(s.in_contact);
               fz.push_back(f.z());
             }
           });
  // the spring's 2 N plus 0.5 N at 150 Hz: the spectrum's peak (past 0 Hz) is at 150 Hz
  double best_f = 0.0, best = 0.0;
  for (double f = 5.0; f < 500.0; f += 1.0) {
    const double a = dft_at(fz, f);
    if (a > best) best = a, best_f = f;
  }
  EXPECT_NEAR(best_f, 150.0, 1.0);
  EXPECT_NEAR(2.0 * best, 0.5, 0.02);  // a sine of amplitude A has |DFT| = A / 2
}

TEST(HapticEffects, StickSlipIsASawtoothOfTheClosedFormPeriod) {
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.stiffness_n_per_m = 2000.0;
  plane.material.effects.stick_slip = {500.0, 1.0};  // K = 500 N/m, slips at 1 N
  const HapticWorld world = world_of(plane);
  const double v = 0.02;  // sliding speed [m/s]; period 1 / (500 * 0.02) = 0.1 s
  const auto path = [v](double t, Eigen::Vector3d& p, Eigen::Vector3d& vel) {
    // down from 1 cm above to 1 mm in (2 N normal) over 50 ms, sliding all along
    const bool landing = t < 0.05;
    p = Eigen::Vector3d(v * t, 0.0, landing ? 0.01 - 0.22 * t : -0.001);
    vel = Eigen::Vector3d(v, 0.0, landing ? -0.22 : 0.0);
  };
  std::vector<double> ft;
  run_path(world, path, 1000,
           [&](const Eigen::Vector3d&, const Eigen::Vector3d&, const Eigen::Vector3d& f,
               const HapticState&) { ft.push_back(-f.x()); });
  // the slips: where the tangential force drops
  std::vector<int> slips;
  for (std::size_t k = 1; k < ft.size(); ++k)
    if (ft[k] < ft[k - 1] - 0.5) slips.push_back(static_cast<int>(k));
  ASSERT_GE(slips.size(), 5u);
  for (std::size_t i = 1; i < slips.size(); ++i)
    EXPECT_NEAR((slips[i] - slips[i - 1]) * kTick, 1.0 / (500.0 * v), 2.0 * kTick);
  // between slips it rises at K v per second, to max_force_n
  const int a = slips[1] + 5, b = slips[2] - 5;
  EXPECT_NEAR((ft[b] - ft[a]) / ((b - a) * kTick), 500.0 * v, 0.05 * 500.0 * v);
  EXPECT_NEAR(ft[slips[2] - 1], 1.0, 500.0 * v * kTick + 1e-9);
}

// the least energy the passivity observer saw flow into the environment along the path
double least_observed_energy(const HapticWorld& world, PathDevice::Path path, int ticks) {
  PassivityController observer;
  observer.def.enabled = true;
  observer.def.max_damping_n_s_per_m = 0.0;  // a zero cap: it observes, never corrects
  double least = 0.0;
  run_path(world, std::move(path), ticks,
           [&](const Eigen::Vector3d&, const Eigen::Vector3d& v, const Eigen::Vector3d& f,
               const HapticState&) {
             EXPECT_EQ(observer.step(f, v, kTick), f);
             least = std::min(least, observer.energy_j);
           });
  return least;
}

TEST(HapticEffects, ThePassivityObserverSeesThePassiveEffectsStayPassive) {
  // viscosity: the drag region crossed and swayed in (as above)
  PrimitiveDef box;
  box.kind = ShapeKind::box;
  box.half_extent = Eigen::Vector3d(0.05, 0.05, 0.05);
  box.material.surface = false;
  box.material.effects.viscosity.damping_n_s_per_m = 4.0;
  const auto sway = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double w = 2.0 * kPi;
    p = Eigen::Vector3d(-0.08 + 0.16 * t, 0.02 * std::sin(2 * w * t), 0.01 * std::cos(w * t));
    v = Eigen::Vector3d(0.16, 0.04 * w * std::cos(2 * w * t), -0.01 * w * std::sin(w * t));
  };
  EXPECT_GE(least_observed_energy(world_of(box), sway, 1000), -1e-12);
  // stick-slip: pressed on a plane and slid to and fro over several slips
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.stiffness_n_per_m = 2000.0;
  plane.material.effects.stick_slip = {500.0, 1.0};
  const auto rub = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const bool landing = t < 0.05;
    const double w = 2.0 * kPi * 2.0;  // 2 Hz, 2 cm amplitude: 0.25 m/s at most
    p = Eigen::Vector3d(0.02 * std::sin(w * t), 0.0, landing ? 0.01 - 0.22 * t : -0.001);
    v = Eigen::Vector3d(0.02 * w * std::cos(w * t), 0.0, landing ? -0.22 : 0.0);
  };
  EXPECT_GE(least_observed_energy(world_of(plane), rub, 1500), -1e-12);
}

TEST(HeightMap, ItsGradientIsTheFiniteDifferenceOfItsHeightAndItTiles) {
  HeightMap m;
  m.width = 5;
  m.height = 3;
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 15; ++i) m.h.push_back(static_cast<float>(unit(rng)));
  std::uniform_real_distribution<double> where(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const double u = where(rng), v = where(rng);
    EXPECT_NEAR(m.at(u + 1.0, v - 2.0), m.at(u, v), 1e-12);  // a tile repeats
    const double e = 1e-7;
    const Eigen::Vector2d fd((m.at(u + e, v) - m.at(u - e, v)) / (2 * e),
                             (m.at(u, v + e) - m.at(u, v - e)) / (2 * e));
    // (a point within e of a cell's edge sees two slopes; skip those few)
    const double fx = u * 5 - 0.5 - std::floor(u * 5 - 0.5),
                 fy = v * 3 - 0.5 - std::floor(v * 3 - 0.5);
    if (std::min({fx, 1 - fx, fy, 1 - fy}) < 1e-5) continue;
    EXPECT_LT((m.gradient(u, v) - fd).norm(), 1e-5 * (1.0 + fd.norm())) << u << " " << v;
  }
  // at a pixel's centre, its own value
  EXPECT_NEAR(m.at((2 + 0.5) / 5, (1 + 0.5) / 3), m.h[1 * 5 + 2], 1e-7);
}

// the spatial frequency [1/m] at which |DFT| of x (sampled every dx_m) peaks, mean removed
double dominant_spatial_frequency(std::vector<double> x, double dx_m, double lo, double hi) {
  double mean = 0.0;
  for (double a : x) mean += a / static_cast<double>(x.size());
  for (double& a : x) a -= mean;
  double best_f = 0.0, best = 0.0;
  for (double f = lo; f < hi; f += 0.5) {
    std::complex<double> sum = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k)
      sum += x[k] * std::polar(1.0, -2.0 * kPi * f * static_cast<double>(k) * dx_m);
    if (std::abs(sum) > best) best = std::abs(sum), best_f = f;
  }
  return best_f;
}

TEST(HapticEffects, ASineGratingSlidOverGivesForceAtItsSpatialFrequency) {
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.stiffness_n_per_m = 2000.0;
  TextureDef& t = plane.material.effects.texture;
  t.height_map = std::make_shared<const HeightMap>(
      load_height_map(std::string(HAPTO_SOURCE_DIR) + "/assets/textures/ridges.png"));
  ASSERT_EQ(t.height_map->width, 128);
  t.depth_m = 0.0004;
  t.tile_u_m = 0.016;     // 8 periods a tile: a 2 mm grating, 500 per metre
  const double v = 0.02;  // [m/s]: 10 periods in the 1 s of sliding
  const auto path = [v](double s, Eigen::Vector3d& p, Eigen::Vector3d& vel) {
    const bool landing = s < 0.05;  // down to 1 mm in (2 N), then slid along x
    p = Eigen::Vector3d(landing ? 0.0 : v * (s - 0.05), 0.0, landing ? 0.01 - 0.22 * s : -0.001);
    vel = Eigen::Vector3d(landing ? 0.0 : v, 0.0, landing ? -0.22 : 0.0);
  };
  std::vector<double> fz, fx;
  int k = 0;
  run_path(world_of(plane), path, 1050,
           [&](const Eigen::Vector3d&, const Eigen::Vector3d&, const Eigen::Vector3d& f,
               const HapticState& s) {
             if (++k <= 50) return;
             EXPECT_TRUE(s.in_contact);
             fz.push_back(f.z());
             fx.push_back(f.x());
           });
  // the relief moves the normal force by K depth / 2 = 0.4 N either way around its 2 N
  const auto [lo, hi] = std::minmax_element(fz.begin(), fz.end());
  EXPECT_NEAR(*hi - *lo, 2000.0 * 0.0004, 0.05);
  const double dx = v * kTick;
  EXPECT_NEAR(dominant_spatial_frequency(fz, dx, 50.0, 3000.0), 500.0, 0.05 * 500.0);
  EXPECT_NEAR(dominant_spatial_frequency(fx, dx, 50.0, 3000.0), 500.0, 0.05 * 500.0);
}

TEST(HapticEffects, AHeightMapThatIsNotAPngIsRefusedAtItsField) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_height_map_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bumps.png") << "not a png at all";
  const std::string scene = (dir / "t.yaml").string();
  std::ofstream(scene) << "name: t\nobjects:\n"
                          "  - name: floor\n    primitive: plane\n"
                          "    haptic:\n      effects:\n        texture:\n"
                          "          height_map: bumps.png\n          depth_m: 0.001\n";
  try {
    (void)load_scene(scene);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(scene + ":8:23:"), std::string::npos) << what;
    EXPECT_NE(what.find("haptic.effects.texture.height_map"), std::string::npos) << what;
    EXPECT_NE(what.find("not a PNG"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

TEST(HapticEffects, AFieldOnADynamicBodyIsRefusedNamingTheField) {
  const std::string text =
      "name: t\nobjects:\n"
      "  - name: ball\n    primitive: sphere\n    radius_m: 0.01\n"
      "    haptic: { effects: { magnet: { range_m: 0.01, max_force_n: 1 } } }\n"
      "    body: { dynamic: true, mass_kg: 0.1 }\n";
  try {
    (void)parse_scene_text(text, "magnet.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("magnet.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("magnet or viscosity"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace hapto::engine
