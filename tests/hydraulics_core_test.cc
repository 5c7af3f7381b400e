// Core hydraulics and friction: checked against analytic laws and independent integrations.
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_util.h"

#include "core/base/params.h"
#include "core/hydraulics/friction.h"
#include "core/hydraulics/hydraulics.h"

namespace ahc {
namespace {

CylinderParams Defaults(std::vector<std::pair<std::string, std::string>> kv = {}) {
  ParamSet c(CylinderParams::Specs(), "ahc.cylinder attribute ");
  ParamSet f(LuGreParams::Specs(), "ahc.cylinder attribute ");
  for (auto& [k, v] : kv) (f.Has(k) ? f : c).Set(k, v);
  return CylinderParams::From(c, f);
}

using ahc::testing::ErrorOf;

TEST(CylinderParams, CrossChecksNameTheParameters) {
  EXPECT_EQ(ErrorOf([] { Defaults(); }), "");
  const std::string rod = ErrorOf([] { Defaults({{"rod_diameter", "0.1"}}); });
  EXPECT_NE(rod.find("rod_diameter = 0.1 m: must be smaller than bore_diameter"), std::string::npos)
      << rod;
  const std::string supply = ErrorOf([] { Defaults({{"supply_pressure", "2e5"}}); });
  EXPECT_NE(supply.find("supply_pressure = 200000 Pa: must exceed tank_pressure"),
            std::string::npos) << supply;
  const std::string beta = ErrorOf([] { Defaults({{"bulk_modulus", "-1e9"}}); });
  EXPECT_NE(beta.find("bulk_modulus = \"-1e9\": out of range"), std::string::npos) << beta;
}

TEST(Sizing, HoldsTheRigLoadNearTwoThirdsOfSupplyAndReachesTheVelocityBound) {
  const CylinderParams p = Defaults();
  const double load = 2 * 4000 * 9.81 + 400 * 9.81;  // 2T + rod and pulley weight [N]
  const double p_cap = (load + p.rod_area() * p.initial_rod_pressure) / p.cap_area();
  std::printf("static hold: p_cap = %.2f MPa = %.3f p_s\n", p_cap / 1e6, p_cap / p.supply_pressure);
  EXPECT_NEAR(p_cap / p.supply_pressure, 2.0 / 3.0, 0.05);
  // Full opening upward against the load (turbulent orifices, both edges): steady speed.
  const double k = p.valve_coefficient(), ac = p.cap_area(), ar = p.rod_area();
  const double v = std::sqrt((ac * p.supply_pressure - ar * p.tank_pressure - load) * k * k /
                             (ac * ac * ac + ar * ar * ar));
  std::printf("full-open speed up with the load: %.3f m/s (bound 0.09)\n", v);
  EXPECT_GT(v, 1.3 * 0.09);
}

TEST(LuGre, SteadyStateIsTheStribeckCurve) {
  const CylinderParams p = Defaults();
  const LuGre lugre(p.friction);
  const auto& f = p.friction;
  for (double v : {-0.2, -0.03, -0.01, -0.002, 0.001, 0.005, 0.01, 0.02, 0.09, 0.3}) {
    // Independent integration of z' = v - sigma0 |v| z / g(v): small explicit Euler steps.
    // (z relaxes at rate sigma0 |v| / g: 20 time constants, 1000 steps each.)
    double z = 0;
    const double dt = 1e-3 * lugre.StribeckLevel(v) / (f.sigma0 * std::abs(v));
    for (int i = 0; i < 20000; ++i) z += dt * lugre.BristleRate(z, v);
    const double stribeck = (v > 0 ? 1 : -1) * (f.coulomb + (f.stiction - f.coulomb) *
                                                std::exp(-std::pow(v / f.stribeck, 2))) +
                            f.sigma2 * v;
    EXPECT_NEAR(lugre.Force(z, v), stribeck, 0.01 * std::abs(stribeck)) << v;
    // The exact step lands on the same steady state.
    EXPECT_NEAR(lugre.Force(lugre.StepBristle(0, v, 10.0), v), stribeck, 1e-9 * f.stiction);
  }
}

TEST(LuGre, PreslidingIsASpringOfStiffnessSigma0) {
  const CylinderParams p = Defaults();
  const LuGre lugre(p.friction);
  // Creep 0.2 um at 1 um/s: far below the breakaway displacement Fs/sigma0 = 50 um.
  double z = 0, x = 0;
  const double v = 1e-6, dt = 1e-4;
  for (int i = 0; i < 2000; ++i) z = lugre.StepBristle(z, v, dt), x += v * dt;
  const double spring = (lugre.Force(z, v) - (p.friction.sigma1 + p.friction.sigma2) * v) / x;
  std::printf("presliding stiffness %.4g N/m (sigma0 = %.4g)\n", spring, p.friction.sigma0);
  EXPECT_NEAR(spring, p.friction.sigma0, 0.01 * p.friction.sigma0);
}

// Loop of friction against velocity for v = v0 + dv sin(2 pi f t): (area, F up - F down at v0).
std::pair<double, double> Loop(const LuGre& lugre, double v0, double dv, double freq) {
  const double w = 2 * std::numbers::pi * freq, dt = 1e-3 / freq / 100;
  double z = lugre.StepBristle(0, v0, 10.0), area = 0, up = 0, down = 0;
  double v_prev = v0, f_prev = lugre.Force(z, v0);
  const int n = static_cast<int>(std::lround(3.0 / freq / dt));
  for (int i = 1; i <= n; ++i) {
    const double t = i * dt, v = v0 + dv * std::sin(w * t);
    z = lugre.StepBristle(z, v, dt);
    const double f = lugre.Force(z, v);
    if (t > 2.0 / freq) {  // last period, after the start transient
      area += 0.5 * (f + f_prev) * (v - v_prev);
      const double phase = std::fmod(w * t, 2 * std::numbers::pi);
      if (std::abs(phase) < w * dt) up = f;                            // v = v0, accelerating
      if (std::abs(phase - std::numbers::pi) < w * dt) down = f;       // v = v0, decelerating
    }
    v_prev = v;
    f_prev = f;
  }
  return {std::abs(area), up - down};
}

TEST(LuGre, OscillatingVelocityShowsHysteresis) {
  // Canudas de Wit et al. (1995), as in the paper's Fig. 12: a velocity oscillating in the
  // Stribeck region gives a friction-velocity loop that opens as the frequency rises (frictional
  // memory of the bristles) and closes onto the Stribeck curve when slow.
  const CylinderParams p = Defaults();
  const LuGre lugre(p.friction);
  const auto [slow_area, slow_gap] = Loop(lugre, 0.01, 0.008, 0.1);
  const auto [fast_area, fast_gap] = Loop(lugre, 0.01, 0.008, 10.0);
  std::printf("hysteresis at 0.1 Hz: loop %.3g W, gap %.1f N; at 10 Hz: loop %.3g W, gap %.1f N\n",
              slow_area, slow_gap, fast_area, fast_gap);
  EXPECT_GT(std::abs(fast_gap), 0.05 * p.friction.coulomb);
  EXPECT_LT(slow_area, 0.1 * fast_area);
  // Friction lags the velocity: higher while accelerating than while decelerating.
  EXPECT_GT(fast_gap, 0.0);
}

TEST(Cylinder, ExplicitEulerIsUnstableWhereTheImplicitStepIsNot) {
  // Rod on its top stop, valve fully open up: the rod chamber (smallest volume) drains to tank.
  // Near dp = 0 the orifice rate is beta k / (V sqrt(dp_lam)) ~ 2700 1/s: explicit Euler at 1 ms
  // (MuJoCo's act integration) overshoots below tank and oscillates with growing amplitude.
  const CylinderParams p = Defaults();
  const double dt = 1e-3;
  const Cylinder cyl(p, -0.15, 0.15, dt);
  CylinderState implicit_state = cyl.InitialState(), explicit_state = cyl.InitialState();
  implicit_state.spool = explicit_state.spool = 1.0;
  double explicit_dev = 0, implicit_dev = 0;
  for (int i = 0; i < 400; ++i) {
    implicit_state = cyl.Step(implicit_state, {0.15, 0.0, 1.0});
    const auto rates = cyl.PressureRates(explicit_state, 0.15, 0.0);
    explicit_state.p_cap += dt * rates(0);
    explicit_state.p_rod += dt * rates(1);
    if (i > 300) {
      explicit_dev = std::max(explicit_dev, std::abs(explicit_state.p_rod - p.tank_pressure));
      implicit_dev = std::max(implicit_dev, std::abs(implicit_state.p_rod - p.tank_pressure));
    }
  }
  std::printf("rod chamber vs tank after 0.3 s: explicit %.3g Pa, implicit %.3g Pa\n",
              explicit_dev, implicit_dev);
  EXPECT_LT(implicit_dev, 10.0);
  EXPECT_TRUE(!std::isfinite(explicit_dev) || explicit_dev > 1e5);
}

TEST(Cylinder, ImplicitStepConvergesAsTheStepShrinks) {
  // Rod at rest, valve stepped open: pressure transients at dt, dt/10, dt/100 (first order).
  const CylinderParams p = Defaults();
  auto run = [&](double dt) {
    const Cylinder cyl(p, -0.15, 0.15, dt);
    CylinderState s = cyl.InitialState();
    const int n = static_cast<int>(std::lround(0.05 / dt));
    for (int i = 0; i < n; ++i) s = cyl.Step(s, {0.1, 0.0, 0.3});
    return s.p_cap;
  };
  const double a = run(1e-3), b = run(1e-4), c = run(1e-5);
  std::printf("p_cap at 50 ms: %.1f / %.1f / %.1f Pa (dt = 1e-3, 1e-4, 1e-5 s)\n", a, b, c);
  EXPECT_LT(std::abs(b - c), std::abs(a - c));
  EXPECT_NEAR(a, c, 0.01 * std::abs(c));
}


// The lowering limit of the sizing check (CylinderParams::LoweringCapPressure) against the plant
// itself: the rod driven down at a steady 0.05 m/s with the valve held at -0.3, the integrated
// pressures settle where the flows balance; the load that balances them is A_cap p_cap - A_rod
// p_rod, and the formula must give the same cap pressure for that load.
TEST(Cylinder, LoweringCapPressureMatchesTheIntegratedPlant) {
  const CylinderParams p = Defaults({{"relief_pressure", "40e6"}});  // reliefs out of the way
  const double dt = 1e-3, v = -0.05;
  const Cylinder cyl(p, -0.15, 0.15, dt);
  CylinderState s = cyl.InitialState();
  double x = 0.1;
  for (int i = 0; i < 3000; ++i) {
    x += v * dt;
    s = cyl.Step(s, {x, v, -0.3});
  }
  const double force = p.cap_area() * s.p_cap - p.rod_area() * s.p_rod;
  const double predicted = p.LoweringCapPressure(force);
  std::printf("lowering at %.2f m/s, u -0.3: p_cap %.4f MPa, p_rod %.4f MPa, load %.0f N; "
              "formula p_cap %.4f MPa\n", v, s.p_cap / 1e6, s.p_rod / 1e6, force, predicted / 1e6);
  EXPECT_NEAR(predicted, s.p_cap, 0.01 * s.p_cap);
}

}  // namespace
}  // namespace ahc
