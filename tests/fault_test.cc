// Hardware faults (src/core/control/faults.h), injected through the scenario's fault.* keys: each is
// detected within its stated time from the measured signals, and the controller goes to its safe
// state without an end-stop hit. Prints the table docs/faults.md shows.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/mujoco_test_util.h"
#include "tests/test_util.h"

#include "src/app/model.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/core/control/controller.h"
#include "src/core/control/faults.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using ahc::testing::Slurp;

const std::string kScenarios = std::string(AHC_SOURCE_DIR) + "/models/scenarios/";
constexpr double kBound = 0.12, kAccelBound = 0.1, kLog = 0.01;

struct Series {
  std::vector<double> t, x, v, mode, fault;
};

Series Read(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  auto col = [&](const char* n) {
    for (size_t i = 0; i < names.size(); ++i) if (names[i] == n) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << n;
    return 0;
  };
  const int it = col("time"), ix = col("piston_pos"), iv = col("piston_vel"),
            im = col("ctrl_mode"), iff = col("fault");
  Series s;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    s.t.push_back(v[it]);
    s.x.push_back(v[ix]);
    s.v.push_back(v[iv]);
    s.mode.push_back(v[im]);
    s.fault.push_back(v[iff]);
  }
  return s;
}

struct Outcome {
  double detected = NAN;     // detection time after the fault's start [s]
  int code = 0;              // the fault detected
  double x_max = 0;          // max |x| over the whole run [m]
  double a_stop = 0;         // max |a| (100 ms) in the safe state, from 0.1 s after detection
                             // (what detection takes is the fault's) [m/s^2]
  int hits = 0;
  double final_mode = 0, final_fault = 0, final_speed = 0;
  Series series;
};

Outcome RunFault(const std::string& scenario, const std::string& kind, double t_fault,
                 double duration, std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"duration=" + FormatNumber(duration), "settle=10",
                                   "fault.kind=" + kind, "fault.time=" + FormatNumber(t_fault),
                                   "render.enabled=false"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  // One folder per case (tests run in parallel: two cases of one kind and sea must not share).
  const fs::path out = fs::temp_directory_path() /
                       ("ahc_fault_" + kind + "_" + scenario + "_t" + FormatNumber(t_fault) +
                        "_" + FormatNumber(duration));
  fs::remove_all(out);
  RunScenario(LoadScenario(kScenarios + scenario + ".yaml", sets), out.string(),
              RunOptions::DataOnly());
  const nlohmann::json m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  Outcome o;
  o.series = Read(out / "timeseries.csv");
  const Series& s = o.series;
  o.hits = m["endstop_hits"].get<int>();
  for (size_t i = 0; i < s.t.size(); ++i) {
    o.x_max = std::max(o.x_max, std::abs(s.x[i]));
    if (std::isnan(o.detected) && s.fault[i] != 0) {
      o.detected = s.t[i] - t_fault;
      o.code = static_cast<int>(s.fault[i]);
    }
  }
  const int k = static_cast<int>(std::lround(0.1 / kLog));
  auto safe = [&](size_t i) { return s.mode[i] >= kStopping && s.mode[i] <= kLocking; };
  for (size_t i = 0; i + k < s.t.size(); ++i) {
    // The stop and the hold: from 0.1 s after detection, while in the safe state.
    if (std::isnan(o.detected) || s.t[i] < t_fault + o.detected + 0.1) continue;
    if (!safe(i) || !safe(i + k)) continue;
    o.a_stop = std::max(o.a_stop, std::abs(s.v[i + k] - s.v[i]) / (s.t[i + k] - s.t[i]));
  }
  o.final_mode = s.mode.back();
  o.final_fault = s.fault.back();
  o.final_speed = std::abs(s.v.back());
  return o;
}

void Row(const char* name, const char* where, const Outcome& o) {
  std::printf("| `%s` | %s | %s | %.2f s | %.3f | %.2f | %d | %s |\n", name, where,
              FaultName(o.code).c_str(), o.detected, o.x_max / kBound, o.a_stop / kAccelBound,
              o.hits, ControllerModeName(o.final_mode).c_str());
}

// Pump trip at t = 30 s on the regular sea: the supply decays with the accumulator's 2 s time
// constant, so it crosses 0.8 p_s after tau ln((p_s - p_t) / (0.8 p_s - p_t)) = 0.453 s, declared
// fault_confirm_time (0.05 s) later; the rod stops within the acceleration bound and the blocking
// valves lock it. A stuck valve (in the over-range sea, moving) is seen by the spool's LVDT and
// locked inside the position bound; a lost tension signal is caught on its first tick by the
// force balance and the rod stops and holds.
TEST(Fault, HardwareFaultsAreDetectedAndEndInTheSafeState) {
  std::printf("| fault | sea, start | detected as | after | max \\|x\\| / bound (whole run) | "
              "max \\|a\\| / bound (safe state) | end-stop hits | mode at the end |\n"
              "|---|---|---|---|---|---|---|---|\n");
  const double ps = 21e6, pt = 0.3e6;
  const double analytic = 2.0 * std::log((ps - pt) / (0.8 * ps - pt)) + 0.05;
  const Outcome pump = RunFault("default", "pump_trip", 30, 60);
  Row("pump_trip", "regular 0.2 m / 8 s, 30 s", pump);
  EXPECT_EQ(pump.code, kSupplyLost);
  EXPECT_NEAR(pump.detected, analytic, kLog + 1e-9);
  EXPECT_EQ(pump.final_mode, kLocking);
  EXPECT_LT(pump.final_speed, 1e-3);
  EXPECT_LE(pump.a_stop, kAccelBound);
  for (const double t : {31.0, 33.0, 35.0, 37.0}) {  // moving fast, toward either bound
    const Outcome valve = RunFault("overrange", "stuck_valve", t, 50);
    const std::string where = "over range 0.4 m, " + FormatNumber(t) + " s";
    Row("stuck_valve", where.c_str(), valve);
    EXPECT_EQ(valve.code, kValveStuck);
    EXPECT_LE(valve.detected, 0.5);
    EXPECT_EQ(valve.hits, 0);
    EXPECT_LE(valve.x_max, 1.01 * kBound);
    EXPECT_LE(valve.a_stop, 1.1 * kAccelBound);
    EXPECT_EQ(valve.final_mode, kLocking);
    EXPECT_LT(valve.final_speed, 1e-3);
    const Outcome tension = RunFault("overrange", "tension_sensor", t, 50);
    Row("tension_sensor", where.c_str(), tension);
    EXPECT_EQ(tension.code, kTensionSensorLost);
    EXPECT_LE(tension.detected, kLog);
    EXPECT_EQ(tension.hits, 0);
    EXPECT_LE(tension.x_max, kBound);
    EXPECT_LE(tension.a_stop, 1.1 * kAccelBound);
    EXPECT_EQ(tension.final_mode, kHolding);
    EXPECT_LT(tension.final_speed, 2e-3);
  }
}

// MRU faults at t = 120 s through the MRU (0.5 s delay, prediction): a freeze (3 s) is declared
// after fault_freeze_time of identical samples (the first repeat counts one period), a dropout
// (6 s) at its first missing sample; the rod stops and holds (the dropout after riding through
// fault_mru_ride_through, 3 s, on SMOPA's coast), and once the MRU is healthy for 5 s
// compensation fades in again. A spike is rejected and is no fault. No end-stop hit in any.
TEST(Fault, MruFaultsStopHoldAndRecover) {
  for (const char* kind : {"mru_freeze", "mru_dropout", "mru_spike"}) {
    const bool dropout = std::string(kind) == "mru_dropout";
    const Outcome o =
        RunFault("mru", kind, 120, 170, {dropout ? "fault.duration=6" : "fault.duration=3"});
    Row(kind, dropout ? "MRU (0.5 s delay), regular, 120 s, for 6 s"
                      : "MRU (0.5 s delay), regular, 120 s", o);
    EXPECT_EQ(o.hits, 0) << kind;
    EXPECT_LE(o.x_max, kBound) << kind;
    EXPECT_EQ(o.final_fault, kNoFault) << kind;
    EXPECT_EQ(o.final_mode, kTracking) << kind;
    if (std::string(kind) == "mru_spike") {
      EXPECT_TRUE(std::isnan(o.detected)) << "a rejected spike is no fault";
      continue;
    }
    EXPECT_EQ(o.code, std::string(kind) == "mru_freeze" ? kMruFrozen : kMruLost);
    EXPECT_LE(o.detected, std::string(kind) == "mru_freeze" ? 0.5 : 0.05 + 1e-9);
    EXPECT_LE(o.a_stop, 1.1 * kAccelBound) << kind;
    // Stopped and held during the fault (a dropout from 3 s on), then tracking again.
    bool held = false;
    double stopped = NAN;
    for (size_t i = 0; i < o.series.t.size(); ++i) {
      held = held || o.series.mode[i] == kHolding;
      if (std::isnan(stopped) && o.series.mode[i] == kStopping) stopped = o.series.t[i] - 120;
    }
    EXPECT_TRUE(held) << kind;
    if (dropout) EXPECT_NEAR(stopped, 3.0, 0.05) << "rides through fault_mru_ride_through";
    else EXPECT_LE(stopped, 0.5 + 0.05) << kind;
    // Cleared fault_recovery_time (5 s) after the MRU is healthy again, not sooner: the first
    // sample after a gap spans the gap, and counts no healthy time.
    double cleared = NAN;
    for (size_t i = 0; i < o.series.t.size(); ++i) {
      if (o.series.t[i] > 120 + o.detected && o.series.fault[i] == kNoFault) {
        cleared = o.series.t[i] - (120 + (dropout ? 6.0 : 3.0));
        break;
      }
    }
    EXPECT_NEAR(cleared, 5.0, 0.1) << kind;
  }
}

// From t = 0 (start-up, the rod at rest at mid-stroke): a pump trip is declared at its analytic
// time and the rod locked where it is; a lost tension signal is caught on the first tick, before
// the law acts on it (the rod does not move); a valve stuck centred holds the rod where it is and
// is declared once the law commands it open, as the sea ramps in.
TEST(Fault, FromTimeZeroTheRodStaysPut) {
  for (const char* kind : {"pump_trip", "tension_sensor", "stuck_valve"}) {
    const Outcome o = RunFault("default", kind, 0, 20);
    Row(kind, "regular 0.2 m / 8 s, 0 s", o);
    EXPECT_EQ(o.hits, 0) << kind;
    EXPECT_LT(o.x_max, 1e-3) << kind;
    EXPECT_FALSE(std::isnan(o.detected)) << kind;
    if (std::string(kind) == "tension_sensor") EXPECT_LE(o.detected, kLog) << kind;
    // tau ln((p_s - p_t) / (0.8 p_s - p_t)) + fault_confirm_time = 0.503 s.
    if (std::string(kind) == "pump_trip") EXPECT_LE(o.detected, 0.51) << kind;
  }
}

// With detection off the same lost tension signal drives the rod into its end stop: the safe state
// is what keeps it off (the test can fail).
TEST(Fault, WithoutDetectionALostTensionSignalHitsTheStop) {
  const Outcome o = RunFault("default", "tension_sensor", 30, 45);
  EXPECT_EQ(o.hits, 0);
  const fs::path out = fs::temp_directory_path() / "ahc_fault_off";
  fs::remove_all(out);
  const std::string model = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
  std::string xml = Slurp(model);
  xml.replace(xml.find("<config key=\"k1\" value=\"4\"/>"), 28,
              "<config key=\"k1\" value=\"4\"/><config key=\"fault_detection\" value=\"off\"/>");
  const fs::path edited = fs::temp_directory_path() / "ahc_fault_off.xml";
  std::ofstream(edited) << xml;
  RunScenario(LoadScenario(kScenarios + "default.yaml",
                           {"model=" + edited.string(), "duration=45", "settle=10",
                            "fault.kind=tension_sensor", "fault.time=30",
                            "render.enabled=false"}),
              out.string(), RunOptions::DataOnly());
  const nlohmann::json m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  std::printf("tension signal lost at 30 s, detection off: %d end-stop hits\n",
              m["endstop_hits"].get<int>());
  EXPECT_GT(m["endstop_hits"].get<int>(), 0);
}

// A latched fault is state like any other: mj_resetData clears it, a rerun after reset and two
// mjData stepped in parallel repeat the first run bit for bit (pump trip at 0.5 s, through the
// lock; an MRU dropout through the stop and the recovery).
TEST(Fault, ResetClearsALatchedFaultAndRerunsBitIdentically) {
  const std::string scene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
  ModelPtr pump = LoadModel(scene, {{"ahc.cylinder", {{"fault", "pump_trip"},
                                                      {"fault_time", "0.5"}}}});
  bool identical = false;
  std::vector<double> last;
  ahc::testing::ResetAndParallel(pump.get(), 3000, &identical, &last);
  EXPECT_TRUE(identical);
  EXPECT_EQ(last[ahc::testing::SignalAdr(pump.get(), "fault")], kSupplyLost);
  ModelPtr mru = LoadModel(scene, {{"ahc.controller", {{"heave_source", "mru"},
                                                       {"mru_fault", "dropout"},
                                                       {"mru_fault_time", "0.5"},
                                                       {"mru_fault_duration", "0.5"},
                                                       {"fault_recovery_time", "1"},
                                                       {"prediction", "off"}}}});
  ahc::testing::ResetAndParallel(mru.get(), 4000, &identical, &last);
  EXPECT_TRUE(identical);
  EXPECT_EQ(last[ahc::testing::SignalAdr(mru.get(), "fault")], kNoFault);  // recovered
}

}  // namespace
}  // namespace ahc::app

namespace ahc::app {
namespace {

// A plant the nominal model misses (issue #37): a 0.08 m rod in the plant against the
// controller's nominal 0.063 m (the annulus 59 % smaller). The force balance's error grows with
// the annulus pressure, which is no lost tension sensor: no false fault. Without its valve-gain
// estimate the law cannot hold this plant in the regular sea (the rod passes its bound): control
// lost, and the blocking valves lock the rod before the end stop: no hit. With it (the default)
// the estimate takes up the annulus' flow error and the law holds the plant; a 0.07 m rod too.
TEST(Fault, AMismatchIsNoLostSensorAndControlLostLocksBeforeTheStop) {
  const fs::path dir = fs::temp_directory_path() / "ahc_fault_mismatch";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(fs::path(AHC_SOURCE_DIR) / "models" / "rao", dir / "rao");
  const std::pair<const char*, const char*> cases[] = {{"0.08", "off"}, {"0.08", "on"},
                                                        {"0.07", "on"}};
  for (const auto& [rod, adapt] : cases) {
    std::string xml = Slurp(std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml");
    auto replace = [&](const std::string& from, const std::string& to) {
      ASSERT_NE(xml.find(from), std::string::npos) << from;
      xml.replace(xml.find(from), from.size(), to);
    };
    replace("<config key=\"rod_diameter\" value=\"0.063\"/>",
            std::string("<config key=\"rod_diameter\" value=\"") + rod + "\"/>");
    replace("<config key=\"kind\" value=\"vs\"/>",
            "<config key=\"kind\" value=\"vs\"/><config key=\"nominal_rod_diameter\" "
            "value=\"0.063\"/><config key=\"valve_gain_adapt\" value=\"" +
                std::string(adapt) + "\"/>");
    std::ofstream(dir / "rod.xml") << xml;
    std::ofstream(dir / "rod.yaml") << "model: rod.xml\nduration: 60\nsettle: 20\n";
    const nlohmann::json j = RunScenario(LoadScenario((dir / "rod.yaml").string(), {}),
                                         (dir / "out").string(), RunOptions::DataOnly())
                                 .metrics;
    const double x = std::max(-j["piston_position_min"].get<double>(),
                              j["piston_position_max"].get<double>());
    std::printf("plant rod %s m, nominal 0.063 m, valve-gain estimate %s: fault %s at %s s, |x| "
                "max %.4f m (bound 0.12, stop 0.15), hits %d, reduction %.4f\n", rod, adapt,
                j["fault"].get<std::string>().c_str(), j["fault_detected_time"].dump().c_str(),
                x, j["endstop_hits"].get<int>(), j["heave_reduction"].get<double>());
    EXPECT_EQ(j["endstop_hits"].get<int>(), 0) << rod;
    EXPECT_NE(j["fault"], "tension sensor lost") << rod;
    if (std::string(adapt) == "off") {
      EXPECT_EQ(j["fault"], "control lost");
      EXPECT_LT(x, 0.15);
    } else {
      EXPECT_EQ(j["fault"], "none");
      EXPECT_LE(x, kBound);
      EXPECT_GT(j["heave_reduction"].get<double>(), 0.9);
    }
  }
}

}  // namespace
}  // namespace ahc::app
