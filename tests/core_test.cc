// Core unit tests: MuJoCo-free physics and parsing, checked against analytic values.
#include <array>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

#include "core/base/params.h"
#include "core/control/controller.h"
#include "core/control/planner.h"
#include "core/control/valve_gain.h"
#include "core/rope/cable.h"
#include "core/sea/sea_state.h"
#include "core/sea/spectrum.h"

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

SeaStateParams Sea(std::vector<std::pair<std::string, std::string>> kv) {
  ParamSet set(SeaStateParams::Specs(), "sea.");
  for (auto& [k, v] : kv) set.Set(k, v);
  return SeaStateParams::From(set);
}

using ahc::testing::ErrorOf;

TEST(Params, StrictNumbers) {
  double v;
  EXPECT_TRUE(ParseReal(" 2.5 ", &v));
  EXPECT_EQ(v, 2.5);
  EXPECT_TRUE(ParseReal("-1e-3", &v));
  EXPECT_EQ(v, -1e-3);
  for (const char* bad : {"2.0x", "", " ", "nan", "inf", "1e999", "1,5", "0x", "2 3"}) {
    EXPECT_FALSE(ParseReal(bad, &v)) << bad;
  }
  int64_t i;
  EXPECT_TRUE(ParseInteger("42", &i));
  EXPECT_EQ(i, 42);
  EXPECT_FALSE(ParseInteger("4.2", &i));
  EXPECT_FALSE(ParseInteger("7z", &i));
}

TEST(Params, ErrorsNameFieldValueAndRange) {
  const std::string neg = ErrorOf([] { Sea({{"hs", "-1"}}); });
  EXPECT_NE(neg.find("sea.hs"), std::string::npos) << neg;
  EXPECT_NE(neg.find("\"-1\""), std::string::npos) << neg;
  EXPECT_NE(neg.find("[0, 20] m"), std::string::npos) << neg;
  const std::string bad = ErrorOf([] { Sea({{"period", "2.0x"}}); });
  EXPECT_NE(bad.find("sea.period = \"2.0x\": not a number"), std::string::npos) << bad;
  const std::string unknown = ErrorOf([] { Sea({{"heigth", "1"}}); });
  EXPECT_NE(unknown.find("sea.heigth: unknown key"), std::string::npos) << unknown;
  const std::string choice = ErrorOf([] { Sea({{"kind", "stormy"}}); });
  EXPECT_NE(choice.find("one of regular|irregular|file"), std::string::npos) << choice;
  const std::string file = ErrorOf([] { Sea({{"kind", "file"}}); });
  EXPECT_NE(file.find("sea.file"), std::string::npos) << file;
}

TEST(Rope, DerivedUnstretchedLengthCarriesTheWeight) {
  // L0 = L EA / (EA + W): the rope stretched to L then pulls exactly W.
  for (const double w : {1.0e3, 39240.0, 2.0e6}) {
    const double l0 = StaticUnstretchedLength(4e7, 39.0, w);
    const RopeParams rope{4e7, l0, 0.0};
    EXPECT_NEAR(RopeTension(rope, 39.0, 0.0), w, 1e-9 * w) << w;
  }
}

// The explicit spring-damper's stability edge (semi-implicit Euler, as MuJoCo steps a plugin's
// passive force): undamped 2 / omega; with damping the recurrence itself is bounded just below
// the returned timestep and grows just above it.
TEST(Rope, ExplicitStableTimestepIsTheEdgeOfTheRecurrence) {
  EXPECT_DOUBLE_EQ(ExplicitStableTimestep(4e6, 0, 1.0 / 400), 2 / std::sqrt(1e4));
  EXPECT_TRUE(std::isinf(ExplicitStableTimestep(0, 10, 1)));
  auto growth = [](double k, double c, double w, double dt) {
    double x = 1, v = 0, peak = 0;
    for (int i = 0; i < 20000; ++i) {
      v += dt * w * (-k * x - c * v);  // force, then position with the new velocity
      x += dt * v;
      peak = std::max(peak, std::abs(x));
    }
    return peak;
  };
  for (const auto& [k, c, w] : {std::array<double, 3>{1.3e6, 6000, 1 / 97.6},
                                std::array<double, 3>{2e9, 2e6, 1 / 4000.0},
                                std::array<double, 3>{1e5, 0, 1.0}}) {
    const double dt = ExplicitStableTimestep(k, c, w);
    const double below = growth(k, c, w, 0.98 * dt), above = growth(k, c, w, 1.02 * dt);
    std::printf("k %g c %g w %g: dt* %.4g s; peak |x| at 0.98 dt* %.3g, at 1.02 dt* %.3g\n", k, c,
                w, dt, below, above);
    EXPECT_LT(below, 50);  // bounded (undamped near the edge the discrete orbit is elongated)
    EXPECT_GT(above, 1e3);
  }
}

// A plan that starts outside its (tightened) position bounds, as a hand-over from the direct
// reference can start it, comes back inside and plans again, with the heave still asking for
// more: the reference, stepped as the controller steps it (x'' = a over each step D), never
// stays outside (it once rested 5 mm out for the rest of a run, the rod on its bound).
TEST(Planner, StartedOutsideTheBoundsItComesBackIn) {
  const PlannerParams p;  // the rig's: +-0.12 m, +-0.09 m/s, 0.1 m/s^2, 2 % margin
  const double x_lo = (1 - p.margin) * p.position_min, x_hi = (1 - p.margin) * p.position_max;
  const double a_max = p.acceleration_share * p.acceleration_max, d = p.step;
  for (const double sign : {-1.0, 1.0}) {
    ReferencePlanner planner(p);
    const std::vector<double> target(p.steps, sign * 0.2), accel(p.steps, 0.0);
    double x = sign * 0.1227, v = sign * 0.01, a = 0;  // outside, still moving out
    int first_ok = -1;
    double peak = 0;
    for (int step = 0; step < 100; ++step) {
      const PlanResult r = planner.Plan(x, v, a, target, accel);
      if (r.ok && first_ok < 0) first_ok = step;
      if (first_ok >= 0) EXPECT_TRUE(r.ok) << "sign " << sign << ", step " << step;
      EXPECT_LE(std::abs(r.a), p.acceleration_max + 1e-12);
      a = r.a;
      x += v * d + 0.5 * a * d * d;
      v += a * d;
      peak = std::max(peak, std::abs(x));
    }
    // Back inside within a few seconds (the distance at sqrt(a' dist)), then held at the bound
    // it is asked past, at rest.
    EXPECT_GE(first_ok, 0) << "sign " << sign;
    EXPECT_LE(first_ok * d, 4.0) << "sign " << sign;
    EXPECT_LT(peak, 0.1227 + 0.01 * 0.01 / (2 * a_max) + 1e-9) << "sign " << sign;
    EXPECT_GE(x, x_lo - 1e-9);
    EXPECT_LE(x, x_hi + 1e-9);
    EXPECT_NEAR(std::abs(x), x_hi, 0.002) << "sign " << sign;
    EXPECT_LT(std::abs(v), 1e-3) << "sign " << sign;
    std::printf("started at %+.4f m: plans again after %.1f s, ends at %+.4f m, %+.5f m/s\n",
                sign * 0.1227, first_ok * d, x, v);
  }
}

// The friction observer, eq. (11)-(13), on the rod's free body:
// m_rod (x'' + w'') = x3 - F - 2T - m_rod g. The rod follows a prescribed motion, and its chamber
// pressures give what that body needs; the reference x_d = -w/2 (kind backstepping, no bounds)
// moves at v_ref, with the rod where v_ref = v.
struct ObserverTrace {
  double max_abs = 0;    // largest |F_hat| [N]
  double max_error = 0;  // largest |F_hat - F| over [check_from, end] [N]
  double final_error = 0;
  double min_est = 1e300, max_est = -1e300;  // F_hat's range over [check_from, end] [N]
};

struct RodMotion {
  double v = 0, a = 0, friction = 0, tension = 500e3, v_ref = 0;
};

ObserverTrace RunObserver(const char* observer, double tension_filter_time, double duration,
                          double check_from, const std::function<RodMotion(double t)>& rod) {
  ParamSet set(ControllerParams::Specs(), "");
  // The full-scale scene's cylinder and masses.
  const std::pair<const char*, std::string> config[] = {
      {"kind", "backstepping"},         {"engage_time", "0"},
      {"nominal_bore_diameter", "0.315"}, {"nominal_rod_diameter", "0.22"},
      {"nominal_mass", "203000"},       {"nominal_rod_mass", "3000"},
      {"observer_eps", "0.04"},         {"observer", observer},
      {"tension_filter_time", std::to_string(tension_filter_time)},
      // The pressures here are prescribed, not the valve's: nothing for the valve-gain estimate.
      {"valve_gain_adapt", "off"}};
  for (const auto& [key, value] : config) set.Set(key, value);
  const ControllerParams p = ControllerParams::From(set);
  const VsController c(p, -1.5, 1.5);
  const double a_cap = kPi / 4 * 0.315 * 0.315, a_rod = a_cap - kPi / 4 * 0.22 * 0.22;
  const double m = 3000, g = 9.81, tc = p.control_period;
  ControllerState s, next;
  ObserverTrace out;
  double x = -1.0, x_d = -1.0;
  for (int i = 0; i * tc < duration; ++i) {
    const double t = i * tc;
    const RodMotion r = rod(t);
    ControlInput in;
    in.x = x;
    in.v = r.v;
    in.heave = -2 * x_d;
    in.heave_rate = -2 * r.v_ref;
    in.tension = r.tension;
    in.p_rod = 1e6;
    in.p_cap = (2 * r.tension + m * g + r.friction + m * r.a + a_rod * in.p_rod) / a_cap;
    const double est = c.Update(s, in, &next).friction_est;
    s = next;
    x += r.v * tc;
    x_d += r.v_ref * tc;
    out.max_abs = std::max(out.max_abs, std::abs(est));
    if (t >= check_from) {
      out.max_error = std::max(out.max_error, std::abs(est - r.friction));
      out.min_est = std::min(out.min_est, est);
      out.max_est = std::max(out.max_est, est);
    }
    out.final_error = std::abs(est - r.friction);
  }
  return out;
}

// With the tension fed forward low-passed (the full-scale scene's 0.5 s), the observer still
// balances the rod on the tension as measured: the rope's dynamic tension is not friction.
TEST(Controller, FrictionObserverSeesTheRodsTensionAsMeasured) {
  const double friction = 20e3;
  for (const char* observer : {"published", "on"}) {
    const ObserverTrace r = RunObserver(observer, 0.5, 5.0, 2.0, [&](double t) {
      RodMotion r;
      r.v = r.v_ref = 0.2;
      r.friction = friction;
      r.tension = 500e3 + 60e3 * std::sin(2 * kPi * 0.9 * t);  // the payload bouncing
      return r;
    });
    std::printf("observer %s, +-60 kN of rope tension at 0.9 Hz: largest error %.1f N of %.0f N\n",
                observer, r.max_error, friction);
    EXPECT_LT(r.max_error, 0.01 * friction) << observer;
  }
}

// A rod that slides, sticks for 4 s under a static force above the sliding friction, then slips
// back. As published, the observer integrates the static force while tanh(v / eps) ~ 0 and lets
// go of it as a spike at the slip; the default form holds its estimate, and both end at the
// sliding friction.
TEST(Controller, FrictionObserverDoesNotWindUpWhileTheRodSticks) {
  const double coulomb = 18e3, stuck = 22e3;
  auto rod = [&](double t) {
    RodMotion r;
    if (t < 2) {  // sliding up
      r.v = 0.1, r.friction = coulomb;
    } else if (t < 6) {  // stuck, creeping at 0.1 mm/s
      r.v = 1e-4, r.friction = stuck;
    } else if (t < 6.2) {  // slipping back, at -1 m/s^2
      r.v = 1e-4 - (t - 6), r.a = -1, r.friction = r.v > 0 ? stuck : -coulomb;
    } else {
      r.v = 1e-4 - 0.2, r.friction = -coulomb;
    }
    r.v_ref = r.v;
    return r;
  };
  const ObserverTrace published = RunObserver("published", 0, 9.0, 8.0, rod);
  const ObserverTrace aware = RunObserver("on", 0, 9.0, 8.0, rod);
  std::printf("stuck 4 s under %.0f N: largest |F_hat| %.0f N as published, %.0f N stick-aware; "
              "error 1 s after the slip %.1f N and %.1f N\n", stuck, published.max_abs,
              aware.max_abs, published.final_error, aware.final_error);
  EXPECT_GT(published.max_abs, 3 * stuck);
  EXPECT_LE(aware.max_abs, 1.1 * stuck);  // its slow creep (tanh = 0.0025) still counts a little
  EXPECT_LT(aware.max_error, 0.02 * coulomb);
  EXPECT_LT(published.final_error, 0.02 * coulomb);
}

// The rod slides, then sticks (its velocity dithering about 0 by 10 um/s) while the reference
// moves on at 20 mm/s. The default form pushes the way phi2 asks, with the sliding friction it
// has learnt, times tanh(phi2 / eps) (phi2 >= v_ref as the rod falls behind); as published, the
// estimate follows the dithering sign and is ~0.
TEST(Controller, FrictionObserverPushesTheWayTheRodIsAskedToGo) {
  const double coulomb = 18e3, v_ref = 0.02, eps = 0.04;
  auto rod = [&](double t) {
    RodMotion r;
    if (t < 2) {
      r.v = r.v_ref = 0.1, r.friction = coulomb;
    } else if (t < 2.2) {  // stopping at 0.5 m/s^2
      r.v = r.v_ref = 0.1 - 0.5 * (t - 2), r.a = -0.5, r.friction = coulomb;
    } else {
      r.v = (static_cast<int>(t * 1000) % 2 ? 1e-5 : -1e-5), r.v_ref = v_ref;
      r.friction = coulomb;  // stuck: the static friction holds what the rod is pushed with
    }
    return r;
  };
  const ObserverTrace published = RunObserver("published", 0, 3.5, 2.4, rod);
  const ObserverTrace aware = RunObserver("on", 0, 3.5, 2.4, rod);
  std::printf("stuck, asked to move at 20 mm/s: F_hat in [%.0f, %.0f] N as published, "
              "[%.0f, %.0f] N on the commanded direction\n", published.min_est,
              published.max_est, aware.min_est, aware.max_est);
  EXPECT_GT(aware.min_est, 0.99 * coulomb * std::tanh(v_ref / eps));
  // Bounded: a_hat grew on the way to rest, where tanh(v / eps) < 1 under a constant friction.
  EXPECT_LE(aware.max_est, 1.5 * coulomb);
  EXPECT_LT(std::max(-published.min_est, published.max_est), 0.05 * coulomb);
}

// The VS law's position-bound approach curves, eq. (22)-(26): each slope is the derivative of its
// curve (the bound controller's phi2' = slope x'), on both sides of the tangency x_A, and the
// curves are C1 there.
TEST(Controller, ApproachSlopesAreTheCurvesDerivatives) {
  ParamSet set(ControllerParams::Specs(), "");
  set.Set("nominal_mass", "16400");
  set.Set("nominal_rod_mass", "400");
  const VsController c(ControllerParams::From(set), -0.15, 0.15);
  const double k = c.params().k_oa, a = c.params().acceleration_max, h = 1e-7;
  const double xa_up = c.params().position_max - a / (k * k);
  const double xa_lo = c.params().position_min + a / (k * k);
  int checked = 0;
  for (double x = -0.119; x <= 0.119; x += 0.0005) {
    double up_slope = 0, lo_slope = 0;
    c.UpperApproach(x, &up_slope);
    c.LowerApproach(x, &lo_slope);
    const double up_num = (c.UpperApproach(x + h) - c.UpperApproach(x - h)) / (2 * h);
    const double lo_num = (c.LowerApproach(x + h) - c.LowerApproach(x - h)) / (2 * h);
    if (std::abs(x - xa_up) > 2 * h) EXPECT_NEAR(up_slope, up_num, 1e-5 * (1 + std::abs(up_num)));
    if (std::abs(x - xa_lo) > 2 * h) EXPECT_NEAR(lo_slope, lo_num, 1e-5 * (1 + std::abs(lo_num)));
    ++checked;
  }
  EXPECT_GT(checked, 400);
  // C1 at the tangency: both sides give k.
  double left = 0, right = 0;
  c.LowerApproach(xa_lo - 1e-9, &left);
  c.LowerApproach(xa_lo + 1e-9, &right);
  EXPECT_NEAR(left, k, 1e-6);
  EXPECT_NEAR(right, k, 1e-3);
  c.UpperApproach(xa_up - 1e-9, &left);
  c.UpperApproach(xa_up + 1e-9, &right);
  EXPECT_NEAR(left, -k, 1e-3);
  EXPECT_NEAR(right, -k, 1e-6);
}

// The valve-gain estimator on a force model of its own (x3' = theta F(t) xv(t) - D(t), F, xv and
// D of their own choosing): it converges to theta from the prior 1, holds where the valve gives
// no information, and is projected onto its range.
TEST(ValveGain, FitsTheFlowRatioHoldsWithoutExcitationAndIsProjected) {
  const double tc = 1e-3, scale = 4e7;  // [s], f4 of the open valve [N/s]
  auto run = [&](double theta, double opening, double seconds, ValveGainParams p) {
    const ValveGainEstimator est(p, tc, scale);
    ValveGainState s, next;
    double x3 = 80e3;  // [N]
    for (long k = 0; k * tc < seconds; ++k) {
      const double t = k * tc;
      const double xv = opening * std::sin(2 * std::numbers::pi * t / 8);
      const double f = scale * (1 + 0.3 * std::cos(t));    // f4 changes with the pressures
      const double drift = scale * opening * 0.9 * std::sin(2 * std::numbers::pi * t / 8 + 0.1);
      est.Step(s, x3, drift, f * xv, true, &next);
      s = next;
      x3 += (theta * f * xv - drift) * tc;  // exact per tick, then the trapezoid's error
    }
    return s.gain;
  };
  ValveGainParams p;
  for (const double theta : {0.6, 0.75, 1.0, 1.25, 1.6}) {
    const double fit = run(theta, 0.2, 60, p);
    std::printf("theta %.2f: estimate %.5f\n", theta, fit);
    EXPECT_NEAR(fit, theta, 2e-3 * theta);
  }
  // No spool opening: nothing to learn, the prior holds.
  EXPECT_DOUBLE_EQ(run(1.5, 0.0, 30, p), 1.0);
  // Projection.
  EXPECT_DOUBLE_EQ(run(3.0, 0.2, 60, p), p.max);
  EXPECT_DOUBLE_EQ(run(0.2, 0.2, 60, p), p.min);
  // Inactive ticks (a fault, the law off) change nothing; adapt off reads 1.
  {
    const ValveGainEstimator est(p, tc, scale);
    ValveGainState s, next;
    s.gain = 1.3;
    est.Step(s, 1e5, 1e6, 1e6, false, &next);
    EXPECT_EQ(next.gain, 1.3);
    EXPECT_EQ(next.primed, 0);
    p.adapt = false;
    EXPECT_EQ(ValveGainEstimator(p, tc, scale).Step(s, 1e5, 1e6, 1e6, true, &next), 1.0);
  }
}

TEST(SeaState, RegularRmsAndDerivativesAreAnalytic) {
  const SeaState sea(Sea({{"amplitude", "0.2"}, {"period", "8"}, {"ramp", "10"}}));
  // After the ramp, over whole periods: rms = A / sqrt(2).
  const int n = 80000;
  double sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = sea.Heave(16.0 + 80.0 * i / n).z;
    sum2 += z * z;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2 / std::sqrt(2.0), 1e-9);
  // Derivatives agree with central differences, ramp included.
  for (double t : {0.5, 3.0, 7.3, 9.9, 12.0, 31.1}) {
    const double h = 1e-5;
    const HeaveSample s = sea.Heave(t), a = sea.Heave(t - h), b = sea.Heave(t + h);
    EXPECT_NEAR(s.zd, (b.z - a.z) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(s.zdd, (b.zd - a.zd) / (2 * h), 1e-7) << t;
  }
  // The ramp starts the vessel at rest.
  const HeaveSample s0 = sea.Heave(0.0);
  EXPECT_EQ(s0.z, 0.0);
  EXPECT_EQ(s0.zd, 0.0);
  EXPECT_EQ(s0.zdd, 0.0);
}

TEST(Spectrum, JonswapIntegratesToHsSquaredOver16) {
  for (double gamma : {1.0, 3.3, 7.0}) {
    const JonswapParams p{2.0, 8.0, gamma, 0.07, 0.09};
    double m0 = 0;
    const double dw = 1e-4;
    for (double w = dw / 2; w < 20.0; w += dw) m0 += JonswapDensity(p, w) * dw;
    EXPECT_NEAR(4.0 * std::sqrt(m0), 2.0, 0.02) << gamma;  // A_gamma normalization, DNV
  }
}

// DNV-RP-C205 (2021) 3.5.7, written out here on its own: the Torsethaugen peaks of (hs, tp).
struct DnvPeaks {
  double h1, t1, g1, h2, t2;
};
DnvPeaks DnvTorsethaugen(double hs, double tp) {
  const double g = 9.80665, tf = 6.6 * std::pow(hs, 1.0 / 3.0);
  if (tp <= tf) {
    const double el = std::min(1.0, (tf - tp) / (tf - 2.0 * std::sqrt(hs)));
    const double r = 0.7 + 0.3 * std::exp(-4.0 * el * el);
    const double g1 = 35.0 * std::pow(2 * kPi / g * r * hs / (tp * tp), 0.857);
    return {r * hs, tp, std::max(1.0, g1), std::sqrt(1 - r * r) * hs, tf + 2.0};
  }
  const double eu = std::min(1.0, (tp - tf) / (25.0 - tf));
  const double r = 0.6 + 0.4 * std::exp(-eu * eu / 0.09);
  const double g1 = 35.0 * std::pow(2 * kPi / g * hs / (tf * tf), 0.857) * (1 + 6 * eu);
  const double h2 = std::sqrt(1 - r * r) * hs;
  return {r * hs, tp, std::max(1.0, g1), h2, 6.6 * std::pow(h2, 1.0 / 3.0)};
}

// m0 on a plain uniform grid, and the periods of the density's local maxima.
struct Moments {
  double m0 = 0;
  std::vector<double> peak_periods;
};
template <typename Density>
Moments Integrate(Density s) {
  Moments out;
  const double dw = 1e-4;
  double prev2 = 0, prev = 0;
  for (double w = dw; w < 25.0; w += dw) {
    const double v = s(w);
    out.m0 += v * dw;
    if (prev > prev2 && prev >= v && prev > 1e-9) out.peak_periods.push_back(2 * kPi / (w - dw));
    prev2 = prev, prev = v;
  }
  return out;
}

TEST(Spectrum, TorsethaugenPeaksMomentsAndShapeAsDnvRpC205) {
  // Wind-dominated and swell-dominated seas, a gentle one (gamma 1) and a steep one.
  for (auto [hs, tp] : {std::pair{4.0, 8.0}, {2.0, 15.0}, {1.0, 5.5}, {6.0, 18.0}, {0.5, 12.0}}) {
    const DnvPeaks want = DnvTorsethaugen(hs, tp);
    const auto peaks = TorsethaugenPeaks(hs, tp);
    EXPECT_NEAR(peaks[0].hs, want.h1, 1e-12 * hs);
    EXPECT_NEAR(peaks[0].tp, want.t1, 1e-12);
    EXPECT_NEAR(peaks[0].gamma, want.g1, 1e-9);
    EXPECT_NEAR(peaks[1].hs, want.h2, 1e-12 * hs);
    EXPECT_NEAR(peaks[1].tp, want.t2, 1e-12);
    EXPECT_EQ(peaks[1].gamma, 1.0);
    // The formula's shape in the other arrangement, A omega^-4 exp(-B omega^-4) (A = 3.26 / 16
    // H^2 w_p^3, B = w_p^4) times the peak factor.
    for (const WaveSystemParams& p : peaks) {
      const double wp = 2 * kPi / p.tp;
      const double ag = (1 + 1.1 * std::pow(std::log(p.gamma), 1.19)) / p.gamma;
      for (double w : {0.5 * wp, 0.9 * wp, wp, 1.2 * wp, 3 * wp}) {
        const double sigma = w <= wp ? 0.07 : 0.09;
        const double want_s = ag * 3.26 / 16 * p.hs * p.hs * std::pow(wp, 3) / std::pow(w, 4) *
                              std::exp(-std::pow(wp / w, 4)) *
                              std::pow(p.gamma, std::exp(-std::pow(w - wp, 2) /
                                                         (2 * sigma * sigma * wp * wp)));
        EXPECT_NEAR(FormulaDensity(p, w), want_s, 1e-12 * want_s) << hs << " " << tp;
      }
      // DNV's A_gamma is within a few per cent of the normalization.
      EXPECT_NEAR(WaveSystem(p).scale(), 1.0, 0.035) << p.gamma;
    }
    // Each peak's density has its maximum at its period; the sea's m0 = Hs^2 / 16 and its
    // highest maximum at tp; the other peak shows as a second maximum where it is apart
    // enough (a swell close under a steep wind sea is only a shoulder).
    const WaveSystem a(peaks[0]), b(peaks[1]);
    for (const WaveSystem* sys : {&a, &b}) {
      const Moments one = Integrate([&](double w) { return sys->Density(w); });
      ASSERT_EQ(one.peak_periods.size(), 1u);
      EXPECT_NEAR(one.peak_periods[0], sys->params().tp, 0.005 * sys->params().tp);
    }
    const Moments m = Integrate([&](double w) { return a.Density(w) + b.Density(w); });
    EXPECT_NEAR(m.m0, hs * hs / 16, 0.01 * hs * hs / 16) << hs << " " << tp;
    double top = 0, top_period = 0;
    for (double w = 0.01; w < 30; w += 1e-4) {
      const double v = a.Density(w) + b.Density(w);
      if (v > top) top = v, top_period = 2 * kPi / w;
    }
    EXPECT_NEAR(top_period, tp, 0.01 * tp) << hs << " " << tp;
    ASSERT_GE(m.peak_periods.size(), 1u);
    if (m.peak_periods.size() == 2) {
      // The other's maximum, moved toward the primary by the primary's omega^-4 flank.
      const double other = want.t2, found = m.peak_periods[other > tp ? 0 : 1];
      EXPECT_NEAR(found, other, 0.07 * other) << hs << " " << tp;
      EXPECT_LT(std::abs(found - tp), std::abs(other - tp)) << hs << " " << tp;
    }
    std::printf("Torsethaugen Hs %.1f Tp %.1f: m0 %.5f (Hs^2/16 %.5f), peak %.3f s; peaks %.3f s "
                "(H %.3f m) and %.3f s (H %.3f m), gamma %.3f; %zu maxima\n", hs, tp, m.m0,
                hs * hs / 16, top_period, want.t1, want.h1, want.t2, want.h2, want.g1,
                m.peak_periods.size());
  }
}

TEST(Spectrum, OchiHubbleMomentsAndPeaks) {
  for (auto [l1, l2] : {std::pair{1.0, 3.0}, {2.7, 1.2}, {6.0, 8.0}}) {
    WaveSystemParams swell, wind;
    swell.form = wind.form = WaveSystemParams::Form::kOchiHubble;
    swell.hs = 2.0, swell.tp = 14.0, swell.lambda = l1;
    wind.hs = 1.5, wind.tp = 6.0, wind.lambda = l2;
    // The formula is normalized exactly (Gamma function): the scale is the quadrature's.
    EXPECT_NEAR(WaveSystem(swell).scale(), 1.0, 1e-6);
    EXPECT_NEAR(WaveSystem(wind).scale(), 1.0, 1e-6);
    const Moments m = Integrate([&](double w) {
      return FormulaDensity(swell, w) + FormulaDensity(wind, w);
    });
    EXPECT_NEAR(m.m0, (4.0 + 2.25) / 16, 0.01 * 6.25 / 16);
    for (const WaveSystemParams& p : {swell, wind}) {
      const Moments one = Integrate([&](double w) { return FormulaDensity(p, w); });
      ASSERT_EQ(one.peak_periods.size(), 1u);
      EXPECT_NEAR(one.peak_periods[0], p.tp, 0.005 * p.tp);
    }
    // Apart as these are, the sea shows both, each within 2 % (the other's flank moves it).
    ASSERT_EQ(m.peak_periods.size(), 2u) << l1 << " " << l2;
    EXPECT_NEAR(m.peak_periods[0], 14.0, 0.28) << l1 << " " << l2;
    EXPECT_NEAR(m.peak_periods[1], 6.0, 0.12) << l1 << " " << l2;
  }
}

TEST(Spectrum, JonswapScaledToHsExactly) {
  for (double gamma : {1.0, 3.3, 7.0, 10.0}) {
    WaveSystemParams p;
    p.hs = 2.0, p.tp = 8.0, p.gamma = gamma;
    const WaveSystem sys(p);
    const Moments m = Integrate([&](double w) { return sys.Density(w); });
    EXPECT_NEAR(m.m0, 0.25, 1e-4) << gamma;
    ASSERT_EQ(m.peak_periods.size(), 1u);
    EXPECT_NEAR(m.peak_periods[0], 8.0, 0.01);
  }
}

TEST(Spectrum, HeaveRaoShape) {
  const HeaveRao rao(7.0, 1.2);
  EXPECT_NEAR(std::abs(rao(0.01)), 1.0, 1e-3);  // long waves: the vessel rides them
  double best = 0, best_w = 0;
  for (double w = 0.1; w < 3.0; w += 1e-5) {
    if (std::abs(rao(w)) > best) best = std::abs(rao(w)), best_w = w;
  }
  EXPECT_NEAR(best, 1.2, 1e-6);
  EXPECT_NEAR(2 * kPi / best_w, 7.0, 1e-3);
  EXPECT_LT(std::abs(rao(2 * kPi / 3.0)), 0.5);  // short waves are filtered
}

// 4 sqrt(variance) of 3 h of the sea's elevation, sampled every dt (the record in *eta).
double ThreeHourHs(const SeaState& sea, double dt, std::vector<double>* eta) {
  for (double t = 0; t < 3 * 3600.0; t += dt) eta->push_back(sea.WaveElevation(t));
  double mean = 0, var = 0;
  for (double v : *eta) mean += v;
  mean /= eta->size();
  for (double v : *eta) var += (v - mean) * (v - mean);
  return 4.0 * std::sqrt(var / eta->size());
}

TEST(SeaState, JonswapThreeHoursHasRightHsAndTp) {
  const SeaState sea(Sea({{"kind", "irregular"}, {"hs", "2"}, {"tp", "8"}, {"gamma", "3.3"},
                          {"seed", "7"}}));
  const double dt = 0.25;
  std::vector<double> eta;
  const double hs = ThreeHourHs(sea, dt, &eta);
  const double tp = 1.0 / PeakFrequency(WelchPsd(eta, dt, 2048));
  std::printf("JONSWAP 3 h: Hs = %.4f m (target 2), Tp = %.3f s (target 8)\n", hs, tp);
  EXPECT_NEAR(hs, 2.0, 0.05 * 2.0);
  EXPECT_NEAR(tp, 8.0, 0.05 * 8.0);
}

// Every kind of two-peak sea: a generated 3 h record's Hs within 3 % of the total (the systems'
// Hs added in quadrature).
TEST(SeaState, TwoPeakSeasThreeHoursHaveTheirHs) {
  struct Case {
    std::vector<std::pair<std::string, std::string>> keys;
    double hs;
  };
  const std::vector<Case> cases = {
      {{{"spectrum", "torsethaugen"}, {"hs", "4"}, {"tp", "8"}, {"seed", "11"}}, 4.0},
      {{{"spectrum", "torsethaugen"}, {"hs", "2.5"}, {"tp", "16"}, {"seed", "12"}}, 2.5},
      {{{"spectrum", "ochi_hubble"}, {"hs", "1.5"}, {"tp", "6"}, {"lambda", "1.5"},
        {"swell_hs", "2"}, {"swell_tp", "14"}, {"swell_lambda", "4"}, {"seed", "13"}}, 2.5},
      {{{"hs", "1"}, {"tp", "6"}, {"gamma", "1.5"}, {"swell_hs", "0.8"}, {"swell_tp", "13"},
        {"swell_gamma", "6"}, {"seed", "14"}}, std::hypot(1.0, 0.8)},
  };
  for (const Case& c : cases) {
    auto keys = c.keys;
    keys.emplace_back("kind", "irregular");
    std::vector<double> eta;
    const double hs = ThreeHourHs(SeaState(Sea(keys)), 0.25, &eta);
    std::printf("%s 3 h: Hs = %.4f m (target %.4f)\n", keys[0].second.c_str(), hs, c.hs);
    EXPECT_NEAR(hs, c.hs, 0.03 * c.hs) << keys[0].second;
  }
}

TEST(SeaState, SpectrumKeysOfAnotherSpectrumAreRefused) {
  const std::string e = ErrorOf([] {
    Sea({{"kind", "irregular"}, {"spectrum", "torsethaugen"}, {"gamma", "2"}});
  });
  EXPECT_NE(e.find("sea.gamma = 2"), std::string::npos) << e;
  EXPECT_NE(e.find("torsethaugen"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([] { Sea({{"kind", "irregular"}, {"lambda", "3"}}); }).find("sea.lambda"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              Sea({{"kind", "irregular"}, {"spectrum", "ochi_hubble"}, {"sigma_a", "0.1"}});
            }).find("sea.sigma_a"),
            std::string::npos);
  // The breaking limit holds for every system.
  EXPECT_NE(ErrorOf([] {
              Sea({{"kind", "irregular"}, {"spectrum", "ochi_hubble"}, {"swell_hs", "9"},
                   {"swell_tp", "5"}});
            }).find("sea.swell_hs = 9"),
            std::string::npos);
}

TEST(SeaState, SameSeedSameMotionBitForBit) {
  auto params = [](const char* seed) {
    return Sea({{"kind", "irregular"}, {"hs", "2"}, {"seed", seed}});
  };
  const SeaState a(params("42")), b(params("42")), c(params("43"));
  bool differs = false;
  for (double t = 0; t < 600; t += 0.37) {
    const HeaveSample sa = a.Heave(t), sb = b.Heave(t);
    EXPECT_EQ(sa.z, sb.z);
    EXPECT_EQ(sa.zd, sb.zd);
    EXPECT_EQ(sa.zdd, sb.zdd);
    differs |= sa.z != c.Heave(t).z;
  }
  EXPECT_TRUE(differs);
}

TEST(SeaState, IrregularHeaveIsElevationThroughRao) {
  const SeaState sea(Sea({{"kind", "irregular"}, {"hs", "2"}, {"ramp", "0"}}));
  const HeaveRao rao(7.0, 1.2);
  for (const WaveComponent& c : sea.components()) {
    EXPECT_NEAR(c.heave_amplitude, std::abs(rao(c.omega)) * c.amplitude, 1e-15);
  }
}

class HeaveFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() /
            ("ahc_heave_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv");
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_;
};

TEST_F(HeaveFile, SplineFollowsSampledSine) {
  std::string text = "t,z\n";
  for (int i = 0; i <= 4000; ++i) {
    const double t = 0.01 * i;
    char row[64];
    std::snprintf(row, sizeof(row), "%.17g,%.17g\n", t, 0.3 * std::sin(2 * kPi * t / 6.0));
    text += row;
  }
  const SeaState sea(Sea({{"kind", "file"}, {"file", Write(text)}, {"ramp", "0"}}));
  const double w = 2 * kPi / 6.0;
  for (double t = 1.003; t < 39.0; t += 0.731) {
    const HeaveSample s = sea.Heave(t);
    EXPECT_NEAR(s.z, 0.3 * std::sin(w * t), 1e-7);
    EXPECT_NEAR(s.zd, 0.3 * w * std::cos(w * t), 1e-5);
    EXPECT_NEAR(s.zdd, -0.3 * w * w * std::sin(w * t), 1e-3);
  }
  EXPECT_EQ(sea.end_time(), 40.0);
}

TEST_F(HeaveFile, MalformedRowsNameLineAndValue) {
  const std::string p = Write("t,z\n0,0\n1,0.1\n2,0.2x\n3,0\n");
  const std::string e = ErrorOf([&] { SeaState(Sea({{"kind", "file"}, {"file", p}})); });
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("0.2x"), std::string::npos) << e;
  const std::string p2 = Write("t,z\n0,0\n1,0.1\n1,0.2\n3,0\n");
  const std::string e2 = ErrorOf([&] { SeaState(Sea({{"kind", "file"}, {"file", p2}})); });
  EXPECT_NE(e2.find("does not increase"), std::string::npos) << e2;
}

TEST(Rope, TensionOnlyElastic) {
  const RopeParams p{4e7, 40.0, 6000.0};
  EXPECT_EQ(RopeTension(p, 39.9, 0.0), 0.0);   // slack
  EXPECT_EQ(RopeTension(p, 39.9, 1.0), 0.0);   // slack: no damping force either
  EXPECT_NEAR(RopeTension(p, 40.04, 0.0), 4e7 / 40.0 * 0.04, 1e-6);  // EA/L0 * stretch
  EXPECT_NEAR(RopeTension(p, 40.04, 0.5), 4e7 / 40.0 * 0.04 + 3000.0, 1e-6);
  EXPECT_EQ(RopeTension(p, 40.001, -10.0), 0.0);  // never pushes
}

}  // namespace
}  // namespace ahc
