// Six-DOF vessel motion in the scene (issue #16): the kinematic drive against the core's rigid
// transform, the remote heave of an MRU away from the crane tip, the payload's pendulum, and the
// refusals.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "plugin/config.h"
#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/app/roles.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/core/rope/cable.h"
#include "src/core/sea/vessel_motion.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kScene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
const std::string kTable = std::string(AHC_SOURCE_DIR) + "/models/rao/supply_vessel.csv";
const std::string kFullScale = std::string(AHC_SOURCE_DIR) + "/models/ahc_fullscale.xml";
const std::string kFullTable =
    std::string(AHC_SOURCE_DIR) + "/models/rao/construction_vessel.csv";

// A scene the tests run on both: the rig (made six-DOF by the override) and the full-scale scene.
struct SceneCase {
  const char* name;
  std::string model, table;
};
std::vector<SceneCase> Scenes() {
  return {{"rig", kScene, kTable}, {"fullscale", kFullScale, kFullTable}};
}
class BothScenes : public ::testing::TestWithParam<SceneCase> {};
using Attrs = std::vector<std::pair<std::string, std::string>>;

Attrs With(Attrs a, const Attrs& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// A table with one motion (DOF j, amp [m/m or deg/m], lag [deg]) at every period and direction.
std::string OneMotionTable(int dof, double amp, double lag) {
  const std::string path = ::testing::TempDir() + "/one_motion_" + std::to_string(dof) + ".csv";
  std::ofstream out(path);
  out << "period,direction,surge_amp,surge_phase,sway_amp,sway_phase,heave_amp,heave_phase,"
         "roll_amp,roll_phase,pitch_amp,pitch_phase,yaw_amp,yaw_phase\n";
  for (double p : {2.0, 30.0}) {
    for (int d = 0; d < 360; d += 45) {
      out << p << "," << d;
      for (int j = 0; j < kDofs; ++j) {
        out << "," << (j == dof ? amp : 0.0) << "," << (j == dof ? lag : 0.0);
      }
      out << "\n";
    }
  }
  return path;
}

// The site's world position at the reference pose (the vessel at rest).
std::array<double, 3> VesselPoint(const mjModel* m, const char* site) {
  const int s = mj_name2id(m, mjOBJ_SITE, site);
  EXPECT_GE(s, 0) << site;
  return {m->site_pos[3 * s], m->site_pos[3 * s + 1], m->site_pos[3 * s + 2]};
}

TEST_P(BothScenes, CraneTipIsTheRigidTransformOfTheSixMotions) {
  const Attrs sea = {{"motion", "six_dof"}, {"kind", "irregular"}, {"hs", "3"}, {"tp", "9"},
                     {"direction", "135"}, {"seed", "5"}, {"ramp", "5"}};
  ModelPtr model = LoadModel(GetParam().model, {{"ahc.vessel", sea}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  // The core's motion, built independently from the same keys.
  ParamSet set(SeaStateParams::Specs(), "sea.");
  for (const auto& [k, v] : sea) {
    if (set.Has(k)) set.Set(k, v);
  }
  const SeaStateParams sp = SeaStateParams::From(set);
  const SeaState sea_state(sp);
  const VesselMotion motion(sea_state, RaoTable::Read(GetParam().table, "rao_file"),
                            sp.direction);
  const std::array<double, 3> tip = VesselPoint(m, "crane_tip");
  const int cx = testing::SignalAdr(m, "crane_tip_x"), cy = testing::SignalAdr(m, "crane_tip_y"),
            cz = testing::SignalAdr(m, "crane_tip_z"), roll = testing::SignalAdr(m, "vessel_roll"),
            pitch = testing::SignalAdr(m, "vessel_pitch");
  double worst = 0, worst_angle = 0, largest = 0, largest_angle = 0;
  while (d->time < 60) {
    const double t = d->time;
    mj_step(m, d);  // the sensors read the state at t
    const VesselPose p = motion.At(t);
    const Rotation r = Rotation::FromEuler(p.q[3], p.q[4], p.q[5]);
    const std::array<double, 3> rt = r.Apply(tip);
    const double got[3] = {d->sensordata[cx], d->sensordata[cy], d->sensordata[cz]};
    for (int i = 0; i < 3; ++i) {
      const double expected = p.q[i] + rt[i] - tip[i];
      worst = std::max(worst, std::abs(got[i] - expected));
      largest = std::max(largest, std::abs(expected));
    }
    worst_angle = std::max({worst_angle, std::abs(d->sensordata[roll] - p.q[3]),
                            std::abs(d->sensordata[pitch] - p.q[4])});
    largest_angle = std::max({largest_angle, std::abs(p.q[3]), std::abs(p.q[4])});
  }
  std::printf("%s, Hs 3 m, Tp 9 s, waves toward 135 deg: crane tip moves up to %.3f m, differs "
              "from the rigid transform by %.2g m; roll/pitch up to %.2f deg, differ by %.2g "
              "rad\n", GetParam().name, largest, worst, largest_angle * 180 / kPi, worst_angle);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst, 1e-9);  // the drive is exact at the step's time
  EXPECT_LT(worst_angle, 1e-10);
  EXPECT_GT(largest, 0.3);
  EXPECT_GT(largest_angle, 1 * kPi / 180);
}

TEST(SixDof, RollOnlyBeamSeaLiftsTheCraneTipByItsLeverArm) {
  const double roll_rao = 2.0, a = 0.3, period = 9;  // deg/m, m, s
  const Attrs sea = {{"motion", "six_dof"}, {"kind", "regular"}, {"amplitude", "0.3"},
                     {"period", "9"}, {"direction", "90"}, {"ramp", "0"},
                     // ramp 0 on purpose (a clean signal): the start's jump allowed
                     {"max_acceleration", "1e6"}, {"rao_file", OneMotionTable(3, roll_rao, 0)}};
  ModelPtr model = LoadModel(kScene, {{"ahc.vessel", sea}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int cz = testing::SignalAdr(m, "crane_tip_z");
  double lo = 1e9, hi = -1e9;
  while (d->time < 3 * period) {
    mj_step(m, d);
    lo = std::min(lo, d->sensordata[cz]);
    hi = std::max(hi, d->sensordata[cz]);
  }
  const double y_tip = VesselPoint(m, "crane_tip")[1];
  const double expected = y_tip * std::sin(roll_rao * a * kPi / 180);
  std::printf("roll only, %.2f deg: crane-tip heave amplitude %.5f m, y_tip sin(roll) %.5f m\n",
              roll_rao * a, 0.5 * (hi - lo), expected);
  EXPECT_NEAR(0.5 * (hi - lo), expected, 0.01 * expected);
}

struct RemoteOutcome {
  double peak = 0, reduction = 0, swing = 0;
  int hits = 0;
};

RemoteOutcome RemoteHeaveRun(const Attrs& controller_extra) {
  const Attrs sea = {{"motion", "six_dof"}, {"kind", "regular"}, {"amplitude", "0.1"},
                     {"period", "14"}, {"direction", "90"}};
  // The MRU on the deck near midships, 20 m from the crane tip (0, 12, 18.2).
  const Attrs mru = {{"kind", "vs"},      {"heave_source", "mru"}, {"mru_delay", "0.5"},
                     {"mru_noise", "0.002"}, {"mru_x", "-4.3"},       {"mru_y", "0"},
                     {"mru_z", "2.8"},     {"mru_angle_noise", "0.0002"}};
  ModelPtr model =
      LoadModel(kScene, {{"ahc.vessel", sea}, {"ahc.controller", With(mru, controller_extra)}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  Metrics metrics(m, 150.0);
  while (d->time < 300) {
    const double t = d->time;
    mj_step(m, d);
    metrics.Add(t, d->sensordata);
  }
  const nlohmann::json j = metrics.Finish();
  return {j["payload_heave_peak"], j["heave_reduction"], j["payload_swing_max"],
          j["endstop_hits"]};
}

TEST(SixDof, RemoteHeaveFromAnMruTwentyMetresAway) {
  const RemoteOutcome on = RemoteHeaveRun({});
  const RemoteOutcome off = RemoteHeaveRun({{"remote_heave", "off"}});
  std::printf("beam sea 0.1 m / 14 s, MRU 20 m from the crane tip, 0.5 s delay + SMOPA: payload "
              "peak %.2f mm with the lever-arm transform, %.2f mm without (heave reduction %.3f "
              "vs %.3f); swing up to %.3f m\n",
              1e3 * on.peak, 1e3 * off.peak, on.reduction, off.reduction, on.swing);
  EXPECT_LE(on.peak, 10e-3);
  EXPECT_GT(off.peak, 3 * on.peak);
  EXPECT_EQ(on.hits, 0);
  // The mismatch case: the controller's crane tip 0.5 m off to port. It then compensates the
  // heave of a point 0.5 m further out, roll_amplitude x 0.5 m more than the tip's (the roll RAO
  // at 14 s in beam seas, times the 0.1 m wave).
  const RaoTable table = RaoTable::Read(kTable, "rao_file");
  const double roll = std::abs(table.At(14, kPi / 2)[3]) * 0.1;
  const double extra = 0.5 * std::sin(roll);
  const RemoteOutcome mismatch = RemoteHeaveRun({{"lever_arm_error_y", "0.5"}});
  std::printf("  lever arm 0.5 m off: payload peak %.2f mm (roll %.3f deg: %.2f mm more heave "
              "at the wrong point), reduction %.3f\n", 1e3 * mismatch.peak, roll * 180 / kPi,
              1e3 * extra, mismatch.reduction);
  EXPECT_LE(mismatch.peak, on.peak + 1.5 * extra);
  EXPECT_GT(mismatch.peak, on.peak + 0.5 * extra);
  EXPECT_EQ(mismatch.hits, 0);
}

// Still water; the payload pushed sideways at rest, compensation off (the rod held). The period
// of the pendulum from where the rope leaves the sheave to the payload's centre, the rope
// stretched by its static tension. Both scenes end the sheave's wrap at the exit point (site
// sheave_exit), so the payload swings about it both along and across the sheave.
TEST_P(BothScenes, PayloadSwingsWithThePendulumPeriodOfItsRope) {
  for (int axis : {0, 1}) {
    ModelPtr model = LoadModel(GetParam().model, {{"ahc.vessel", {{"motion", "heave"},
                                                                  {"kind", "regular"},
                                                                  {"amplitude", "0"}}},
                                                  {"ahc.controller", {{"kind", "off"}}}});
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    const int body = mj_name2id(m, mjOBJ_BODY, "payload");
    const int qv = m->jnt_dofadr[m->body_jntadr[body]];
    d->qvel[qv + axis] = 0.02;  // [m/s]: a few cm of swing
    const int adr = testing::SignalAdr(m, axis == 0 ? "payload_x" : "payload_y");
    const int ten = testing::SignalAdr(m, "cable_tension");
    std::vector<double> up;  // upward zero crossings
    double prev = 0, tension = 0;
    long n = 0;
    while (d->time < 80) {
      mj_step(m, d);
      const double v = d->sensordata[adr];
      if (prev < 0 && v >= 0) up.push_back(d->time - v / (v - prev) * m->opt.timestep);
      prev = v;
      tension += d->sensordata[ten];
      ++n;
    }
    tension /= n;
    ASSERT_GE(up.size(), 8u);
    const double period = (up.back() - up.front()) / (up.size() - 1);
    // The pivot: the exit site.
    const int hook = mj_name2id(m, mjOBJ_SITE, "hook");
    const int exit = mj_name2id(m, mjOBJ_SITE, "sheave_exit");
    const double pivot_z = m->site_pos[3 * exit + 2];
    const double hook_z = m->body_pos[3 * body + 2] + m->site_pos[3 * hook + 2];
    const double ea = plugin::ReadConfig(m, FirstInstance(m, "ahc.cable"), RopeParams::Specs(),
                                         "ahc.cable").Real("ea");
    const double rope = (pivot_z - hook_z) * (1 + tension / ea);
    // The rope (length l) and the payload hung at h above its centre, radius of gyration k about
    // the swing's axis: the lower mode of the double pendulum, per unit mass
    //   M = [l^2, l h; l h, h^2 + k^2],  K = g [l, 0; 0, h],  det(K - omega^2 M) = 0,
    // is a simple pendulum of length L (L = l + h for a point mass).
    const double l = rope, h = m->site_pos[3 * hook + 2];
    const double k2 = m->body_inertia[3 * body + (axis == 0 ? 1 : 0)] / m->body_mass[body];
    const double a = l * l * k2, b = -(l * (h * h + k2) + h * l * l), c = l * h;
    // a mu^2 + b mu + c = 0 in mu = omega^2 / g (the expansion of the determinant).
    const double mu = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
    const double L = 1 / mu;
    const double expected = 2 * kPi * std::sqrt(L / 9.81);
    const double simple = 2 * kPi * std::sqrt((l + h) / 9.81);
    std::printf("%s, swing along %c: period %.4f s; 2 pi sqrt(L/g) with L = %.4f m (rope %.4f m "
                "stretched, payload's inertia): %.4f s (%+.2f %%); as a point mass %.4f s\n",
                GetParam().name, "xy"[axis], period, L, rope, expected,
                100 * (period / expected - 1), simple);
    EXPECT_NEAR(period, expected, 0.01 * expected) << "axis " << axis;
  }
}

TEST_P(BothScenes, RunsAreBitIdenticalOnResetAndInParallel) {
  ModelPtr model = LoadModel(
      GetParam().model,
      {{"ahc.vessel", {{"motion", "six_dof"}, {"kind", "irregular"}, {"hs", "2"},
                       {"direction", "150"}}},
       {"ahc.controller", {{"heave_source", "mru"}, {"mru_x", "-4.3"}, {"mru_z", "2.8"},
                           {"mru_noise", "0.002"}, {"mru_angle_noise", "0.0002"}}}});
  bool identical = false;
  testing::ResetAndParallel(model.get(), 3000, &identical);
  EXPECT_TRUE(identical);
}

INSTANTIATE_TEST_SUITE_P(SixDof, BothScenes, ::testing::ValuesIn(Scenes()),
                         [](const auto& info) { return std::string(info.param.name); });

// The full-scale scene's acceptance: in range (Hs 2.5 m, Tp 9 s) through the MRU at midships and
// its 38 m lever arm; over range (Hs 5 m in beam seas) its bounds held as the rig's are.
nlohmann::json FullScaleRun(const std::vector<std::string>& sets) {
  const Scenario s = LoadScenario(std::string(AHC_SOURCE_DIR) + "/models/scenarios/fullscale.yaml",
                                  sets);
  const std::string out = std::string(AHC_BINARY_DIR) + "/test_out/fullscale_" +
                          std::to_string(std::hash<std::string>{}(::testing::UnitTest::GetInstance()
                                                                      ->current_test_info()
                                                                      ->name()));
  return RunScenario(s, out, RunOptions::DataOnly()).metrics;
}

void PrintRun(const char* what, const nlohmann::json& j) {
  std::printf("%s: reduction %.4f, payload peak %.3f m, swing %.3f m, x in [%.3f, %.3f] m "
              "(bound %.2f), v in [%.3f, %.3f] m/s (bound %.2f), a100 %.2f m/s^2 (bound %.2f, "
              "%.1f s beyond), hits %d, slack %d\n", what, j["heave_reduction"].get<double>(),
              j["payload_heave_peak"].get<double>(), j["payload_swing_max"].get<double>(),
              j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>(),
              j["position_bound"].get<double>(), j["piston_velocity_min"].get<double>(),
              j["piston_velocity_max"].get<double>(), j["velocity_bound"].get<double>(),
              j["piston_acceleration_max"].get<double>(), j["acceleration_bound"].get<double>(),
              j["time_beyond_acceleration_bound"].get<double>(), j["endstop_hits"].get<int>(),
              j["slack_events"].get<int>());
}

TEST(FullScale, InRangeThroughTheMruReducesTheHeaveByNinetyPercent) {
  const nlohmann::json j = FullScaleRun({"render.enabled=false"});
  PrintRun("full scale, Hs 2.5 m, Tp 9 s, toward 120 deg, MRU at midships", j);
  EXPECT_GE(j["heave_reduction"].get<double>(), 0.9);
  EXPECT_EQ(j["endstop_hits"], 0);
  EXPECT_EQ(j["slack_events"], 0);
  EXPECT_EQ(j["fault"], "none");
  EXPECT_LT(j["piston_position_max"].get<double>(), j["position_bound"].get<double>());
}

TEST(FullScale, OverRangeHoldsTheBoundsAsTheRigDoes) {
  // Tp 9 s, and Tp 11 s, where the rod sticks in the start-up hold before it slips.
  for (const char* tp : {"9", "11"}) {
    const nlohmann::json j = FullScaleRun(
        {"render.enabled=false", "sea.hs=5", "sea.direction=90", std::string("sea.tp=") + tp});
    PrintRun((std::string("full scale, Hs 5 m, Tp ") + tp + " s, beam seas, MRU at midships")
                 .c_str(), j);
    // Over range: the velocity bound rides, the payload keeps part of the heave.
    EXPECT_LT(j["heave_reduction"].get<double>(), 0.95) << tp;
    EXPECT_EQ(j["endstop_hits"], 0) << tp;
    EXPECT_EQ(j["fault"], "none") << tp;
    const double x = j["position_bound"], v = j["velocity_bound"], a = j["acceleration_bound"];
    EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * x) << tp;
    EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * x) << tp;
    EXPECT_LE(std::abs(j["piston_velocity_min"].get<double>()), 1.05 * v) << tp;
    EXPECT_LE(std::abs(j["piston_velocity_max"].get<double>()), 1.05 * v) << tp;
    EXPECT_GE(std::max(std::abs(j["piston_velocity_min"].get<double>()),
                       j["piston_velocity_max"].get<double>()), 0.9 * v) << tp;
    EXPECT_LE(j["piston_acceleration_max"].get<double>(), 1.1 * a) << tp;  // 100 ms, from t = 0
  }
}


std::string LoadError(const Attrs& vessel, const Attrs& controller = {}) {
  try {
    LoadModel(kScene, {{"ahc.vessel", vessel}, {"ahc.controller", controller}});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SixDof, BadInputIsRefusedByName) {
  auto refused = [](const std::string& e, const std::string& part) {
    EXPECT_NE(e.find(part), std::string::npos) << "message: " << e;
  };
  const Attrs six = {{"motion", "six_dof"}};
  // The MRU outside the vessel (20 m above the deck); not checked where the controller takes
  // the true heave.
  refused(LoadError(six, {{"heave_source", "mru"}, {"mru_z", "23"}}),
          "mru_x, mru_y, mru_z = (0, 0, 23) m: outside the vessel");
  EXPECT_EQ(LoadError(six, {{"heave_source", "joint"}, {"mru_z", "23"}}), "");
  // An RAO table with a missing period, a direction out of range, a negative amplitude.
  const std::string dir = ::testing::TempDir();
  const std::string table = OneMotionTable(2, 1.0, 0);
  std::ifstream in(table);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto write = [&](const std::string& name, int line, const std::string& replacement) {
    std::vector<std::string> copy = lines;
    copy[line] = replacement;
    std::ofstream out(dir + "/" + name);
    for (const std::string& l : copy) {
      if (!l.empty()) out << l << "\n";
    }
    return dir + "/" + name;
  };
  refused(LoadError(With(six, {{"rao_file", write("missing.csv", 3, "")}})),
          "no row for period 2 s at direction 90 deg");
  const std::string direction = write("direction.csv", 3, "2,400,0,0,0,0,1,0,0,0,0,0,0,0");
  refused(LoadError(With(six, {{"rao_file", direction}})),
          "direction = 400 deg: out of range; allowed: [0, 360) deg");
  const std::string negative = write("negative.csv", 3, "2,90,0,0,0,0,-1,0,0,0,0,0,0,0");
  refused(LoadError(With(six, {{"rao_file", negative}})), "heave_amp = -1 m/m: out of range");
  refused(LoadError(With(six, {{"rao_file", dir + "/none.csv"}})), "none.csv");
  // A file sea gives heave only.
  const std::string record = dir + "/heave.csv";
  {
    std::ofstream out(record);
    out << "t,z\n";
    for (int k = 0; k <= 100; ++k) out << k << "," << 0.1 * std::sin(0.7 * k) << "\n";
  }
  refused(LoadError(With(six, {{"kind", "file"}, {"file", record}})), "heave only");
  // six_dof in a model whose vessel joint is a slide, loaded as it is (no scenario to free it).
  std::ifstream scene(kScene);
  std::string xml((std::istreambuf_iterator<char>(scene)), std::istreambuf_iterator<char>());
  const std::string key = "<config key=\"joint\" value=\"vessel_heave\"/>";
  xml.replace(xml.find(key), key.size(), key + "<config key=\"motion\" value=\"six_dof\"/>");
  const std::string at = "<config key=\"rao_file\" value=\"";
  xml.replace(xml.find(at) + at.size(), std::string("rao/supply_vessel.csv").size(), kTable);
  refused(testing::XmlLoadError(xml), "motion = six_dof: joint \"vessel_heave\" is a slide joint");
}

}  // namespace
}  // namespace ahc::app
