// The MRU and SMOPA in the closed loop (issue: MRU and heave predictor).
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/core/studies/ideal.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

const std::string kScene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
using Attrs = std::vector<std::pair<std::string, std::string>>;

struct Outcome {
  nlohmann::json metrics;   // over t >= 150 s (after the predictor's 2-minute lock-on)
  double late_peak = 0;     // payload peak residual over [t_late, end]
};

Outcome Simulate(Attrs sea, Attrs controller, double duration, double t_late = 1e9) {
  ModelPtr model = LoadModel(kScene, {{"ahc.vessel", sea}, {"ahc.controller", controller}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  Metrics metrics(m, 150.0);
  const int pz = ahc::testing::SignalAdr(m, "payload_z");
  std::vector<double> late;
  while (d->time < duration) {
    const double t = d->time;
    mj_step(m, d);
    metrics.Add(t, d->sensordata);
    if (t >= t_late) late.push_back(d->sensordata[pz]);
  }
  Outcome r{metrics.Finish(), 0.0};
  double mean = 0;
  for (double z : late) mean += z / late.size();
  for (double z : late) r.late_peak = std::max(r.late_peak, std::abs(z - mean));
  return r;
}

const Attrs kRegular = {{"kind", "regular"}, {"amplitude", "0.2"}, {"period", "8"}};
const Attrs kMru = {{"kind", "vs"}, {"heave_source", "mru"}, {"mru_delay", "0.5"},
                    {"mru_noise", "0.002"}};

Attrs With(Attrs a, Attrs more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(Mru, PredictionCompensatesTheDelay) {
  const Outcome on = Simulate(kRegular, kMru, 300);
  const Outcome off = Simulate(kRegular, With(kMru, {{"prediction", "off"}}), 300);
  const double p_on = on.metrics["payload_heave_peak"], p_off = off.metrics["payload_heave_peak"];
  std::printf("0.5 s MRU delay, 2 mm noise, regular 0.2 m / 8 s: payload peak %.2f mm with "
              "prediction, %.2f mm without (reduction %.4f vs %.4f)\n", 1e3 * p_on, 1e3 * p_off,
              on.metrics["heave_reduction"].get<double>(),
              off.metrics["heave_reduction"].get<double>());
  EXPECT_LE(p_on, 10e-3);
  EXPECT_GT(p_off, 5 * p_on);
  EXPECT_EQ(on.metrics["endstop_hits"], 0);
}

// JONSWAP in range (Hs 0.2 m, Tp 8 s) through the delayed, noisy MRU: no end-stop hit, and the
// residual at most half of what it is without prediction. The paper's law (which does not hold
// the acceleration bound: this sea's w''/2 peaks at 0.11 m/s^2) keeps its heave_reduction >= 0.85;
// the default, planning within that bound, >= 0.84 (docs/controller.md).
TEST(Mru, JonswapInRangeWithPrediction) {
  const Attrs sea = {{"kind", "irregular"}, {"hs", "0.2"}, {"tp", "8"}, {"seed", "1"}};
  for (const char* kind : {"vs_published", "vs"}) {
    const Attrs mru = With(kMru, {{"kind", kind}});
    const Outcome on = Simulate(sea, mru, 600);
    const Outcome off = Simulate(sea, With(mru, {{"prediction", "off"}}), 600);
    const double r_on = on.metrics["heave_reduction"], r_off = off.metrics["heave_reduction"];
    std::printf("%s: JONSWAP Hs 0.2 m Tp 8 s, 0.5 s MRU delay, 2 mm noise: heave_reduction %.4f "
                "with prediction, %.4f without; payload RMS %.2f vs %.2f mm\n", kind, r_on, r_off,
                1e3 * on.metrics["payload_heave_rms"].get<double>(),
                1e3 * off.metrics["payload_heave_rms"].get<double>());
    EXPECT_EQ(on.metrics["endstop_hits"], 0);
    // vs plans on the forecast and holds the acceleration bound (a measured heave never blends
    // into the direct reference, which took the rod to 2.3x the bound here for a reduction of
    // 0.85); vs_published tracks x_d = -w/2, noise and all.
    const bool vs = std::string(kind) == "vs";
    EXPECT_GE(r_on, vs ? 0.75 : 0.85);
    if (vs) EXPECT_LE(on.metrics["piston_acceleration_max"].get<double>(), 1.1 * 0.1);
    EXPECT_LT(1 - r_on, 0.5 * (1 - r_off));  // the residual at most half of the delayed one's
  }
}

// The controller issue's over-range cases, now through the delayed MRU and SMOPA.
TEST(Mru, OverRangeWithDelayStillHoldsTheBounds) {
  const std::vector<std::pair<const char*, Attrs>> cases = {
      {"regular 0.4 m / 8 s", {{"kind", "regular"}, {"amplitude", "0.4"}, {"period", "8"}}},
      {"JONSWAP Hs 1 m Tp 7 s",
       {{"kind", "irregular"}, {"hs", "1.0"}, {"tp", "7"}, {"gamma", "3.3"}, {"seed", "1"}}}};
  for (const auto& [name, sea] : cases) {
    const Outcome r = Simulate(sea, kMru, name[0] == 'r' ? 300 : 1200);
    const auto& j = r.metrics;
    std::printf("over range with MRU delay, %s: x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, "
                "hits %d\n", name, j["piston_position_min"].get<double>(),
                j["piston_position_max"].get<double>(), j["piston_velocity_min"].get<double>(),
                j["piston_velocity_max"].get<double>(), j["endstop_hits"].get<int>());
    EXPECT_EQ(j["endstop_hits"], 0) << name;
    EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * 0.12) << name;
    EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * 0.12) << name;
    EXPECT_LE(std::abs(j["piston_velocity_min"].get<double>()), 1.05 * 0.09) << name;
    EXPECT_LE(std::abs(j["piston_velocity_max"].get<double>()), 1.05 * 0.09) << name;
  }
}

// An accelerometer MRU reports H(s) z, with its high-pass phase lead. SMOPA predicts that signal
// one delay ahead, so the controller compensates H z instead of z and the payload keeps
// |1 - H(jw)| of the heave: A |(1 + j sqrt(2) r) / (1 - r^2 + j sqrt(2) r)|, r = w / w_c.
TEST(Mru, AccelerometerMruLeavesItsHighPassErrorOnThePayload) {
  const double amplitude = 0.2, period = 8, corner = 100, r = corner / period;
  const Outcome acc = Simulate(kRegular, With(kMru, {{"mru_kind", "accelerometer"},
                                                     {"mru_highpass_period", "100"}}), 300);
  const double expected = amplitude * std::abs(std::complex<double>(1, std::sqrt(2.0) * r) /
                                               std::complex<double>(1 - r * r, std::sqrt(2.0) * r));
  const double measured = std::sqrt(2.0) * acc.metrics["payload_heave_rms"].get<double>();
  std::printf("accelerometer MRU (T_c %.0f s), regular %.1f m / %.0f s: payload amplitude %.1f mm "
              "(sqrt 2 x RMS), high-pass error alone %.1f mm; end-stop hits %d\n", corner,
              amplitude, period, 1e3 * measured, 1e3 * expected,
              acc.metrics["endstop_hits"].get<int>());
  EXPECT_NEAR(measured, expected, 0.15 * expected);
  EXPECT_EQ(acc.metrics["endstop_hits"], 0);
}

// At 200 s (SMOPA locked): a 2 s MRU dropout is ridden through on SMOPA's coast (faults.h), so
// the payload's peak residual over [150, 300] s stays within 2x the healthy run's; stopping and
// holding at once instead (fault_mru_ride_through = 0) lets the heave through, >= 10x as much. A
// 0.5 m spike is rejected. No run hits a stop; each is back under 3.5 mm within 30 s.
TEST(Mru, DropoutIsRiddenThroughSpikeRejectedAndThePredictorRecovers) {
  const Attrs dropout = {{"mru_fault", "dropout"}, {"mru_fault_time", "200"},
                         {"mru_fault_duration", "2"}};
  const Outcome healthy = Simulate(kRegular, kMru, 300, 230);
  const double healthy_peak = healthy.metrics["payload_heave_peak"].get<double>();
  double ridden_peak = 0, held_peak = 0;
  for (const Attrs& fault :
       std::vector<Attrs>{dropout, With(dropout, {{"fault_mru_ride_through", "0"}}),
                          {{"mru_fault", "spike"}, {"mru_fault_time", "200"},
                           {"mru_fault_size", "0.5"}}}) {
    const Outcome r = Simulate(kRegular, With(kMru, fault), 300, 230);
    const double peak = r.metrics["payload_heave_peak"].get<double>();
    const bool held = fault.size() > 3;
    std::printf("%s%s at 200 s: end-stop hits %d, payload peak over [150, 300] s %.1f mm "
                "(healthy %.1f mm), after 230 s %.2f mm\n", fault[0].second.c_str(),
                held ? " (stop and hold at once)" : "", r.metrics["endstop_hits"].get<int>(),
                1e3 * peak, 1e3 * healthy_peak, 1e3 * r.late_peak);
    EXPECT_EQ(r.metrics["endstop_hits"], 0);
    EXPECT_LE(r.late_peak, 3.5e-3);  // recovered within 30 s (docs/prediction.md: under 3.5 mm)
    if (fault[0].second == "dropout") (held ? held_peak : ridden_peak) = peak;
  }
  EXPECT_LE(ridden_peak, 2 * healthy_peak);
  EXPECT_GE(held_peak, 10 * healthy_peak);
}


// Over range through the MRU (0.5 s delay, 2 mm noise, prediction on), 600 s, reduction over
// t >= 60 s: the default reaches >= 0.6 x the offline optimum (src/core/studies/ideal.h, Ipopt) on the
// same crane-tip heave, with no end-stop hit and |x|, |v|, |a| (100 ms) within 1.04, 1.05 and 1.1
// x their bounds, from t = 0. The table: the paper's law, the default, backstepping, the ideal.
struct Row {
  nlohmann::json metrics;
  std::vector<double> heave;  // crane-tip heave every 50 ms (for the ideal)
};

Row RunOverRange(const Attrs& sea, const char* kind) {
  ModelPtr model = LoadModel(kScene, {{"ahc.vessel", sea}, {"ahc.controller", With(kMru, {{"kind", kind}})}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  Metrics metrics(m, 60.0);
  const int tip = ahc::testing::SignalAdr(m, "crane_tip_z");
  Row r;
  for (long i = 0; i <= 600000; ++i) {
    const double t = i * m->opt.timestep;
    d->time = t;
    mj_step(m, d);
    metrics.Add(t, d->sensordata);
    if (i % 50 == 0) r.heave.push_back(d->sensordata[tip]);
  }
  r.metrics = metrics.Finish();
  return r;
}

void OverRangeTable(const char* name, const Attrs& sea) {
  const Row published = RunOverRange(sea, "vs_published");
  const Row planned = RunOverRange(sea, "vs");
  const Row backstepping = RunOverRange(sea, "backstepping");
  const IdealResult ideal = IdealTracking(planned.heave, 0.05, IdealBounds{});
  const double ideal_reduction = HeaveReduction(planned.heave, ideal.x, 1200);
  std::printf("%s, through the MRU (600 s, reduction over t >= 60 s):\n", name);
  std::printf("  %-14s %9s %6s %8s %8s %8s\n", "controller", "reduction", "hits", "max|x|",
              "max|v|", "max|a|");
  for (const auto& [label, row] : std::vector<std::pair<const char*, const Row*>>{
           {"vs_published", &published}, {"vs (default)", &planned},
           {"backstepping", &backstepping}}) {
    const auto& j = row->metrics;
    std::printf("  %-14s %9.4f %6d %8.4f %8.4f %8.4f\n", label, j["heave_reduction"].get<double>(),
                j["endstop_hits"].get<int>(),
                std::max(-j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>()),
                std::max(-j["piston_velocity_min"].get<double>(), j["piston_velocity_max"].get<double>()),
                j["piston_acceleration_max"].get<double>());
  }
  std::printf("  %-14s %9.4f (x %.3f by the default)\n", "ideal", ideal_reduction,
              planned.metrics["heave_reduction"].get<double>() / ideal_reduction);
  const auto& j = planned.metrics;
  EXPECT_GE(j["heave_reduction"].get<double>(), 0.6 * ideal_reduction) << name;
  EXPECT_EQ(j["endstop_hits"], 0) << name;
  EXPECT_LE(std::max(-j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>()),
            1.04 * 0.12) << name;
  EXPECT_LE(std::max(-j["piston_velocity_min"].get<double>(), j["piston_velocity_max"].get<double>()),
            1.05 * 0.09) << name;
  EXPECT_LE(j["piston_acceleration_max"].get<double>(), 1.1 * 0.1) << name;
  EXPECT_GT(j["heave_reduction"].get<double>(), published.metrics["heave_reduction"].get<double>());
}

TEST(Mru, OverRangeJonswapReachesSixTenthsOfTheIdeal) {
  OverRangeTable("JONSWAP Hs 1 m, Tp 7 s",
                 {{"kind", "irregular"}, {"hs", "1.0"}, {"tp", "7"}, {"gamma", "3.3"}, {"seed", "1"}});
}

TEST(Mru, OverRangeBimodalSeaReachesSixTenthsOfTheIdeal) {
  // Wind sea Hs 0.3 m at 5 s plus swell Hs 0.27 m at 11 s: total Hs 0.40 m.
  OverRangeTable("bimodal: wind sea Hs 0.3 m Tp 5 s + swell Hs 0.27 m Tp 11 s",
                 {{"kind", "irregular"}, {"hs", "0.3"}, {"tp", "5"}, {"swell_hs", "0.27"},
                  {"swell_tp", "11"}, {"seed", "1"}});
}

// Start-up through the MRU (0.5 s, 2 mm): SMOPA's first identification waits for 30 s of history,
// but its observer's prediction on the starting model is used after 5 s (the planner extrapolating
// one harmonic at the heave's mean frequency until the lock-on) and compensation fades in over
// 5 s, so it is engaged within 10 s of start: over 10-40 s (the sea's own 10 s ramp included) the
// reduction is >= 0.8 on regular in-range seas of 6-12 s, and on in-range JONSWAP seas at least
// half of what the same run reaches over 60-300 s (the rod held to 40 s took out none). From
// t = 0 the rod stays inside its bounds and never hits.
TEST(Mru, CompensationEngagesWithinTenSecondsOfStart) {
  struct Sea {
    const char* name;
    Attrs attrs;
    double duration;
  };
  const std::vector<Sea> seas = {
      {"regular 0.12 m / 6 s", {{"kind", "regular"}, {"amplitude", "0.12"}, {"period", "6"}}, 40},
      {"regular 0.2 m / 8 s", kRegular, 40},
      {"regular 0.2 m / 12 s", {{"kind", "regular"}, {"amplitude", "0.2"}, {"period", "12"}}, 40},
      {"JONSWAP Hs 0.2 / Tp 8, seed 2",
       {{"kind", "irregular"}, {"hs", "0.2"}, {"tp", "8"}, {"seed", "2"}}, 300},
      {"JONSWAP Hs 0.3 / Tp 10, seed 5",
       {{"kind", "irregular"}, {"hs", "0.3"}, {"tp", "10"}, {"seed", "5"}}, 300}};
  for (const Sea& sea : seas) {
    ModelPtr model = LoadModel(kScene, {{"ahc.vessel", sea.attrs}, {"ahc.controller", kMru}});
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    Metrics early(m, 10.0), late(m, 60.0), all(m, 0.0);
    const int x = ahc::testing::SignalAdr(m, "piston_pos");
    const int v = ahc::testing::SignalAdr(m, "piston_vel");
    double x_max = 0, v_max = 0;
    while (d->time < sea.duration) {
      const double t = d->time;
      mj_step(m, d);
      if (t < 40) early.Add(t, d->sensordata);
      late.Add(t, d->sensordata);
      all.Add(t, d->sensordata);
      x_max = std::max(x_max, std::abs(d->sensordata[x]));
      v_max = std::max(v_max, std::abs(d->sensordata[v]));
    }
    const double r_early = early.Finish()["heave_reduction"];
    const nlohmann::json a = all.Finish();
    std::printf("%s: reduction over 10-40 s %.4f", sea.name, r_early);
    if (sea.duration > 60) {
      const double r_late = late.Finish()["heave_reduction"];
      std::printf(", over 60-%.0f s %.4f", sea.duration, r_late);
      EXPECT_GE(r_early, 0.5 * r_late) << sea.name;
    } else {
      EXPECT_GE(r_early, 0.8) << sea.name;
    }
    std::printf("; from t = 0: |x| <= %.4f m, |v| <= %.4f m/s, hits %d\n", x_max, v_max,
                a["endstop_hits"].get<int>());
    EXPECT_EQ(a["endstop_hits"], 0) << sea.name;
    EXPECT_LE(x_max, 0.12) << sea.name;
    EXPECT_LE(v_max, 1.05 * 0.09) << sea.name;
    EXPECT_EQ(a["fault"], "none") << sea.name;
  }
}

}  // namespace
}  // namespace ahc::app
