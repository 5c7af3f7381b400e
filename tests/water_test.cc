// Airy wave kinematics (src/core/sea/water.h) against the velocity potential they come from,
// differentiated numerically: u = d(phi)/dx, w = d(phi)/dz, the linear free-surface condition
// phi_tt + g phi_z = 0 at z = 0, eta = -phi_t / g, and the dispersion relation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "src/core/rope/fatigue.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sea/water.h"

namespace ahc {
namespace {

constexpr double kG = 9.81, kPi = std::numbers::pi;

// phi of one component, written out independently of AiryKinematics.
double Phi(const WaveComponent& c, double k, double h, double x, double z, double t) {
  const double theta = c.omega * t - k * x + c.phase;
  return -(kG * c.amplitude / c.omega) * std::cosh(k * (z + h)) / std::cosh(k * h) *
         std::sin(theta);
}

TEST(Water, AiryKinematicsFollowFromThePotential) {
  const double h = 60;
  const WaveComponent c{2 * kPi / 8.0, 1.0, 0.3, 0, 0};  // 8 s, 1 m amplitude
  const double k = WaveNumber(c.omega, h, kG);
  std::printf("8 s wave in 60 m: k = %.6f 1/m (deep water %.6f), dispersion residual %.2e\n", k,
              c.omega * c.omega / kG, kG * k * std::tanh(k * h) / (c.omega * c.omega) - 1);
  EXPECT_NEAR(kG * k * std::tanh(k * h), c.omega * c.omega, 1e-12);
  const std::vector<WaveComponent> one = {c};
  const double e = 1e-4;
  double worst = 0;
  for (double z : {0.0, -5.0, -20.0, -59.0}) {
    for (double t : {0.0, 1.3, 4.1}) {
      const double x = 3.0;
      const WaterKinematics w = AiryKinematics(one, h, kG, x, z, t);
      const double u = (Phi(c, k, h, x + e, z, t) - Phi(c, k, h, x - e, z, t)) / (2 * e);
      const double v = (Phi(c, k, h, x, z + e, t) - Phi(c, k, h, x, z - e, t)) / (2 * e);
      const double ut = (AiryKinematics(one, h, kG, x, z, t + e).u -
                         AiryKinematics(one, h, kG, x, z, t - e).u) / (2 * e);
      const double eta = -(Phi(c, k, h, x, 0, t + e) - Phi(c, k, h, x, 0, t - e)) / (2 * e) / kG;
      worst = std::max({worst, std::abs(w.u - u), std::abs(w.w - v), std::abs(w.u_dot - ut)});
      if (z == 0.0) worst = std::max(worst, std::abs(w.eta - eta));
    }
  }
  std::printf("largest difference from the potential's derivatives: %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
  // The velocity amplitude at depth: omega a cosh(k (z + h)) / sinh(k h), within 1 %.
  for (double z : {-10.0, -30.0}) {
    double peak = 0;
    for (double t = 0; t < 8; t += 0.001) {
      peak = std::max(peak, std::abs(AiryKinematics(one, h, kG, 0, z, t).u));
    }
    const double expected = c.omega * c.amplitude * std::cosh(k * (z + h)) / std::sinh(k * h);
    std::printf("z = %5.1f m: peak u %.6f m/s, omega a cosh(k(z+h))/sinh(kh) %.6f (%+.4f %%)\n", z,
                peak, expected, 100 * (peak / expected - 1));
    EXPECT_NEAR(peak, expected, 0.01 * expected);
  }
}

// The free-surface condition phi_tt + g phi_z = 0 at z = 0 holds only with the dispersion
// relation; deep water (h = 0 here) is the limit k = omega^2 / g, exp(k z).
TEST(Water, FreeSurfaceConditionAndDeepWaterLimit) {
  const double h = 25;
  const WaveComponent c{2 * kPi / 6.0, 0.5, 0, 0, 0};
  const double k = WaveNumber(c.omega, h, kG), e = 1e-3;
  const double tt = (Phi(c, k, h, 0, 0, 1 + e) - 2 * Phi(c, k, h, 0, 0, 1) +
                     Phi(c, k, h, 0, 0, 1 - e)) / (e * e);
  const double zz = (Phi(c, k, h, 0, e, 1) - Phi(c, k, h, 0, -e, 1)) / (2 * e);
  std::printf("phi_tt + g phi_z at the surface: %.2e (phi_tt %.3f)\n", tt + kG * zz, tt);
  EXPECT_NEAR(tt + kG * zz, 0, 1e-4 * std::abs(tt));
  const std::vector<WaveComponent> one = {c};
  const WaterKinematics deep = AiryKinematics(one, 0, kG, 0, -10, 0);
  const WaterKinematics far = AiryKinematics(one, 5000, kG, 0, -10, 0);
  const double k_deep = c.omega * c.omega / kG;
  EXPECT_NEAR(deep.u, c.omega * c.amplitude * std::exp(-10 * k_deep), 1e-12);
  EXPECT_NEAR(far.u, deep.u, 1e-9);
}


// A 400-component JONSWAP sea (gamma 3.3, band 0.5-5 x the peak, RAO peak 1.5 at 8 s, 10 s ramp).
SeaStateParams Jonswap(double hs, double tp, uint64_t seed) {
  SeaStateParams p;
  p.kind = SeaStateParams::Kind::kIrregular;
  p.hs = hs;
  p.tp = tp;
  p.gamma = 3.3;
  p.sigma_a = 0.07;
  p.sigma_b = 0.09;
  p.seed = seed;
  p.components = 400;
  p.band_low = 0.5;
  p.band_high = 5;
  p.rao_peak_period = 8;
  p.rao_peak = 1.5;
  p.ramp = 10;
  return p;
}

// The fast wave field (sorted components, decayed ones skipped, phases prepared at a nearby
// point, the ramp, the waves' world directions) against the plain sum over every component: on a
// 400-component JONSWAP sea and on a wind sea with a swell 70 deg off it, travelling toward 0,
// 135 and 250 deg and referred to a point off the origin, each system's plain sum is taken at its
// distance along its own travel and its u turned to the world's x and y. After the ramp the two
// agree to within 1e-3 of the surface velocity scale at every depth, the elevation to 1e-9 m; at
// t = 0 the water is at rest.
TEST(Water, WaveFieldMatchesThePlainSumAfterTheRamp) {
  SeaStateParams mixed = Jonswap(2, 6, 3);
  mixed.swell_hs = 1.5;
  mixed.swell_tp = 13;
  mixed.swell_gamma = 5;
  mixed.swell_direction_offset = 70 * kPi / 180;
  const double px = 2.5, py = -4;  // where the field is evaluated
  for (const SeaStateParams& p : {Jonswap(3, 8, 7), mixed}) {
    const SeaState sea(p);
    const std::vector<WaveComponent> comps = sea.SurfaceComponents();
    std::vector<WaveComponent> systems[2];  // by direction offset
    for (const WaveComponent& c : comps) systems[c.direction_offset == 0 ? 0 : 1].push_back(c);
    for (double deg : {0.0, 135.0, 250.0}) {
      const WaveFrame frame{deg * kPi / 180, 7, 3};
      for (double depth : {0.0, 80.0}) {
        const WaveField field(comps, depth, kG, p.ramp, frame);
        const WaterKinematics rest = field.At(0, 0, -1, 0);
        EXPECT_EQ(rest.eta, 0);
        EXPECT_EQ(rest.w, 0);
        double scale = 0, worst = 0, worst_eta = 0;
        for (double t = 20; t < 80; t += 0.37) {
          for (double z : {0.0, -0.5, -3.0, -10.0, -40.0, -79.0}) {
            WaterKinematics b;  // the plain sums, system by system
            for (const std::vector<WaveComponent>& sys : systems) {
              if (sys.empty()) continue;
              const double beta = frame.direction + sys.front().direction_offset;
              const double along =
                  (px - frame.x) * std::cos(beta) + (py - frame.y) * std::sin(beta);
              const WaterKinematics k = AiryKinematics(sys, depth, kG, along, z, t);
              b.eta += k.eta;
              b.u += k.u * std::cos(beta);
              b.v += k.u * std::sin(beta);
              b.w += k.w;
            }
            scale = std::max(scale, std::abs(b.w));
            // At the place the phases were prepared, 3 cm and 4 m from it (series and exact
            // shifts).
            for (const auto& [x0, y0] : {std::pair{px, py}, {px - 0.03, py}, {px - 4, py + 1}}) {
              WaveField::Phases phases;
              const WaterKinematics a = field.At(field.Prepare(x0, y0, t, &phases), px, py, z);
              worst = std::max(
                  {worst, std::abs(a.u - b.u), std::abs(a.v - b.v), std::abs(a.w - b.w)});
              worst_eta = std::max(worst_eta, std::abs(a.eta - b.eta));
            }
          }
        }
        std::printf("%s, toward %g deg, depth %g m: largest velocity difference %.2e m/s of "
                    "%.3f m/s, elevation %.1e m\n",
                    p.swell_hs > 0 ? "wind sea + swell" : "JONSWAP", deg, depth, worst, scale,
                    worst_eta);
        EXPECT_LT(worst, 1e-3 * scale);
        EXPECT_LT(worst_eta, 1e-9);
      }
    }
  }
}

// A regular sea's surface is the wave the vessel rides (a heave RAO of 1): the elevation at the
// vessel equals the heave, ramp included.
TEST(Water, RegularSurfaceIsTheHeave) {
  SeaStateParams p;
  p.kind = SeaStateParams::Kind::kRegular;
  p.amplitude = 0.2;
  p.period = 8;
  p.ramp = 10;
  const SeaState sea(p);
  const WaveField field(sea.SurfaceComponents(), 0, kG, p.ramp);
  double worst = 0;
  for (double t = 0; t < 40; t += 0.013) {
    worst = std::max(worst, std::abs(field.Elevation(0, 0, t) - sea.Heave(t).z));
  }
  std::printf("regular sea: largest |eta(0, t) - heave(t)| %.2e m\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// ASTM E1049-85 on signals whose count is known: a cosine of N periods is N cycles of range 2A;
// 0, 10, 2, 8, 0 is one cycle of 6 and one of 10 (two halves).
TEST(Fatigue, RainflowCountsKnownSignals) {
  RainflowCounter cosine({3.0}, true);
  const int n = 7, per = 50;
  for (int k = 0; k <= n * per; ++k) cosine.Add(1.5 * std::cos(2 * kPi * k / per));
  cosine.Finish();
  double cycles = 0;
  for (const auto& [range, count] : cosine.cycles()) {
    EXPECT_NEAR(range, 3.0, 1e-12);
    cycles += count;
  }
  EXPECT_DOUBLE_EQ(cycles, n);
  EXPECT_NEAR(cosine.DamageSum(0), n * 27.0, 1e-9);
  RainflowCounter nested({1.0, 3.0}, true);
  for (double x : {0.0, 10.0, 2.0, 8.0, 0.0}) nested.Add(x);
  nested.Finish();
  ASSERT_EQ(nested.cycles().size(), 3u);
  EXPECT_EQ(nested.cycles()[0], std::make_pair(6.0, 1.0));
  EXPECT_EQ(nested.cycles()[1], std::make_pair(10.0, 0.5));
  EXPECT_EQ(nested.cycles()[2], std::make_pair(10.0, 0.5));
  EXPECT_DOUBLE_EQ(nested.DamageSum(1), 216.0 + 1000.0);
  // The damage-equivalent range of N equal cycles over N is the range.
  EXPECT_NEAR(cosine.Equivalent(0, n), 3.0, 1e-12);
}

// Slack below 0.1 of static; each re-tensioning is a snap with its peak.
TEST(Fatigue, SlackAndSnapEvents) {
  SnapCounter c;
  const double st = 1000;
  // Taut, slack, snap to 2500, back to static, slack again, snap to 1800 at the end.
  const std::vector<double> tension = {1000, 900, 50, 0, 0, 400, 2500, 1500, 900, 1000, 80, 0,
                                       1200, 1800};
  for (double t : tension) c.Add(t, st);
  c.Finish();
  EXPECT_EQ(c.slack_events(), 2);
  ASSERT_EQ(c.snap_peaks().size(), 2u);
  EXPECT_EQ(c.snap_peaks()[0], 2500);
  EXPECT_EQ(c.snap_peaks()[1], 1800);
}

// The default 4 t subsea module (src/core/sea/hydrodynamics.cc's defaults).
PayloadHydroParams Module() {
  PayloadHydroParams p;
  p.volume = 0.6;
  p.height = 1.2;
  p.area = 4;
  p.added_mass_coefficient = 0.579;
  p.drag_coefficient = 2.5;
  p.slam_coefficient = 5;
  return p;
}

// The payload's loads across the surface: buoyancy rises continuously and monotonically from 0
// to rho g V; added mass with it; the added-mass force gives (m + m_a) zdd = F_other + F_water.
TEST(Hydro, CrossingAndAddedMass) {
  const PayloadHydroParams p = Module();
  const WaveField still;
  WaveField::Phases phases;
  still.Prepare(0, 0, 0, &phases);
  const double rho = 1025, full = rho * kG * p.volume;
  double prev = -1, biggest_step = 0;
  for (double z = 1.0; z >= -1.0; z -= 0.001) {
    const PayloadLoads l =
        PayloadHydrodynamics(p, rho, kG, still, phases, Vec3(0, 0, z), Vec3::Zero());
    EXPECT_GE(l.buoyancy, prev);
    if (prev >= 0) biggest_step = std::max(biggest_step, l.buoyancy - prev);
    prev = l.buoyancy;
    EXPECT_NEAR(l.added_mass, l.submerged * p.FullAddedMass(rho), 1e-9);
  }
  EXPECT_NEAR(prev, full, 1e-9 * full);
  // Continuous: no step larger than the share of 1 mm of the height.
  EXPECT_LE(biggest_step, full * 0.001 / p.height * 1.0001);
  // Table A-2 square plate: C_A rho (pi / 4) a^3 for a = 2 m.
  EXPECT_NEAR(p.FullAddedMass(rho), 0.579 * rho * kPi / 4 * 8, 1e-9);
  PayloadLoads sub;
  sub.added_mass = 3000;
  sub.buoyancy = 6000;
  const double m = 4000;
  const Vec3 other(0, 0, -m * kG + 20000);
  const Vec3 f = AddedMassForce(m, sub, other);
  // MuJoCo integrates m zdd = other + f: the body then moves as m + m_a under other + F.
  EXPECT_NEAR((other.z() + f.z()) / m, (other.z() + 6000) / (m + 3000), 1e-12);
}

// The RP-H103 hand calculation in still water with the crane tip held: F_hyd is the drag and
// slamming of the lowering speed alone.
TEST(Hydro, DnvSplashZoneLimit) {
  SplashInputs in;
  in.mass = 4000;
  in.rho = 1025;
  in.g = kG;
  in.payload = Module();
  in.zeta_a = 0;
  in.tz = 7;
  in.lowering_speed = 0.5;
  const SplashEstimate e = DnvSplashZone(in);
  const double expected = 0.5 * 1025 * (2.5 + 5) * 4 * 0.25;
  EXPECT_NEAR(e.hydro, expected, 1e-9 * expected);
  EXPECT_NEAR(e.tension_max, 4000 * kG + expected, 1e-6);
  EXPECT_NEAR(e.tension_min, (4000 - 1025 * 0.6) * kG - expected, 1e-6);
  EXPECT_FALSE(e.slack);
  EXPECT_NEAR(JonswapTzOverTp(3.3), 0.7776, 5e-4);
}

// The heave's rotating phasors against direct evaluation: 3 h at 1 ms of a 400-component
// JONSWAP sea (Hs 8 m, the largest heave we run), stepped as a run steps it (the time from the
// step index); the largest differences of z, z' and z'' are printed, z within 1e-9 m. The value
// at a step does not depend on the path to it; a jump back (a reset) and a time off the grid are
// evaluated directly.
TEST(SeaState, HeavePhasorsStayWithinANanometreOverThreeHours) {
  const SeaStateParams p = Jonswap(8, 11, 3);
  const SeaState sea(p);
  const double dt = 0.001;
  HeaveStepper stepper(&sea, dt);
  double ez = 0, ezd = 0, ezdd = 0, peak = 0;
  const long steps = 3 * 3600 * 1000;
  for (long k = 0; k <= steps; ++k) {
    const HeaveSample a = stepper.At(k * dt);
    if (k % 997 != 0 && k % 1000 != 999) continue;  // spread over the resync cycle
    const HeaveSample b = sea.Heave(k * dt);
    ez = std::max(ez, std::abs(a.z - b.z));
    ezd = std::max(ezd, std::abs(a.zd - b.zd));
    ezdd = std::max(ezdd, std::abs(a.zdd - b.zdd));
    peak = std::max(peak, std::abs(b.z));
  }
  std::printf("3 h at 1 ms, 400 components (peak heave %.2f m): largest |dz| %.2e m, |dz'| %.2e "
              "m/s, |dz''| %.2e m/s^2\n", peak, ez, ezd, ezdd);
  EXPECT_LT(ez, 1e-9);
  EXPECT_LT(ezd, 1e-9);
  EXPECT_LT(ezdd, 1e-8);
  // A function of the step alone: a fresh stepper asked mid-cycle matches a straight run.
  HeaveStepper straight(&sea, dt), fresh(&sea, dt);
  HeaveSample last;
  for (long k = 0; k <= 2537; ++k) last = straight.At(k * dt);
  const HeaveSample jumped = fresh.At(2537 * dt);
  EXPECT_EQ(jumped.z, last.z);
  EXPECT_EQ(jumped.zd, last.zd);
  EXPECT_EQ(jumped.zdd, last.zdd);
  // A reset (back to t = 0) and a time off the grid.
  EXPECT_EQ(stepper.At(0).z, sea.Heave(0).z);
  EXPECT_EQ(stepper.At(12.3456789).z, sea.Heave(12.3456789).z);
  EXPECT_NEAR(stepper.At(12.346).z, sea.Heave(12.346).z, 1e-12);
}

}  // namespace
}  // namespace ahc
