// ahc.water: the payload and the rope in sea water, checked in MuJoCo against the hand formulas
// they must reduce to (statics, natural period with added mass, steady drag, slamming), for
// stability and convergence, and bad input. A plain column (tests/rope_column.h): the rope hangs
// from a fixed exit point with the 4 t payload on a free joint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/app/splash_study.h"
#include "src/core/rope/fatigue.h"
#include "src/core/rope/wire_rope.h"
#include "tests/mujoco_test_util.h"
#include "tests/rope_column.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using ahc::testing::Column;
using ahc::testing::kG;
using ahc::testing::kPayload;
using ahc::testing::LoadColumn;
using ahc::testing::SignalAdr;

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1025, kVolume = 0.6, kArea = 4, kCd = 2.5, kCs = 5, kHeight = 1.2;
const double kMu = 4160 * 0.025 * 0.025;  // the column rope's mass per length
const double kEa = 0.58 * 110e9 * 0.025 * 0.025;

// Still water around the column's payload, with extra ahc.water config.
std::string StillWater(const std::string& extra = "") {
  return "<config key=\"payload\" value=\"payload\"/>" + extra;
}

WireRopeParams ColumnRope(int segments) {
  WireRopeParams p;
  p.diameter = 0.025;
  p.ea = kEa;
  p.mass_per_length = kMu;
  p.mbl = 1e9;
  p.segments = segments;
  p.normal_drag = 1.2;
  p.tangential_drag = 0.01;
  return p;
}

// Still water, fully submerged at 200 m: the top tension is (m - rho V) g plus the rope's
// weight in water, within 0.5 %; the chain starts at rest.
TEST(Hydro, StillWaterTopTensionIsTheWeightsInWater) {
  Column c;
  c.length = 200;
  c.segments = 50;
  c.water = StillWater();
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const double top = d->sensordata[SignalAdr(m, "cable_tension")];
  const double z0 = d->sensordata[SignalAdr(m, "payload_pos_2")];
  const double expected =
      (kPayload - kRho * kVolume) * kG + kMu * (1 - kRho / kSteelDensity) * kG * c.length;
  const double in_air = (kPayload + kMu * c.length) * kG;
  while (d->time < 2) mj_step(m, d);
  const double moved = d->sensordata[SignalAdr(m, "payload_pos_2")] - z0;
  std::printf("200 m submerged: top %.1f N, (m - rho V) g + rope in water %.1f N (%+.4f %%), in "
              "air it would be %.1f N; submerged %.3f, payload moved %.2e m in 2 s\n",
              top, expected, 100 * (top / expected - 1), in_air,
              d->sensordata[SignalAdr(m, "submerged")], moved);
  EXPECT_NEAR(top, expected, 0.005 * expected);
  EXPECT_EQ(d->sensordata[SignalAdr(m, "submerged")], 1.0);
  EXPECT_LT(std::abs(moved), 1e-3);
}

// The payload's axial period on a short rope, submerged: 2 pi sqrt((m + m_a) / k), k = EA / L.
TEST(Hydro, AddedMassGivesTheAxialPeriod) {
  for (double added : {0.0, 4000.0, 20000.0}) {
    Column c;
    c.length = 30;
    c.segments = 10;
    c.top = -20;  // the whole rope under water
    c.water = StillWater("<config key=\"added_mass\" value=\"" + std::to_string(added) + "\"/>");
    PayloadHydroParams p;
    p.area = kArea;
    p.added_mass = added;
    p.added_mass_coefficient = 0.579;
    const double m_a = p.FullAddedMass(kRho);
    const double k = kEa / (c.length + 0.01);  // the rope and the 1 cm in-air part in series
    const double expected = 2 * kPi * std::sqrt((kPayload + m_a) / k);
    const double dry = 2 * kPi * std::sqrt(kPayload / k);
    const double sim = ahc::testing::KickedPeriod(c, 0.002, 10, 20);
    std::printf("m_a %7.0f kg: period %.5f s, 2 pi sqrt((m + m_a) / k) %.5f s (%+.3f %%), dry "
                "%.5f s\n", m_a, sim, expected, 100 * (sim / expected - 1), dry);
    EXPECT_NEAR(sim, expected, 0.02 * expected);
  }
}

// Steady lowering at 0.5 m/s in still water: the top tension falls short of the static tension
// at the same paid-out length by 1/2 rho C_D A U^2 (the payload) plus the rope's skin drag
// 1/2 rho C_Dt pi d U^2 L, within 2 %.
TEST(Hydro, SteadyLoweringAddsTheDrag) {
  Column c;
  c.length = 200;
  c.segments = 50;
  c.water = StillWater();
  c.winch = "<config key=\"speed\" value=\"0.5\"/><config key=\"start\" value=\"1\"/>"
            "<config key=\"stop_length\" value=\"240\"/>"
            "<config key=\"acceleration\" value=\"0.2\"/>";
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int top = SignalAdr(m, "cable_tension"), paid = SignalAdr(m, "paid_out");
  const int vz = SignalAdr(m, "payload_vel_2");
  const WireRopeParams rp = ColumnRope(c.segments);
  const RopeWater water = RopeWater::In(kRho, kG, kMu);
  const double w = (kPayload - kRho * kVolume) * kG;
  double shortfall = 0, expected = 0;
  int n = 0;
  while (d->time < 60) {
    mj_step(m, d);
    if (d->time < 20 || (++n % 200) != 0) continue;
    const double length = d->sensordata[paid];
    const WireRope rope(rp, length, kPayload, Vec3(0, 0, -kG), water);
    const double static_top = rope.Static(Vec3::Zero(), Vec3(0, 0, -1), w).sheave_tension;
    const double u = -d->sensordata[vz], v = 0.5;
    shortfall += static_top - d->sensordata[top];
    expected += 0.5 * kRho * kCd * kArea * u * u + 0.5 * kRho * 0.01 * kPi * 0.025 * v * v * length;
  }
  std::printf("steady lowering at 0.5 m/s: top tension %.1f N below static, expected %.1f N "
              "(%+.2f %%; the rope's skin drag %.1f N of it)\n", shortfall / (n / 200),
              expected / (n / 200), 100 * (shortfall / expected - 1),
              0.5 * kRho * 0.01 * kPi * 0.025 * 0.25 * 220);
  EXPECT_NEAR(shortfall, expected, 0.02 * expected);
}

// A splash-zone crossing: the payload lowered from 1 m above still water at `speed`.
struct Crossing {
  std::vector<double> t, buoyancy, slam, vz, tension, submerged;
  bool finite = true;
};
Crossing Cross(double added_mass, double timestep, double speed = 1.0, double until = 8) {
  Column c;
  c.top = 8;
  c.length = 5.9;  // the payload's bottom about 1 m above the water
  c.segments = 10;
  c.timestep = timestep;
  c.water = StillWater(added_mass > 0 ? "<config key=\"added_mass\" value=\"" +
                                            std::to_string(added_mass) + "\"/>"
                                      : "");
  c.winch = "<config key=\"speed\" value=\"" + std::to_string(speed) +
            "\"/><config key=\"start\" value=\"0.5\"/><config key=\"stop_length\" "
            "value=\"10.4\"/><config key=\"acceleration\" value=\"2\"/>";
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int b = SignalAdr(m, "buoyancy"), s = SignalAdr(m, "slam_force");
  const int v = SignalAdr(m, "payload_vel_2"), t = SignalAdr(m, "payload_tension");
  const int sub = SignalAdr(m, "submerged");
  Crossing out;
  const long every = std::lround(0.01 / timestep);
  long k = 0;
  mj_forward(m, d);
  while (d->time < until - 1e-9) {
    mj_step(m, d);
    for (int i = 0; i < m->nsensordata; ++i) out.finite = out.finite && std::isfinite(d->sensordata[i]);
    if (!out.finite) break;
    // Every step for the peaks, every 10 ms for the convergence comparison.
    out.t.push_back(d->time);
    out.buoyancy.push_back(d->sensordata[b]);
    out.slam.push_back(d->sensordata[s]);
    out.vz.push_back(d->sensordata[v]);
    out.submerged.push_back(d->sensordata[sub]);
    out.tension.push_back(++k % every == 0 ? d->sensordata[t] : NAN);
  }
  return out;
}

// Water entry at a known velocity: the slamming peak is 1/2 rho C_s A_p v^2 within 5 % (v the
// entry velocity as the slam peaks); the buoyancy rises smoothly and monotonically from 0 to
// rho g V.
TEST(Hydro, SlammingPeakAndSmoothBuoyancy) {
  const Crossing c = Cross(0, 0.001);
  ASSERT_TRUE(c.finite);
  size_t peak = 0;
  for (size_t i = 0; i < c.slam.size(); ++i) {
    if (c.slam[i] > c.slam[peak]) peak = i;
  }
  const double v = -c.vz[peak];
  const double expected = 0.5 * kRho * kCs * kArea * v * v;
  double biggest_step = 0, lowest = c.buoyancy.front(), drop = 0;
  for (size_t i = 1; i < c.buoyancy.size(); ++i) {
    biggest_step = std::max(biggest_step, std::abs(c.buoyancy[i] - c.buoyancy[i - 1]));
    drop = std::max(drop, c.buoyancy[i - 1] - c.buoyancy[i]);
    lowest = std::min(lowest, c.buoyancy[i]);
  }
  const double full = kRho * kG * kVolume;
  std::printf("slam peak %.1f N at t = %.3f s, v = %.4f m/s: 1/2 rho C_s A v^2 %.1f N (%+.2f %%; "
              "at the winch's 1 m/s %.1f N); buoyancy %.1f -> %.1f N (rho g V %.1f), largest step "
              "%.2f N, largest fall %.3f N\n", c.slam[peak], c.t[peak], v, expected,
              100 * (c.slam[peak] / expected - 1), 0.5 * kRho * kCs * kArea, lowest,
              c.buoyancy.back(), full, biggest_step, drop);
  EXPECT_NEAR(c.slam[peak], expected, 0.05 * expected);
  EXPECT_NEAR(v, 1.0, 0.1);
  EXPECT_EQ(lowest, 0.0);
  EXPECT_NEAR(c.buoyancy.back(), full, 1e-9 * full);
  // Smooth: no step bigger than the share of what 1 ms at 1.2 m/s wets; monotone within 0.1 %.
  EXPECT_LE(biggest_step, full * 1.2e-3 / kHeight);
  EXPECT_LE(drop, 1e-3 * full);
}

// Added mass from 0.1 to 5 times the payload's: no NaN through the crossing at the scene's
// 1 ms; the payload tension converges as the timestep halves (first order: the error halves,
// the largest difference over the crossing, slam included, is within 2 % of the peak at 0.5 ms).
TEST(Hydro, AddedMassFromATenthToFiveTimesIsStableAndConverges) {
  for (double ratio : {0.1, 1.0, 5.0}) {
    const double added = ratio * kPayload;
    const Crossing a = Cross(added, 0.001), b = Cross(added, 0.0005), c = Cross(added, 0.00025);
    ASSERT_TRUE(a.finite && b.finite && c.finite) << ratio;
    auto sampled = [](const Crossing& x) {
      std::vector<double> v;
      for (double t : x.tension) {
        if (!std::isnan(t)) v.push_back(t);
      }
      return v;
    };
    const std::vector<double> ta = sampled(a), tb = sampled(b), tc = sampled(c);
    ASSERT_EQ(ta.size(), tb.size());
    ASSERT_EQ(tb.size(), tc.size());
    double e1 = 0, e2 = 0, range = 0;
    for (size_t i = 0; i < ta.size(); ++i) {
      e1 = std::max(e1, std::abs(ta[i] - tb[i]));
      e2 = std::max(e2, std::abs(tb[i] - tc[i]));
      range = std::max(range, std::abs(tc[i]));
    }
    std::printf("m_a = %.1f m: |T(1 ms) - T(0.5 ms)| %.2f N, |T(0.5) - T(0.25)| %.2f N (ratio "
                "%.2f), of %.0f N\n", ratio, e1, e2, e1 / e2, range);
    EXPECT_LT(e2, e1);
    EXPECT_GT(e1 / e2, 1.5);
    EXPECT_LT(e2, 0.02 * range);
  }
}

// Sums n S^m (m = 3, 5) and the cycle count of a signal file, by the PyPI rainflow package.
std::vector<double> PypiRainflow(const fs::path& file) {
  const std::string py = std::string(AHC_SOURCE_DIR) + "/.venv/bin/python";
  const std::string cmd =
      py + " -c \"import sys, rainflow; x = [float(l) for l in open(sys.argv[1])]; "
           "c = rainflow.count_cycles(x); "
           "print(repr(sum(n * r ** 3 for r, n in c)), repr(sum(n * r ** 5 for r, n in c)), "
           "repr(sum(n for r, n in c)))\" " + file.string();
  FILE* pipe = popen(cmd.c_str(), "r");
  std::vector<double> v(3, NAN);
  if (!pipe) return v;
  const int read = std::fscanf(pipe, "%lf %lf %lf", &v[0], &v[1], &v[2]);
  if (pclose(pipe) != 0 || read != 3) v.assign(3, NAN);
  return v;
}

// The core's rainflow count against the `rainflow` package (PyPI, ASTM E1049-85) on a generated
// signal: the same sums n S^m for m = 3 and 5 and the same cycle count.
TEST(Hydro, RainflowMatchesThePypiPackage) {
  const fs::path dir = fs::temp_directory_path() / ("ahc_rainflow_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "signal.txt";
  RainflowCounter ours({3.0, 5.0}, true);
  {
    std::ofstream out(file);
    uint64_t state = 12345;
    for (int k = 0; k < 20000; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const double noise = static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
      const double t = 0.01 * k;
      const double x = 40000 + 3000 * std::sin(0.8 * t) + 1200 * std::sin(3.1 * t + 0.4) +
                       400 * noise;
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.17g\n", x);
      out << buf;
      ours.Add(std::strtod(buf, nullptr));
    }
  }
  ours.Finish();
  double count = 0;
  for (const auto& c : ours.cycles()) count += c.second;
  const std::vector<double> py = PypiRainflow(file);
  ASSERT_FALSE(std::isnan(py[0])) << "the rainflow package did not answer";
  const double s3 = py[0], s5 = py[1], n = py[2];
  std::printf("rainflow: ours sum nS^3 %.10e, nS^5 %.10e, %g cycles; package %.10e, %.10e, %g\n",
              ours.DamageSum(0), ours.DamageSum(1), count, s3, s5, n);
  EXPECT_NEAR(ours.DamageSum(0), s3, 1e-9 * s3);
  EXPECT_NEAR(ours.DamageSum(1), s5, 1e-9 * s5);
  EXPECT_DOUBLE_EQ(count, n);
  fs::remove_all(dir);
}

// The run metrics on a rope driven at its axial resonance until it goes slack: slack_events and
// the snap peaks match a recount of the tension series (runs below 0.1 of static; the largest
// tension after each until it falls back below static), and the damage-equivalent ranges match
// the PyPI rainflow count of the same series over t >= settle.
TEST(Hydro, SlackSnapAndFatigueMetricsMatchARecount) {
  Column c;
  c.length = 1000;
  c.segments = 20;
  c.damping_ratio = 0.02;
  c.heave_amplitude = 0.3;
  c.heave_period = 2 * kPi / RopeFundamental(kEa, kMu, c.length, kPayload);
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int top = SignalAdr(m, "cable_tension");
  const double settle = 5;
  Metrics metrics(m, settle);
  const double st = d->sensordata[top];
  std::vector<double> tension, residual;
  while (d->time < 40) {
    mj_step(m, d);
    metrics.Add(d->time, d->sensordata);
    tension.push_back(d->sensordata[top]);
    if (d->time >= settle) residual.push_back(d->sensordata[top]);
  }
  const nlohmann::json j = metrics.Finish();
  // The recount.
  int slack = 0;
  std::vector<double> peaks;
  size_t i = 0;
  while (i < tension.size()) {
    if (tension[i] >= 0.1 * st) {
      ++i;
      continue;
    }
    ++slack;
    while (i < tension.size() && tension[i] < 0.1 * st) ++i;
    if (i == tension.size()) break;
    double peak = 0;
    bool above = false;
    size_t k = i;
    for (; k < tension.size() && tension[k] >= 0.1 * st; ++k) {
      peak = std::max(peak, tension[k]);
      above = above || tension[k] >= st;
      if (above && tension[k] < st) break;
    }
    peaks.push_back(peak);
    i = k;
  }
  const fs::path file = fs::temp_directory_path() / ("ahc_del_" + std::to_string(getpid()));
  {
    std::ofstream out(file);
    char buf[64];
    for (double t : residual) {
      std::snprintf(buf, sizeof(buf), "%.17g\n", t);
      out << buf;
    }
  }
  const std::vector<double> py = PypiRainflow(file);
  fs::remove(file);
  const double n_eq = residual.size() * m->opt.timestep;
  const double del3 = std::cbrt(py[0] / n_eq), del5 = std::pow(py[1] / n_eq, 0.2);
  std::printf("resonant rope: slack %d (recount %d), snaps %zu (recount %zu), largest snap %.0f N "
              "(static %.0f N); DEL m=3 %.1f N (PyPI %.1f N), m=5 %.1f N (PyPI %.1f N), std %.1f N\n",
              j["slack_events"].get<int>(), slack, j["snap_peak_tensions"].size(), peaks.size(),
              j["snap_tension_max"].is_null() ? 0.0 : j["snap_tension_max"].get<double>(), st,
              j["tension_del_m3"].get<double>(), del3, j["tension_del_m5"].get<double>(), del5,
              j["tension_std"].get<double>());
  EXPECT_GT(slack, 0);
  EXPECT_EQ(j["slack_events"].get<int>(), slack);
  ASSERT_EQ(j["snap_peak_tensions"].size(), peaks.size());
  for (size_t k = 0; k < peaks.size(); ++k) EXPECT_EQ(j["snap_peak_tensions"][k], peaks[k]);
  EXPECT_NEAR(j["tension_del_m3"].get<double>(), del3, 1e-9 * del3);
  EXPECT_NEAR(j["tension_del_m5"].get<double>(), del5, 1e-9 * del5);
}

// `ahc study splash-zone`, short (Hs 2, one seed, 1 m/s): the table has its columns and a row
// for each compensation; the DNV estimates bracket the static weights; the time series exist.
TEST(Hydro, SplashZoneStudyWritesItsTable) {
  SplashOptions o;
  o.hs = {2};
  o.seeds = 1;
  o.speed = 1;
  const fs::path dir = fs::temp_directory_path() / ("ahc_splash_" + std::to_string(getpid()));
  const nlohmann::json s = SplashZoneStudy(dir.string(), o, false);
  std::ifstream in(dir / "splash_zone.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "hs,compensation,seeds,tension_max,tension_min,slack_events,snap_events,"
                    "snap_tension_max,dnv_tension_max,dnv_tension_min,dnv_slack");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 2);
  for (const auto& r : s["rows"]) {
    std::printf("Hs %.0f %s: hook tension %.1f..%.1f kN (DNV %.1f..%.1f kN), slack %d, snaps %d\n",
                r["hs"].get<double>(), r["compensation"].get<std::string>().c_str(),
                1e-3 * r["tension_min"].get<double>(), 1e-3 * r["tension_max"].get<double>(),
                1e-3 * r["dnv_tension_min"].get<double>(), 1e-3 * r["dnv_tension_max"].get<double>(),
                r["slack_events"].get<int>(), r["snap_events"].get<int>());
    EXPECT_GT(r["dnv_tension_max"].get<double>(), s["static_air"].get<double>());
    EXPECT_LT(r["dnv_tension_min"].get<double>(), s["static_water"].get<double>());
    EXPECT_GT(r["tension_max"].get<double>(), s["static_water"].get<double>());
    EXPECT_LT(r["tension_min"].get<double>(), s["static_air"].get<double>());
  }
  EXPECT_TRUE(fs::exists(dir / "splash_hs2_on.csv"));
  EXPECT_TRUE(fs::exists(dir / "splash_hs2_off.csv"));
  fs::remove_all(dir);
}

// A lift through the splash zone in a JONSWAP sea (the shipped splash scenario, lowered fast so
// the crossing falls in 3 s, the waves fully in): a reset rerun and two parallel runs on one
// mjModel are bit-identical (the water's and the rope's wave caches are pure functions of x, t).
TEST(Hydro, SplashLiftResetAndParallelRunsAreBitIdentical) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/splash.yaml";
  const Scenario s = LoadScenario(file, {"winch.speed=2", "winch.start=0.2", "sea.ramp=0.5",
                                         "winch.acceleration=4"});
  ModelPtr model = LoadModel(s.model, ScenarioOverrides(s));
  const mjModel* m = model.get();
  bool identical = false;
  std::vector<double> last;
  const std::vector<double> first = ahc::testing::ResetAndParallel(m, 3000, &identical, &last);
  const double wet = last[SignalAdr(m, "submerged")];
  EXPECT_TRUE(identical);
  std::printf("splash lift, 3 s (submerged %.2f at the end): reset rerun and 2 parallel runs "
              "bit-identical over %zu values\n", wet, first.size());
  EXPECT_GT(wet, 0.5);
}

// Phase [rad] of a signal sampled at times t, as A cos(omega t - phase), over whole periods.
double PhaseOf(const std::vector<double>& t, const std::vector<double>& x, double omega) {
  double c = 0, s = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    c += x[i] * std::cos(omega * t[i]);
    s += x[i] * std::sin(omega * t[i]);
  }
  return std::atan2(s, c);
}

double Wrapped(double a) { return std::remainder(a, 2 * kPi); }

// The water's waves travel toward sea.direction: in a regular 8 s sea from 0, 45, 90, 180 and
// (held out) 270 and 300 deg, the surface elevation and the vertical particle acceleration at
// the payload (12.6 m to port, 15 m down in the deep scene on 20 m of rope) lag the wave at the
// vessel's origin (the vessel's heave: a regular sea's heave RAO is 1) by k (the payload's
// offset along the travel), k = omega^2 / g, within 0.5 deg.
TEST(Hydro, WavesAtThePayloadLagByItsOffsetAlongTheirTravel) {
  const std::string file = std::string(AHC_SOURCE_DIR) + "/models/scenarios/deep.yaml";
  const double period = 8, omega = 2 * kPi / period, k = omega * omega / kG;
  for (double deg : {0.0, 45.0, 90.0, 180.0, 270.0, 300.0}) {
    const Scenario sc = LoadScenario(
        file, {"rope.length=20", "rope.segments=10", "sea.amplitude=0.5", "sea.ramp=2",
               "controller.kind=off", "sea.direction=" + std::to_string(deg)});
    ModelPtr model = LoadModel(sc.model, ScenarioOverrides(sc));
    const mjModel* m = model.get();
    mjData* d = mj_makeData(m);
    const int heave = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "vessel_heave")];
    const int vessel = mj_name2id(m, mjOBJ_BODY, "vessel");
    const int payload = mj_name2id(m, mjOBJ_BODY, "payload");
    const int eta = SignalAdr(m, "water_elevation"), acc = SignalAdr(m, "water_acceleration_z");
    std::vector<double> t, wave, minus_wave, at_payload, acc_payload;
    double px = 0, py = 0;
    while (d->time < 4 + 2 * period - 0.5 * m->opt.timestep) {
      mj_step(m, d);
      if (d->time < 4 - 0.5 * m->opt.timestep) continue;
      t.push_back(d->time);
      wave.push_back(d->qpos[heave]);
      minus_wave.push_back(-d->qpos[heave]);
      at_payload.push_back(d->sensordata[eta]);
      acc_payload.push_back(d->sensordata[acc]);
      px += d->xpos[3 * payload];
      py += d->xpos[3 * payload + 1];
    }
    px /= t.size();
    py /= t.size();
    const double beta = deg * kPi / 180;
    const double along = (px - m->body_pos[3 * vessel]) * std::cos(beta) +
                         (py - m->body_pos[3 * vessel + 1]) * std::sin(beta);
    const double expected = k * along;
    const double lag_eta = Wrapped(PhaseOf(t, at_payload, omega) - PhaseOf(t, wave, omega));
    const double lag_acc =
        Wrapped(PhaseOf(t, acc_payload, omega) - PhaseOf(t, minus_wave, omega));
    std::printf("toward %5.1f deg: payload at (%.2f, %.2f) m, %.2f m along the travel; lag of "
                "the elevation %.2f deg, of the acceleration %.2f deg, k x offset %.2f deg\n",
                deg, px, py, along, lag_eta * 180 / kPi, lag_acc * 180 / kPi,
                expected * 180 / kPi);
    EXPECT_NEAR(Wrapped(lag_eta - expected) * 180 / kPi, 0, 0.5) << deg;
    EXPECT_NEAR(Wrapped(lag_acc - expected) * 180 / kPi, 0, 0.5) << deg;
    mj_deleteData(d);
  }
}

// The column in a uniform current of `speed` [m/s] toward +x, after `settle` s: the hook's and the
// exit point's positions [m].
struct CurrentColumn {
  Vec3 hook, top, last_node;
  double moved;  // the hook's horizontal travel over the last 20 s [m]
  double mean_offset;  // the exit point's x less the hook's, over the last 45 s (a swing) [m]
};
CurrentColumn InCurrent(double length, int segments, double speed, double settle) {
  Column c;
  c.length = length;
  c.segments = segments;
  c.water =
      StillWater("<config key=\"current_speed\" value=\"" + std::to_string(speed) + "\"/>");
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int hook = mj_name2id(m, mjOBJ_SITE, "hook"), exit = mj_name2id(m, mjOBJ_SITE, "exit");
  const int rope = mj_name2id(m, mjOBJ_PLUGIN, "rope");
  double earlier = 0, offset_sum = 0;
  long offsets = 0;
  while (d->time < settle) {
    mj_step(m, d);
    if (std::abs(d->time - (settle - 20)) < 0.5 * m->opt.timestep) earlier = d->site_xpos[3 * hook];
    if (d->time > settle - 45) {
      offset_sum += d->site_xpos[3 * exit] - d->site_xpos[3 * hook];
      ++offsets;
    }
  }
  CurrentColumn out;
  out.mean_offset = offset_sum / offsets;
  out.hook = Vec3(d->site_xpos[3 * hook], d->site_xpos[3 * hook + 1], d->site_xpos[3 * hook + 2]);
  out.top = Vec3(d->site_xpos[3 * exit], d->site_xpos[3 * exit + 1], d->site_xpos[3 * exit + 2]);
  const mjtNum* nodes = d->plugin_state + m->plugin_stateadr[rope];
  const int last = segments - 2;
  out.last_node = Vec3(nodes[3 * last], nodes[3 * last + 1], nodes[3 * last + 2]);
  out.moved = std::abs(out.hook.x() - earlier);
  return out;
}

// A payload in a uniform current (0.5 and 1 m/s) on 30 m of rope settles with the bottom segment
// at the angle of its own statics: tan(theta) = D / W, the payload's drag 0.5 rho C_D (height x
// side) U^2 (DNV-RP-H103, the defaults: C_D 2.5, 1.2 m x 2 m) over its weight in water and the
// hook half segment's, within 2 %.
TEST(Hydro, PayloadInACurrentSettlesAtTheDragAngle) {
  const int segments = 20;
  const double length = 30, l = length / segments;
  for (double speed : {0.5, 1.0}) {
    const CurrentColumn r = InCurrent(length, segments, speed, 80);
    const Vec3 up = r.last_node - r.hook;
    const double angle = std::atan2(up.head<2>().norm(), up.z());
    const double drag = 0.5 * kRho * kCd * kHeight * std::sqrt(kArea) * speed * speed;
    const double weight =
        (kPayload - kRho * kVolume) * kG + 0.5 * kMu * l * kG * (1 - kRho / kSteelDensity);
    const double expected = std::atan(drag / weight);
    std::printf("current %.1f m/s: bottom segment %.4f deg from vertical (upstream: %s), statics "
                "atan(D / W) = %.4f deg (%+.2f %%); hook moved %.1e m in the last 20 s\n", speed,
                angle * 180 / kPi, up.x() < 0 ? "yes" : "no", expected * 180 / kPi,
                100 * (angle / expected - 1), r.moved);
    EXPECT_LT(up.x(), 0);  // the rope leans upstream from the hook
    EXPECT_NEAR(angle, expected, 0.02 * expected);
  }
}

// The cable equations in a uniform current, solved independently from the hook up: the tension
// vector T(s) and position r(s) along the unstretched length s, dT/ds = -(1 + |T|/EA) f(T),
// dr/ds = (1 + |T|/EA) T/|T|, f = the weight in water and the Morison drag on the current's
// normal and tangential parts (C_Dn on d, C_Dt on pi d), from T(0) = (-D, W) at the payload
// (RK4, 20 000 steps). Returns the top's horizontal offset from the hook [m].
double CableOffset(double length, double speed) {
  const double w = kMu * kG * (1 - kRho / kSteelDensity);
  const double drag = 0.5 * kRho * kCd * kHeight * std::sqrt(kArea) * speed * speed;
  const double cdn = 0.5 * kRho * 1.2 * 0.025, cdt = 0.5 * kRho * 0.01 * kPi * 0.025;
  using V4 = Eigen::Vector4d;  // Tx, Tz, x, z
  auto f = [&](const V4& y) {
    const Eigen::Vector2d t(y(0), y(1));
    const double tension = t.norm(), stretch = 1 + tension / kEa;
    const Eigen::Vector2d tan = t / tension, u(speed, 0);
    const Eigen::Vector2d ut = u.dot(tan) * tan, un = u - ut;
    const Eigen::Vector2d load =
        Eigen::Vector2d(0, -w) + cdn * un.norm() * un + cdt * ut.norm() * ut;
    V4 dy;
    dy << -stretch * load, stretch * tan;
    return dy;
  };
  V4 y(-drag, (kPayload - kRho * kVolume) * kG, 0, 0);
  const int n = 20000;
  const double h = length / n;
  for (int i = 0; i < n; ++i) {
    const V4 k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return y(2);
}

// The rope's shape in a uniform current at 500 m (0.3 and 0.5 m/s, 100 segments): the exit
// point's horizontal offset from the hook, averaged over the last 45 s (about a swing of the
// slowly settling pendulum) after 400 s, matches the cable equations' within 2 %.
TEST(Hydro, RopeInACurrentMatchesTheCableEquations) {
  for (double speed : {0.3, 0.5}) {
    const CurrentColumn r = InCurrent(500, 100, speed, 400);
    const double offset = r.mean_offset, expected = CableOffset(500, speed);
    std::printf("500 m in %.1f m/s: top %.3f m upstream of the hook, cable equations %.3f m "
                "(%+.2f %%); hook moved %.1e m in the last 20 s\n", speed, -offset, -expected,
                100 * (offset / expected - 1), r.moved);
    EXPECT_NEAR(offset, expected, 0.02 * std::abs(expected));
  }
}

// The period of the rope's first string (transverse) mode on the column, 5 m under water: the
// nodes set moving across as sin(pi s / L) at 1 cm/s, the middle node's offset from the line
// between the ends timed over its upward crossings.
double StringPeriod(const std::string& rope_extra) {
  Column c;
  c.length = 100;
  c.segments = 20;
  c.top = -5;
  // The hook all but fixed across, its rocking far above the string's modes: a string between
  // two ends.
  c.payload_mass = 10 * kPayload;
  c.payload_inertia = "1e7 1e7 1e7";
  c.extra = rope_extra;
  c.water = StillWater();
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int rope = mj_name2id(m, mjOBJ_PLUGIN, "rope"), n = c.segments - 1;
  const int hook = mj_name2id(m, mjOBJ_SITE, "hook"), exit = mj_name2id(m, mjOBJ_SITE, "exit");
  mjtNum* state = d->plugin_state + m->plugin_stateadr[rope];
  for (int j = 0; j < n; ++j) state[3 * n + 3 * j] = 0.01 * std::sin(kPi * (j + 1) / c.segments);
  const int mid = n / 2;
  std::vector<double> up;
  double prev = 0;
  while (d->time < 20 && up.size() < 6) {
    mj_step(m, d);
    const double off =
        state[3 * mid] - 0.5 * (d->site_xpos[3 * exit] + d->site_xpos[3 * hook]);
    if (prev < 0 && off >= 0) up.push_back(d->time - m->opt.timestep * off / (off - prev));
    prev = off;

  }
  return up.size() < 3 ? NAN : (up.back() - up.front()) / (up.size() - 1);
}

// The rope's added mass across it (C_an = 1 on pi d^2 / 4, DNV-RP-C205 6.9): the first string
// mode's period in water over its period with C_an = 0 is sqrt(1 + C_an rho pi d^2 / (4 mu)),
// within 1 %; C_an = 2 likewise.
TEST(Hydro, RopeAddedMassSlowsItsStringModes) {
  const double bare = StringPeriod("<config key=\"normal_added_mass\" value=\"0\"/>");
  for (double can : {1.0, 2.0}) {
    const double period = StringPeriod("<config key=\"normal_added_mass\" value=\"" +
                                       std::to_string(can) + "\"/>");
    const double expected = std::sqrt(1 + can * kRho * 0.25 * kPi * 0.025 * 0.025 / kMu);
    std::printf("string mode on 100 m: %.4f s without added mass, %.4f s with C_an = %.0f: "
                "ratio %.4f, sqrt(1 + m_a / mu) %.4f (%+.2f %%)\n", bare, period, can,
                period / bare, expected, 100 * (period / bare / expected - 1));
    EXPECT_NEAR(period / bare, expected, 0.01 * expected);
  }
}

// Bad ahc.water input is refused by name, with the value and the range or the rule.
TEST(Hydro, BadInputIsRefusedByName) {
  auto error = [](const std::string& water, const std::string& edit_from = "",
                  const std::string& edit_to = "") {
    Column c;
    c.length = 50;
    c.water = water;
    std::string xml = ahc::testing::ColumnXml(c);
    if (!edit_from.empty()) xml.replace(xml.find(edit_from), edit_from.size(), edit_to);
    return ahc::testing::XmlLoadError(xml);
  };
  const std::string density = error(StillWater("<config key=\"density\" value=\"2000\"/>"));
  const std::string trailing = error(StillWater("<config key=\"volume\" value=\"0.6m\"/>"));
  const std::string body = error("<config key=\"payload\" value=\"crane\"/>");
  const std::string sea = error("<config key=\"sea\" value=\"rope\"/>");
  const std::string offset = error(StillWater(), "<inertial pos=\"0 0 0\" mass=\"4000\"",
                                   "<inertial pos=\"0 0 0.3\" mass=\"4000\"");
  const std::string floats = error(StillWater("<config key=\"volume\" value=\"5\"/>"));
  const std::string seabed = error(StillWater("<config key=\"water_depth\" value=\"20\"/>"));
  const std::string profile = error(StillWater("<config key=\"current_speed\" value=\"1\"/>"
                                               "<config key=\"current_profile\" value=\"linear\"/>"));
  const std::string fast = error(StillWater("<config key=\"current_speed\" value=\"6\"/>"));
  // A winch that would lower it through the seabed.
  Column deep;
  deep.length = 50;
  deep.water = StillWater("<config key=\"water_depth\" value=\"80\"/>");
  deep.winch = "<config key=\"speed\" value=\"1\"/><config key=\"stop_length\" value=\"90\"/>";
  const std::string through = ahc::testing::XmlLoadError(ahc::testing::ColumnXml(deep));
  // Declared before the rope.
  Column c;
  c.length = 50;
  c.water = StillWater();
  std::string xml = ahc::testing::ColumnXml(c);
  const size_t w0 = xml.find("<plugin plugin=\"ahc.water\">");
  const size_t w1 = xml.find("</plugin>", w0) + 9;
  const std::string water = xml.substr(w0, w1 - w0);
  xml.erase(w0, w1 - w0);
  xml.insert(xml.find("<plugin plugin=\"ahc.rope\">"), water);
  const std::string order = ahc::testing::XmlLoadError(xml);
  for (const auto& [e, want] : std::vector<std::pair<std::string, std::string>>{
           {density, "ahc.water attribute density = \"2000\": out of range; allowed: [900, 1100]"},
           {trailing, "ahc.water attribute volume = \"0.6m\": not a number"},
           {body, "must be a body on one free joint"},
           {sea, "not an ahc.vessel instance"},
           {offset, "its centre of mass must be at its frame origin"},
           {floats, "ahc.water attribute volume = 5 m^3: the payload (4000 kg) floats"},
           {seabed, "ahc.water attribute water_depth = 20 m: the payload \"payload\" hangs with "
                    "its bottom 51"},
           {through, "stop_length = 90 m: the payload's bottom would stop 91"},
           {profile, "ahc.water attribute current_profile = linear: runs to the seabed, so needs "
                     "ahc.water attribute water_depth > 0"},
           {fast, "ahc.water attribute current_speed = \"6\": out of range; allowed: [0, 5]"},
           {order, "must be declared after the ahc.rope instance \"rope\""}}) {
    std::printf("%s\n", e.c_str());
    EXPECT_NE(e.find(want), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace ahc::app
