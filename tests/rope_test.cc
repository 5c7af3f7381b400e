// ahc.rope, the wire rope with mass: statics, the axial natural period against the analytic
// distributed-mass solution, convergence in the segment count, bad input. A plain column: the
// rope hangs from a fixed (or prescribed-heave) exit point with a 4 t payload on a free joint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/lowering_study.h"
#include "src/app/model.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/core/rope/winch.h"
#include "src/core/rope/wire_rope.h"
#include "tests/mujoco_test_util.h"
#include "tests/rope_column.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
using ahc::testing::Column;
using ahc::testing::ColumnXml;
using ahc::testing::LoadColumn;
using ahc::testing::kG;
using ahc::testing::kPayload;

double RopeMass(double length) { return 4160 * 0.025 * 0.025 * length; }

// Static: with only the length set, the top tension is the payload's and the rope's weight and
// the payload tension the payload's, within 0.5 %; and the chain stays at rest.
TEST(Rope, StaticTensionsAreTheWeightsAtAnyLength) {
  for (double length : {100.0, 1000.0, 2000.0}) {
    Column c;
    c.length = length;
    c.segments = 50;
    ModelPtr model = LoadColumn(c);
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    mj_forward(m, d);
    const int top = ahc::testing::SignalAdr(m, "cable_tension");
    const int bottom = ahc::testing::SignalAdr(m, "payload_tension");
    const double t_top = d->sensordata[top], t_bottom = d->sensordata[bottom];
    const double w_top = (kPayload + RopeMass(length)) * kG, w_bottom = kPayload * kG;
    const double z0 = d->sensordata[ahc::testing::SignalAdr(m, "payload_pos_2")];
    while (d->time < 2) mj_step(m, d);
    const double dz = d->sensordata[ahc::testing::SignalAdr(m, "payload_pos_2")] - z0;
    std::printf("%5.0f m: top %.1f N / (M + mu L) g %.1f N (%+.3f %%), payload %.1f N / Mg %.1f N "
                "(%+.3f %%), payload moved %.2e m in 2 s\n", length, t_top, w_top,
                100 * (t_top / w_top - 1), t_bottom, w_bottom, 100 * (t_bottom / w_bottom - 1), dz);
    EXPECT_NEAR(t_top, w_top, 0.005 * w_top);
    EXPECT_NEAR(t_bottom, w_bottom, 0.005 * w_bottom);
    EXPECT_LT(std::abs(dz), 1e-3);
  }
}

// The same in the deep scene with only rope.length set (the app places the payload, the plugin
// derives the length back). The deep scene is in sea water (ahc.water): at reset the top tension
// is the payload's weight in water, (M - rho V) g, plus the rope's, in air over the 17.9 m from
// the sheave exit to the surface and in water (mu (1 - rho / rho_steel) g) below; the payload
// tension (M - rho V) g; both within 0.5 %. A length out of range is refused by name.
double InWater(double mass) { return (mass - 1025 * 0.6) * kG; }
double RopeWeightInWater(double length) {
  const double air = 17.9;
  return kG * RopeMass(1.0) * (air + (length - air) * (1 - 1025.0 / 7850.0));
}

TEST(Rope, DeepSceneWithOnlyTheLengthSetStartsAtRest) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/deep.yaml";
  for (double length : {100.0, 1000.0, 2000.0}) {
    const Scenario s = LoadScenario(file, {"rope.length=" + FormatNumber(length)});
    ModelPtr model = LoadModel(s.model, ScenarioOverrides(s));
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    mj_forward(m, d);
    const double top = d->sensordata[ahc::testing::SignalAdr(m, "cable_tension")];
    const double bottom = d->sensordata[ahc::testing::SignalAdr(m, "payload_tension")];
    const double paid = d->sensordata[ahc::testing::SignalAdr(m, "paid_out")];
    const double w_top = InWater(kPayload) + RopeWeightInWater(length);
    const double w_bottom = InWater(kPayload);
    std::printf("deep scene, rope.length %5.0f: paid out %.6f m, top %.1f N (%+.4f %%), payload "
                "%.1f N (%+.4f %%)\n", length, paid, top, 100 * (top / w_top - 1), bottom,
                100 * (bottom / w_bottom - 1));
    EXPECT_NEAR(paid, length, 1e-6 * length);
    EXPECT_NEAR(top, w_top, 0.005 * w_top);
    EXPECT_NEAR(bottom, w_bottom, 0.005 * w_bottom);
  }
  {
    // Another payload, by its one key: the rope, the cylinder and the controller follow it.
    const Scenario s = LoadScenario(file, {"rope.length=1000", "payload.mass=6000"});
    ModelPtr model = LoadModel(s.model, ScenarioOverrides(s));
    DataPtr data(mj_makeData(model.get()));
    mj_forward(model.get(), data.get());
    const double top = data->sensordata[ahc::testing::SignalAdr(model.get(), "cable_tension")];
    const double w_top = InWater(6000) + RopeWeightInWater(1000);
    std::printf("deep scene, 6 t on 1000 m: top %.1f N (%+.4f %%)\n", top, 100 * (top / w_top - 1));
    EXPECT_NEAR(top, w_top, 0.005 * w_top);
  }
  const std::string e = [&] {
    try {
      const Scenario s = LoadScenario(file, {"rope.length=30000"});
      LoadModel(s.model, ScenarioOverrides(s));
    } catch (const ConfigError& err) {
      return std::string(err.what());
    }
    return std::string();
  }();
  std::printf("rope.length 30000: %s\n", e.c_str());
  EXPECT_NE(e.find("rope.length = \"30000\": out of range"), std::string::npos) << e;
}

// The sheave's static tension at depth is exact (within 0.01 %): the payload's weight in water,
// the rope's wet weight below the surface and its weight in air above it, in still water and with
// a sea configured (at rest at t = 0), at any segment count from 5 to 100 (the top half-segment,
// whose centre is a quarter segment below the sheave, straddles the surface from 20 segments of
// 2000 m down).
TEST(Rope, StaticSheaveTensionSplitsTheRopeAtTheSurface) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/deep.yaml";
  for (const char* sea : {"sea.amplitude=0", "sea.amplitude=0.2"}) {
    for (const char* segments :
         {"rope.segments=5", "rope.segments=20", "rope.segments=50", "rope.segments=100"}) {
      for (double length : {100.0, 2000.0}) {
        const Scenario s =
            LoadScenario(file, {"rope.length=" + FormatNumber(length), sea, segments});
        ModelPtr model = LoadModel(s.model, ScenarioOverrides(s));
        const mjModel* m = model.get();
        DataPtr data(mj_makeData(m));
        mj_forward(m, data.get());
        const double top = data->sensordata[ahc::testing::SignalAdr(m, "cable_tension")];
        const double air = data->site_xpos[3 * mj_name2id(m, mjOBJ_SITE, "sheave_exit") + 2];
        const double exact = InWater(kPayload) +
                             kG * RopeMass(1.0) * (air + (length - air) * (1 - 1025.0 / 7850.0));
        std::printf("%s, %s, %5.0f m: sheave %.1f N, exact %.1f N (%+.4f %%)\n", sea, segments,
                    length, top, exact, 100 * (top / exact - 1));
        EXPECT_NEAR(top, exact, 1e-4 * exact) << sea << " " << segments << " " << length;
      }
    }
  }
}

// The fundamental of a mass on a rope with distributed mass: (w L / c) tan(w L / c) = mu L / M,
// c = sqrt(EA / mu). The simulated period is within 3 % at 100, 1000 and 2000 m; the massless
// spring formula 2 pi sqrt(M L / EA) misses it at 2000 m.
// The elastic-top frequency equation against its limits: a very stiff top gives the fixed-top
// root; an almost massless rope gives the payload on the two springs in series.
TEST(Rope, ElasticTopFundamentalHasTheRightLimits) {
  const double ea = 4e7, mu = 2.6, l = 1000, m = 4000;
  const double fixed = RopeFundamental(ea, mu, l, m);
  const double stiff = RopeFundamentalElasticTop(ea, mu, l, m, 1e15);
  const double k = ea / 39.0, light = 1e-6;
  const double series = std::sqrt(1 / (1 / k + l / ea) / m);
  const double massless = RopeFundamentalElasticTop(ea, light, l, m, k);
  std::printf("stiff top %.9f vs fixed %.9f rad/s; near-massless %.9f vs series springs %.9f\n",
              stiff, fixed, massless, series);
  EXPECT_NEAR(stiff, fixed, 1e-6 * fixed);
  EXPECT_NEAR(massless, series, 1e-6 * series);
}

TEST(Rope, AxialPeriodMatchesTheDistributedMassSolution) {
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025;
  for (double length : {100.0, 1000.0, 2000.0}) {
    Column c;
    c.length = length;
    c.segments = 50;
    c.damping_ratio = 0.02;
    const double sim = ahc::testing::KickedPeriod(c, 0.05, 8, 40);
    const double analytic = 2 * kPi / RopeFundamental(ea, mu, length, kPayload);
    const double massless = 2 * kPi * std::sqrt(kPayload * length / ea);
    std::printf("%5.0f m: simulated %.4f s, analytic %.4f s (%+.2f %%), massless spring %.4f s "
                "(%+.2f %%)\n", length, sim, analytic, 100 * (sim / analytic - 1), massless,
                100 * (massless / analytic - 1));
    EXPECT_NEAR(sim, analytic, 0.03 * analytic);
    if (length == 2000.0) {
      EXPECT_GT(std::abs(massless / analytic - 1), 0.1);
    }
  }
}

// Refining the rope converges on the continuum: the kicked payload's axial period on the
// column (damping ratio 0.05; the analytic damped fundamental of the frequency equation) within
// 1.5 % at 10-200 segments on 100 m and 5-200 on 2000 m, at timesteps of 0.5, 1 and 2 ms, and
// the spread over segment counts under 1 % at each length and timestep.
TEST(Rope, RefiningTheSegmentsConvergesOnTheFundamental) {
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025, zeta = 0.05;
  const std::pair<double, std::vector<int>> cases[] = {{100.0, {10, 20, 50, 100, 200}},
                                                       {2000.0, {5, 10, 20, 40, 100, 200}}};
  for (const auto& [length, counts] : cases) {
    const double analytic =
        2 * kPi / RopeFundamental(ea, mu, length, kPayload) / std::sqrt(1 - zeta * zeta);
    for (double dt : {0.0005, 0.001, 0.002}) {
      double lo = INFINITY, hi = -INFINITY;
      std::string row;
      for (int segments : counts) {
        Column c;
        c.length = length;
        c.segments = segments;
        c.damping_ratio = zeta;
        c.timestep = dt;
        const double sim = ahc::testing::KickedPeriod(c, 0.05, 6, 12 * analytic);
        const double err = sim / analytic - 1;
        lo = std::min(lo, err);
        hi = std::max(hi, err);
        char cell[32];
        std::snprintf(cell, sizeof(cell), " %d: %+.2f %%", segments, 100 * err);
        row += cell;
        EXPECT_NEAR(sim, analytic, 0.015 * analytic) << length << " m, " << segments
                                                       << " segments, dt " << dt;
      }
      std::printf("%4.0f m, dt %.1f ms, analytic %.4f s;%s; spread %.2f %%\n", length, 1e3 * dt,
                  analytic, row.c_str(), 100 * (hi - lo));
      EXPECT_LT(hi - lo, 0.01) << length << " m, dt " << dt;
    }
  }
}

// Peak top tension of a resonant case: 1000 m, the exit point heaving 0.1 m at the fundamental.
double ResonantPeak(int segments) {
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025;
  Column c;
  c.length = 1000;
  c.segments = segments;
  c.heave_amplitude = 0.1;
  c.heave_period = 2 * kPi / RopeFundamental(ea, mu, c.length, kPayload);
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int top = ahc::testing::SignalAdr(m, "cable_tension");
  double peak = 0;
  while (d->time < 60) {
    mj_step(m, d);
    peak = std::max(peak, d->sensordata[top]);
  }
  return peak;
}

TEST(Rope, DoublingTheSegmentsChangesTheResonantPeakByAtMostTwoPercent) {
  const double a = ResonantPeak(25), b = ResonantPeak(50), c = ResonantPeak(100);
  std::printf("resonant peak top tension at 1000 m: 25 segments %.0f N, 50 %.0f N (%+.2f %%), "
              "100 %.0f N (%+.2f %%)\n", a, b, 100 * (b / a - 1), c, 100 * (c / b - 1));
  EXPECT_LE(std::abs(c / b - 1), 0.02);
  EXPECT_LE(std::abs(b / a - 1), 0.02);
}

// Paying out 30 m at 0.5 m/s from 100 m: the winch's paid-out length follows the commanded
// trapezoid (closed form) within 0.5 % of the run; the payload ends lowered by the static
// stretched length of what was paid out; the top tension never jumps by more than 1 % of static
// from one step to the next (every segment takes its share: no boundary moves).
TEST(Rope, WinchPaysOutSmoothlyAlongItsProfile) {
  Column c;
  c.length = 100;
  c.segments = 50;
  c.winch = "<config key=\"speed\" value=\"0.5\"/><config key=\"start\" value=\"1\"/>"
            "<config key=\"stop_length\" value=\"130\"/>"
            "<config key=\"acceleration\" value=\"0.2\"/>";
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int top = ahc::testing::SignalAdr(m, "cable_tension");
  const int z = ahc::testing::SignalAdr(m, "payload_pos_2");
  const int winch = mj_name2id(m, mjOBJ_PLUGIN, "winch");
  const double static_top = d->sensordata[top], z0 = d->sensordata[z];
  WinchParams wp{0.5, 1, 130, 0.2};
  const Winch profile(wp, 100);
  double worst_length = 0, worst_jump = 0, prev = static_top;
  while (d->time < 80) {
    mj_step(m, d);
    const double paid = d->plugin_state[m->plugin_stateadr[winch]];
    worst_length = std::max(worst_length, std::abs(paid - profile.ProfileLength(d->time)));
    worst_jump = std::max(worst_jump, std::abs(d->sensordata[top] - prev));
    prev = d->sensordata[top];
  }
  const double paid = d->plugin_state[m->plugin_stateadr[winch]];
  const double drop = z0 - d->sensordata[z];
  // What 30 m of rope stretches to between the payload and the 100 m above it, at rest.
  WireRopeParams p;
  p.ea = 0.58 * 110e9 * 0.025 * 0.025;
  p.mass_per_length = 4160 * 0.025 * 0.025;
  p.segments = 50;
  const Vec3 g(0, 0, -kG);
  const double expected = WireRope(p, 130, kPayload, g).StaticHangingLength(kPayload * kG) -
                          WireRope(p, 100, kPayload, g).StaticHangingLength(kPayload * kG);
  std::printf("winch: paid out %.4f m (stop 130), worst |L - profile| %.2e m (%.4f %% of 30 m); "
              "payload lowered %.4f m, static stretched %.4f m (%+.3f %%); largest tension step "
              "%.2f N (%.4f %% of static %.0f N)\n", paid, worst_length, 100 * worst_length / 30,
              drop, expected, 100 * (drop / expected - 1), worst_jump,
              100 * worst_jump / static_top,
              static_top);
  EXPECT_NEAR(paid, 130, 1e-9);
  EXPECT_LE(worst_length, 0.005 * 30);
  EXPECT_NEAR(drop, expected, 0.005 * expected);
  EXPECT_LE(worst_jump, 0.01 * static_top);
}

// The winch's acceleration a moves the whole hanging rope with the payload: over the start and
// the braking of a 0.5 m/s payout at 0.02 m/s^2 (25 s each, eleven periods of the fundamental
// at 1000 m), the mean top (sheave) tension departs from static by (M + mu L + m_a) a within 3 %,
// at 1000 and 2000 m, in air and in still water (m_a: the payload's added mass, DNV Table A-2;
// in water the payload's drag is added back, and the rope's, which grows with the line speed,
// is taken out as the half difference of the two phases, at the same speeds). The static
// tension is taken at the length paid out.
TEST(Rope, WinchAccelerationCarriesTheWholeRope) {
  const double a = 0.02, speed = 0.5, start = 5;
  const double ta = speed / a, cruise = 10;  // 25 s each way, 10 s at speed
  const double added = 0.579 * 1025 * 0.25 * kPi * std::pow(4.0, 1.5);  // the column's module
  for (double length : {1000.0, 2000.0}) {
    for (bool water : {false, true}) {
      Column c;
      c.length = length;
      c.segments = 20;
      const double stop = length + speed * ta + speed * cruise;
      c.winch = "<config key=\"speed\" value=\"0.5\"/><config key=\"start\" value=\"5\"/>"
                "<config key=\"stop_length\" value=\"" + std::to_string(stop) + "\"/>"
                "<config key=\"acceleration\" value=\"0.02\"/>";
      if (water) c.water = "<config key=\"payload\" value=\"payload\"/>";
      ModelPtr model = LoadColumn(c);
      const mjModel* m = model.get();
      DataPtr data(mj_makeData(m));
      mjData* d = data.get();
      mj_forward(m, d);
      const int top = ahc::testing::SignalAdr(m, "cable_tension");
      const int paid = ahc::testing::SignalAdr(m, "paid_out");
      const double static_top = d->sensordata[top];
      // The static top tension grows with the rope paid out, by its weight (in water) per length.
      const double weight = 4160 * 0.025 * 0.025 * kG * (water ? 1 - 1025.0 / 7850 : 1.0);
      double sum[2] = {0, 0}, length_sum[2] = {0, 0};
      long count[2] = {0, 0};
      while (d->time < start + 2 * ta + cruise + 5) {
        mj_step(m, d);
        const double t = d->time - start;
        const int phase = t > 0 && t <= ta ? 0 : t > ta + cruise && t <= 2 * ta + cruise ? 1 : -1;
        if (phase < 0) continue;
        // In water, the payload's drag (DNV-RP-H103 4.3.7, C_D 2.5 on 4 m^2) added back: the
        // payload lags the line starting and overtakes it braking, so its drag differs.
        const double vz = d->qvel[2];
        const double drag = water ? 0.5 * 1025 * 2.5 * 4 * std::abs(vz) * vz : 0.0;
        sum[phase] += d->sensordata[top] - weight * (d->sensordata[paid] - length) - drag;
        length_sum[phase] += d->sensordata[paid];
        ++count[phase];
      }
      const double accel = sum[0] / count[0], brake = sum[1] / count[1];
      const double l_mean = 0.5 * (length_sum[0] / count[0] + length_sum[1] / count[1]);
      const double expected = (kPayload + RopeMass(l_mean) + (water ? added : 0)) * a;
      const double half = 0.5 * (brake - accel);
      std::printf("%4.0f m %s: static %.1f N; starting %+.1f N, braking %+.1f N, half the "
                  "difference %.1f N; (M + mu L%s) a = %.1f N (%+.2f %%)\n", length,
                  water ? "in water" : "in air  ", static_top, accel - static_top,
                  brake - static_top, half, water ? " + m_a" : "", expected,
                  100 * (half / expected - 1));
      EXPECT_NEAR(half, expected, 0.03 * expected);
      if (!water) {
        EXPECT_NEAR(static_top - accel, expected, 0.03 * expected);
        EXPECT_NEAR(brake - static_top, expected, 0.03 * expected);
      }
    }
  }
}

// An independent reference for a winch stop: the hanging rope as a 1-D axial chain of its own
// (200 material elements, the payload at the bottom, the top half element at the sheave, the
// same strain-rate damping: tau = 2 zeta / omega_1 of the continuum's fundamental), its top
// driven down by the paid-out length of a trapezoid (a to `speed`, cruise, a to rest), stepped
// by Newmark's average acceleration at 0.1 ms. Returns the sheave tension's departure from
// static [N] at the sample times.
// The paid-out length u, its rate v and acceleration a0 at t of a trapezoid from `start`: a to
// `speed`, `cruise` s at speed, a to rest.
void Trapezoid(double t, double speed, double a, double start, double cruise, double* u,
               double* v, double* a0) {
  const double s = t - start, ta = speed / a, da = 0.5 * a * ta * ta;
  if (s <= 0) {
    *u = *v = *a0 = 0;
  } else if (s < ta) {
    *u = 0.5 * a * s * s, *v = a * s, *a0 = a;
  } else if (s < ta + cruise) {
    *u = da + speed * (s - ta), *v = speed, *a0 = 0;
  } else {
    const double b = std::min(s - ta - cruise, ta);
    *u = da + speed * cruise + speed * b - 0.5 * a * b * b;
    *v = speed - a * b;
    *a0 = s - ta - cruise < ta ? -a : 0;
  }
}

// The fundamental of payload M on the rope: (w L / c) tan(w L / c) = mu L / M, by bisection.
double Fundamental(double ea, double mu, double length, double payload) {
  const double r = mu * length / payload;
  double lo = 1e-9, hi = 0.5 * kPi - 1e-12;
  for (int i = 0; i < 200; ++i) {
    const double b = 0.5 * (lo + hi);
    (b * std::tan(b) < r ? lo : hi) = b;
  }
  return lo * std::sqrt(ea / mu) / length;
}

std::vector<double> ReferenceStop(double length, double payload, double speed, double a,
                                  double start, double cruise, double zeta,
                                  const std::vector<double>& times) {
  const int n = 200;
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025;
  const double l = length / n, k = ea / l, m = mu * l;
  const double tau = 2 * zeta / Fundamental(ea, mu, length, payload), c = tau * k;
  std::vector<double> mass(n, m), u(n, 0), v(n, 0), acc(n, 0);
  mass[n - 1] = payload + 0.5 * m;
  // K u for the chain (node j joins j - 1 above by element j; node -1 is the top, held at 0).
  auto kx = [&](const std::vector<double>& x, int j) {
    const double up = j > 0 ? x[j - 1] : 0.0, below = j < n - 1 ? x[j + 1] : x[j];
    return k * (2 * x[j] - up - below);
  };
  const double dt = 1e-4, s_m = 4 / (dt * dt), s_c = 2 / dt;
  // The effective matrix s_m M + s_c C + K, tridiagonal: factor once (Thomas).
  std::vector<double> diag(n), cp(n), rhs(n), dp(n);
  const double off = -(s_c * c + k);
  for (int j = 0; j < n; ++j) diag[j] = s_m * mass[j] + (s_c * c + k) * (j < n - 1 ? 2 : 1);
  cp[0] = off / diag[0];
  for (int j = 1; j < n; ++j) cp[j] = off / (diag[j] - off * cp[j - 1]);
  std::vector<double> out;
  size_t next = 0;
  double t = 0;
  while (next < times.size()) {
    double u0, v0, a0;
    Trapezoid(t + dt, speed, a, start, cruise, &u0, &v0, &a0);
    for (int j = 0; j < n; ++j) {
      rhs[j] = mass[j] * (s_m * u[j] + 4 / dt * v[j] + acc[j]) +
               tau * (s_c * kx(u, j) + kx(v, j));
      if (j == 0) rhs[j] += k * u0 + c * v0;  // the driven top
    }
    dp[0] = rhs[0] / diag[0];
    for (int j = 1; j < n; ++j) dp[j] = (rhs[j] - off * dp[j - 1]) / (diag[j] - off * cp[j - 1]);
    std::vector<double> un(n);
    un[n - 1] = dp[n - 1];
    for (int j = n - 2; j >= 0; --j) un[j] = dp[j] - cp[j] * un[j + 1];
    for (int j = 0; j < n; ++j) {
      const double an = s_m * (un[j] - u[j]) - 4 / dt * v[j] - acc[j];
      v[j] += 0.5 * dt * (acc[j] + an);
      acc[j] = an;
      u[j] = un[j];
    }
    t += dt;
    while (next < times.size() && times[next] <= t + 0.5 * dt) {
      // The top element's tension, less the top half element's inertia.
      out.push_back(k * (u[0] - u0) + c * (v[0] - v0) - 0.5 * m * a0);
      ++next;
    }
  }
  return out;
}

// An emergency stop from 1 m/s at 10 m/s^2 (after a start at the same rate and 15 s at speed):
// the peak of the sheave tension above static from the stop on equals the independent
// reference's within 5 %, at 1000 and 2000 m, with 20 and 50 segments, in air.
TEST(Rope, EmergencyStopPeakMatchesAnIndependentChain) {
  const double speed = 1, a = 10, start = 1, cruise = 15;
  for (double length : {1000.0, 2000.0}) {
    for (int segments : {20, 50}) {
      Column c;
      c.length = length;
      c.segments = segments;
      const double stop = length + speed * speed / a + speed * cruise;
      c.winch = "<config key=\"speed\" value=\"1\"/><config key=\"start\" value=\"1\"/>"
                "<config key=\"stop_length\" value=\"" + std::to_string(stop) + "\"/>"
                "<config key=\"acceleration\" value=\"10\"/>";
      ModelPtr model = LoadColumn(c);
      const mjModel* m = model.get();
      DataPtr data(mj_makeData(m));
      mjData* d = data.get();
      mj_forward(m, d);
      const int top = ahc::testing::SignalAdr(m, "cable_tension");
      const int paid = ahc::testing::SignalAdr(m, "paid_out");
      const double static_top = d->sensordata[top];
      const double weight = 4160 * 0.025 * 0.025 * kG;
      std::vector<double> times, rise;
      const double t_stop = start + speed / a + cruise;
      while (d->time < t_stop + 8) {
        mj_step(m, d);
        times.push_back(d->time);
        rise.push_back(d->sensordata[top] - static_top - weight * (d->sensordata[paid] - length));
      }
      const std::vector<double> ref =
          ReferenceStop(length + speed * cruise, kPayload, speed, a, start, cruise, 0.05, times);
      double peak = -1e300, ref_peak = -1e300, start_low = 1e300, ref_low = 1e300;
      for (size_t i = 0; i < times.size(); ++i) {
        if (times[i] >= t_stop) {
          peak = std::max(peak, rise[i]);
          ref_peak = std::max(ref_peak, ref[i]);
        } else {
          start_low = std::min(start_low, rise[i]);
          ref_low = std::min(ref_low, ref[i]);
        }
      }
      std::printf("%4.0f m, %d segments: stop peak %+.2f kN above static, reference %+.2f kN "
                  "(%+.2f %%); start low %+.2f kN, reference %+.2f kN\n", length, segments,
                  1e-3 * peak, 1e-3 * ref_peak, 100 * (peak / ref_peak - 1), 1e-3 * start_low,
                  1e-3 * ref_low);
      EXPECT_NEAR(peak, ref_peak, 0.05 * ref_peak);
    }
  }
}

// The compensator at depth, in water: the shipped deep scenario (rope with mass, the payload's
// buoyancy, added mass and drag; regular 0.2 m / 8 s sea, off the rope's resonance): the default
// controller reduces the payload heave by at least 95 %, with no end-stop hit, at 200, 1000 and
// 2000 m.
TEST(Rope, CompensatesAtDepth) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/deep.yaml";
  for (const char* length : {"200", "1000", "2000"}) {
    const std::vector<std::string> sets = {"duration=120", "settle=40",
                                           std::string("rope.length=") + length};
    const Scenario on = LoadScenario(file, sets);
    std::vector<std::string> off_sets = sets;
    off_sets.push_back("controller.kind=off");
    const Scenario off = LoadScenario(file, off_sets);
    const fs::path dir = fs::temp_directory_path() / ("ahc_rope_depth_" + std::to_string(getpid()));
    const auto a = RunScenario(on, (dir / "on").string(), RunOptions::DataOnly()).metrics;
    const auto b = RunScenario(off, (dir / "off").string(), RunOptions::DataOnly()).metrics;
    std::printf("%s m: reduction %.4f (uncompensated %.4f), payload rms %.2f mm (%.1f mm), hits "
                "%d, top tension %.1f..%.1f kN (%.1f..%.1f), MBL use %.3f, paid out %.3f m\n",
                length, a["heave_reduction"].get<double>(), b["heave_reduction"].get<double>(),
                1e3 * a["payload_heave_rms"].get<double>(),
                1e3 * b["payload_heave_rms"].get<double>(),
                a["endstop_hits"].get<int>(), 1e-3 * a["cable_tension_min"].get<double>(),
                1e-3 * a["cable_tension_max"].get<double>(),
                1e-3 * b["cable_tension_min"].get<double>(),
                1e-3 * b["cable_tension_max"].get<double>(), a["mbl_utilisation"].get<double>(),
                a["rope_length_final"].get<double>());
    EXPECT_GE(a["heave_reduction"].get<double>(), 0.95);
    EXPECT_EQ(a["endstop_hits"], 0);
    EXPECT_NEAR(a["rope_length_final"].get<double>(), std::stod(length), 1e-6);
    fs::remove_all(dir);
  }
}

// `ahc study lowering`, short: 100 -> 400 m at 2 m/s. The CSV has the columns the study
// promises; in every bin the kicked payload's period is within 3 % of the analytic one with the
// in-air part's stiffness at the top, and compensation lowers the payload heave.
TEST(Rope, LoweringStudyWritesItsTable) {
  LoweringOptions o;
  o.start_length = 100;
  o.end_length = 400;
  o.speed = 2;
  o.bin = 100;
  const fs::path dir = fs::temp_directory_path() / ("ahc_lowering_" + std::to_string(getpid()));
  const nlohmann::json j = LoweringStudy(dir.string(), o, false);
  std::ifstream in(dir / "lowering.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("rope_length,natural_period_sim,natural_period_analytic,tension_max_on,"
                         "tension_min_on,tension_max_off,tension_min_off,payload_heave_rms_on,"
                         "payload_heave_rms_off", 0), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 10u) << line;
    std::printf("%5.0f m: period sim %.4f s, analytic %.4f s (%+.2f %%), fixed top %.4f s; heave "
                "rms on %.1f mm, off %.1f mm; top tension on %.1f..%.1f kN, off %.1f..%.1f kN\n",
                v[0], v[1], v[2], 100 * (v[1] / v[2] - 1), v[9], 1e3 * v[7], 1e3 * v[8],
                1e-3 * v[4], 1e-3 * v[3], 1e-3 * v[6], 1e-3 * v[5]);
    EXPECT_NEAR(v[1], v[2], 0.03 * v[2]);
    EXPECT_LT(v[7], v[8]);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_GT(j["mbl"].get<double>(), 4e5);
  fs::remove_all(dir);
}

// The deep scene paying out (rope nodes, winch, controller, MRU-free): mj_resetData then a rerun
// is bit-identical, and two mjData on one mjModel stepped in parallel match the sequential run.
TEST(Rope, ResetAndParallelRunsAreBitIdenticalWhilePayingOut) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/deep.yaml";
  const Scenario s =
      LoadScenario(file, {"winch.speed=1", "winch.start=0.5", "winch.stop_length=1002"});
  ModelPtr model = LoadModel(s.model, ScenarioOverrides(s));
  const mjModel* m = model.get();
  bool identical = false;
  std::vector<double> last;
  const std::vector<double> first = ahc::testing::ResetAndParallel(m, 3000, &identical, &last);
  EXPECT_TRUE(identical);
  const double paid = last[ahc::testing::SignalAdr(m, "paid_out")];
  std::printf("3 s paying out (to %.4f m): reset rerun and 2 parallel runs bit-identical over %zu "
              "values\n", paid, first.size());
  EXPECT_GT(paid, 1000.5);
}

std::string ColumnError(const Column& c, const std::string& xml_override = "") {
  return ahc::testing::XmlLoadError(xml_override.empty() ? ColumnXml(c) : xml_override);
}

TEST(Rope, BadInputIsRefusedByName) {
  std::string zero = ColumnXml(Column{});
  const std::string twenty = "key=\"segments\" value=\"20\"";
  zero.replace(zero.find(twenty), twenty.size(), "key=\"segments\" value=\"0\"");
  const std::string e0 = ColumnError(Column{}, zero);
  std::printf("segments 0: %s\n", e0.c_str());
  EXPECT_NE(e0.find("segments"), std::string::npos) << e0;
  Column weak;
  // (no 25 mm wire rope breaks at 30 kN: its plausibility bound raised to reach the statics)
  weak.extra = "<config key=\"mbl\" value=\"30000\"/><config key=\"max_ratio\" value=\"100\"/>";
  const std::string e1 = ColumnError(weak);
  std::printf("MBL 30 kN: %s\n", e1.c_str());
  EXPECT_NE(e1.find("MBL"), std::string::npos) << e1;
  std::string side = ColumnXml(Column{});
  const std::string at = "<body name=\"payload\" pos=\"0 0 ";
  side.replace(side.find(at), at.size(), "<body name=\"payload\" pos=\"5 0 ");
  const std::string e2 = ColumnError(Column{}, side);
  std::printf("hook off the vertical: %s\n", e2.c_str());
  EXPECT_NE(e2.find("must hang below the exit point"), std::string::npos) << e2;
}

}  // namespace
}  // namespace ahc::app
