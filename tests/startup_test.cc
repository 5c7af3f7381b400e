// The compensator's promise from t = 0: start-up, reset, every shipped scenario (issue: the
// compensator keeps its promise everywhere).
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plugin/config.h"
#include "src/app/roles.h"
#include "src/core/control/controller.h"
#include <mujoco/mujoco.h>

#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(AHC_SOURCE_DIR) + "/models/scenarios/";

// qpos, sensordata and plugin_state after each step.
std::vector<double> Trajectory(const mjModel* m, mjData* d, int steps) {
  return ahc::testing::Trajectory(m, d, steps, /*plugin_state=*/true);
}

ModelPtr ScenarioModel(const std::string& file, const std::vector<std::string>& sets = {}) {
  const Scenario s = LoadScenario(kScenarios + file, sets);
  return LoadModel(s.model, ScenarioOverrides(s));
}

int SensorAdr(const mjModel* m, const char* name) {
  return ahc::testing::SignalAdr(m, name);
}

// mj_resetData re-initializes every plugin's state: a rerun after it repeats the first run bit
// for bit, through the MRU delay line, SMOPA's identifications (30 s, 40 s) and the planner.
TEST(Startup, ResetThenRerunIsBitIdenticalThroughTheMruAndSmopa) {
  ModelPtr model = ScenarioModel("mru.yaml");
  const mjModel* m = model.get();
  DataPtr d(mj_makeData(m));
  const std::vector<double> first = Trajectory(m, d.get(), 45000);
  mj_resetData(m, d.get());
  const std::vector<double> second = Trajectory(m, d.get(), 45000);
  ASSERT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second);
  // And a fresh mjData gives the same again.
  DataPtr e(mj_makeData(m));
  EXPECT_TRUE(Trajectory(m, e.get(), 45000) == first);
}

// The first 40 s of mru.yaml, sample by sample: before SMOPA locks on (30 s) the controller holds
// the rod near mid-stroke, then fades compensation in; the rod never leaves its bounds.
TEST(Startup, MruScenarioFirstFortySecondsSampleBySample) {
  for (const char* prediction : {"on", "off"}) {
    ModelPtr model = ScenarioModel("mru.yaml", {std::string("controller.prediction=") +
                                                prediction});
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    const int x = SensorAdr(m, "piston_pos"), v = SensorAdr(m, "piston_vel");
    const int pred = SensorAdr(m, "heave_pred"), tip = SensorAdr(m, "crane_tip_z");
    double x_max = 0, v_max = 0, pred_max = 0, tip_max = 0;
    for (int i = 0; i < 40000; ++i) {
      mj_step(m, d);
      ASSERT_NO_THROW(CheckSimulationWarnings(m, d, d->time));
      x_max = std::max(x_max, std::abs(d->sensordata[x]));
      v_max = std::max(v_max, std::abs(d->sensordata[v]));
      pred_max = std::max(pred_max, std::abs(d->sensordata[pred]));
      tip_max = std::max(tip_max, std::abs(d->sensordata[tip]));
      ASSERT_LE(std::abs(d->sensordata[x]), 1.04 * 0.12) << "t = " << d->time;
      ASSERT_LE(std::abs(d->sensordata[v]), 1.05 * 0.09) << "t = " << d->time;
      ASSERT_TRUE(std::isfinite(d->sensordata[pred])) << "t = " << d->time;
    }
    std::printf("mru.yaml, prediction %s, first 40 s: max |x| %.4f m, |v| %.4f m/s, "
                "|heave_pred| %.4f m (true crane tip %.4f m)\n",
                prediction, x_max, v_max, pred_max, tip_max);
    // The prediction stays within what the measured heave makes plausible.
    EXPECT_LE(pred_max, 1.5 * tip_max + 0.01);
  }
}

// Every shipped scenario that runs the compensator (endstop.yaml's point is to hit the stops),
// with settle 0: max |x| <= 1.04 x the scene's bound and no end-stop hit, from t = 0.
class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, HoldsTheBoundsFromTimeZero) {
  const std::string out = std::string(AHC_BINARY_DIR) + "/test_out/startup_" + GetParam();
  RunOptions options;
  options.render = false;
  options.video = false;
  const Scenario s = LoadScenario(kScenarios + GetParam() + ".yaml", {"settle=0"});
  const RunResult r = RunScenario(s, out, options);
  const auto& j = r.metrics;
  std::printf("%s (settle 0): x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, a100 %.4f m/s^2, "
              "hits %d, reduction %s\n",
              GetParam().c_str(), j["piston_position_min"].get<double>(),
              j["piston_position_max"].get<double>(), j["piston_velocity_min"].get<double>(),
              j["piston_velocity_max"].get<double>(), j["piston_acceleration_max"].get<double>(),
              j["endstop_hits"].get<int>(), j["heave_reduction"].dump().c_str());
  EXPECT_EQ(j["endstop_hits"], 0);
  // The scene's own bound (the rig's 0.12 m, the full-scale scene's 1.35 m), from its controller
  // block even where the scenario switches the controller off.
  ModelPtr model = LoadModel(s.model);
  const ParamSet ctrl = plugin::ReadConfig(model.get(), FirstInstance(model.get(), "ahc.controller"),
                                           ControllerParams::Specs(), "ahc.controller");
  const double bound = std::max(-ctrl.Real("position_min"), ctrl.Real("position_max"));
  EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * bound);
  EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * bound);
}

std::vector<std::string> CompensatorScenarios() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    const std::string name = e.path().stem().string();
    if (name == "endstop" || name.rfind("_", 0) == 0) continue;
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryScenario, ::testing::ValuesIn(CompensatorScenarios()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ahc::app
