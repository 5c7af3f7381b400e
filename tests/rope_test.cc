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
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/lowering_study.h"
#include "src/app/model.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/core/winch.h"
#include "src/core/wire_rope.h"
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
