// Plugin and scene tests: the plugins inside MuJoCo, against the core and against physics.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "tests/mujoco_test_util.h"
#include "tests/test_util.h"

#include "src/app/model.h"
#include "src/core/base/params.h"
#include "src/core/sea/sea_state.h"

namespace ahc::app {
namespace {

const std::string kScene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";

ModelPtr Scene(std::vector<std::pair<std::string, std::string>> sea = {}) {
  return LoadModel(kScene, {{"ahc.vessel", sea}});
}

double Sensor(const mjModel* m, const mjData* d, const char* name) {
  return d->sensordata[ahc::testing::SignalAdr(m, name)];
}

std::string ReadScene() {
  std::ifstream in(kScene);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using ahc::testing::XmlLoadError;

// The scene with one config value replaced.
std::string LoadError(const std::string& key, const std::string& value) {
  std::string xml = ReadScene();
  const std::regex re("<config key=\"" + key + "\" value=\"[^\"]*\"/>");
  EXPECT_TRUE(std::regex_search(xml, re)) << key;
  xml = std::regex_replace(xml, re, "<config key=\"" + key + "\" value=\"" + value + "\"/>");
  return XmlLoadError(xml);
}

// The text of the <plugin plugin="NAME"> ... </plugin> block of the scene's extension.
std::string ExtensionBlock(const std::string& xml, const std::string& name) {
  const size_t a = xml.find("<plugin plugin=\"" + name + "\">");
  const size_t b = xml.find("</plugin>", a);
  EXPECT_NE(a, std::string::npos) << name;
  return xml.substr(a, b + 9 - a);
}

TEST(Scene, PulleyMoveOfXChangesRopeByTwoX) {
  ModelPtr model = Scene();
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int rod = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "rod")];
  const int cable = mj_name2id(m, mjOBJ_TENDON, "cable");
  mj_forward(m, d);
  const double l0 = d->ten_length[cable];
  for (double x : {-0.15, -0.07, 0.03, 0.12}) {
    d->qpos[rod] = x;
    mj_forward(m, d);
    EXPECT_NEAR(d->ten_length[cable] - l0, 2.0 * x, 1e-9) << x;
  }
}

TEST(Scene, CraneTipFollowsSeaStateWithinOneMillimetre) {
  ModelPtr model = Scene({{"kind", "irregular"}, {"hs", "2"}, {"tp", "8"}, {"seed", "3"}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  // Independent reference: the core's sea state built from the same parameters.
  ParamSet set(SeaStateParams::Specs(), "sea.");
  for (auto [k, v] : std::vector<std::pair<const char*, const char*>>{
           {"kind", "irregular"}, {"hs", "2"}, {"tp", "8"}, {"seed", "3"}, {"ramp", "10"}}) {
    set.Set(k, v);
  }
  const SeaState sea(SeaStateParams::From(set));
  double worst = 0, peak = 0;
  while (d->time < 60.0) {
    const double t = d->time;
    mj_step(m, d);  // sensors describe the state at t
    const double z = Sensor(m, d, "crane_tip_z");
    worst = std::max(worst, std::abs(z - sea.Heave(t).z));
    peak = std::max(peak, std::abs(z));
  }
  std::printf("crane tip vs sea state: max error %.3g m over 60 s (heave peak %.3f m)\n", worst,
              peak);
  EXPECT_GT(peak, 0.3);
  EXPECT_LT(worst, 1e-3);
}

TEST(Scene, StillSeaMeanTensionIsPayloadWeight) {
  ModelPtr model = Scene({{"amplitude", "0"}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const double weight =
      m->body_subtreemass[mj_name2id(m, mjOBJ_BODY, "payload")] * -m->opt.gravity[2];
  double sum = 0;
  long n = 0;
  while (d->time < 30.0) {
    mj_step(m, d);
    if (d->time > 10.0) sum += Sensor(m, d, "cable_tension"), ++n;
  }
  const double mean = sum / n;
  std::printf("still sea: mean tension %.2f N, payload weight %.2f N (%.4f%%)\n", mean, weight,
              100 * (mean / weight - 1));
  EXPECT_NEAR(mean, weight, 0.01 * weight);
  EXPECT_NEAR(Sensor(m, d, "payload_z"), -0.0, 5e-3);  // hangs where the scene put it
}

TEST(Scene, BadPluginConfigIsRefusedWithTheAttributeNamed) {
  EXPECT_EQ(LoadError("ea", "4e7"), "");
  const std::string malformed = LoadError("ea", "2.0x");
  EXPECT_NE(malformed.find("ahc.cable attribute ea = \"2.0x\": not a number"), std::string::npos)
      << malformed;
  const std::string range = LoadError("damping", "-5");
  EXPECT_NE(range.find("damping = \"-5\": out of range"), std::string::npos) << range;
  const std::string period = LoadError("period", "8 s");
  EXPECT_NE(period.find("ahc.vessel attribute period = \"8 s\""), std::string::npos) << period;
  const std::string joint = LoadError("joint", "no_such_joint");
  EXPECT_NE(joint.find("no_such_joint"), std::string::npos) << joint;
  const std::string kind = LoadError("kind", "storm");
  EXPECT_NE(kind.find("one of regular|irregular|file"), std::string::npos) << kind;
}

TEST(Scene, UnknownPluginAttributeIsRefused) {
  LoadPlugins();
  std::string xml = ReadScene();
  xml = std::regex_replace(xml, std::regex("<config key=\"ea\""),
                           "<config key=\"stiffnes\" value=\"1\"/><config key=\"ea\"");
  char error[2048] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  std::string msg = error;
  if (spec) {
    mjModel* m = mj_compile(spec, nullptr);
    if (!m) msg = mjs_getError(spec);
    mj_deleteModel(m);
    mj_deleteSpec(spec);
  }
  EXPECT_NE(msg.find("stiffnes"), std::string::npos) << msg;
}

using ahc::testing::Trajectory;

// MuJoCo advances plugins in declaration order; the controller reads the pressures its cylinder
// has just advanced, so it must come after it. Declared before, or named by no cylinder, it is
// refused by name.
TEST(Scene, ControllerOutOfOrderOrUnusedIsRefused) {
  const std::string xml = ReadScene();
  const std::string cyl = ExtensionBlock(xml, "ahc.cylinder");
  const std::string ctl = ExtensionBlock(xml, "ahc.controller");
  std::string swapped = xml;
  swapped.replace(swapped.find(ctl), ctl.size(), "");
  swapped.replace(swapped.find(cyl), cyl.size(), ctl + "\n" + cyl);
  const std::string before = XmlLoadError(swapped);
  std::printf("declared before its cylinder: %s\n", before.c_str());
  EXPECT_NE(before.find("must be declared after the ahc.cylinder"), std::string::npos) << before;
  std::string unused = std::regex_replace(xml, std::regex("<config key=\"controller\" value=\"controller\"/>"), "");
  const std::string orphan = XmlLoadError(unused);
  std::printf("named by no cylinder: %s\n", orphan.c_str());
  EXPECT_NE(orphan.find("no ahc.cylinder names it"), std::string::npos) << orphan;
}

// The one cylinder sensor computes the forces from its own copy of the plant model, at the
// velocity stage; the actuator computes its force at the actuation stage. They agree:
// actuator_force = cylinder_force - friction_force, on a moving rod, to rounding.
TEST(Scene, CylinderSensorAgreesWithTheActuator) {
  ModelPtr model = Scene({{"amplitude", "0.5"}, {"ramp", "2"}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int act = mj_name2id(m, mjOBJ_ACTUATOR, "cylinder");
  double worst = 0, moving = 0;
  while (d->time < 10) {
    mj_step(m, d);
    mj_forward(m, d);  // sensors and actuator force of the same state
    const double f = Sensor(m, d, "cylinder_force") - Sensor(m, d, "friction_force");
    worst = std::max(worst, std::abs(f - d->actuator_force[act]));
    moving = std::max(moving, std::abs(Sensor(m, d, "piston_vel")));
  }
  std::printf("|cylinder_force - friction_force - actuator_force| <= %.3g N, rod up to %.3f m/s\n",
              worst, moving);
  EXPECT_GT(moving, 0.02);
  EXPECT_LT(worst, 1e-6);
}

TEST(Scene, ParallelDataMatchSequential) {
  ModelPtr model = Scene({{"kind", "irregular"}, {"hs", "2"}});
  const mjModel* m = model.get();
  const int steps = 4000;
  std::vector<double> seq_a, seq_b, par_a, par_b;
  {
    DataPtr a(mj_makeData(m)), b(mj_makeData(m));
    seq_a = Trajectory(m, a.get(), steps);
    seq_b = Trajectory(m, b.get(), steps);
  }
  {
    DataPtr a(mj_makeData(m)), b(mj_makeData(m));
    std::thread ta([&] { par_a = Trajectory(m, a.get(), steps); });
    std::thread tb([&] { par_b = Trajectory(m, b.get(), steps); });
    ta.join();
    tb.join();
  }
  EXPECT_EQ(seq_a, seq_b);
  EXPECT_EQ(seq_a, par_a);
  EXPECT_EQ(seq_a, par_b);
}

TEST(Scene, CopiedDataStepsIdentically) {
  ModelPtr model = Scene({{"kind", "irregular"}, {"hs", "2"}});
  const mjModel* m = model.get();
  DataPtr a(mj_makeData(m));
  Trajectory(m, a.get(), 1500);
  DataPtr b(mj_copyData(nullptr, m, a.get()));
  EXPECT_EQ(Trajectory(m, a.get(), 1500), Trajectory(m, b.get(), 1500));
}

// Through the MRU and SMOPA (whose identifications at 30 s and 40 s run Levenberg-Marquardt on
// each mjData's own working copy, state in plugin_state): parallel = sequential, copy = original.
ModelPtr MruScene() {
  return LoadModel(kScene, {{"ahc.vessel", {{"kind", "irregular"}, {"hs", "2"}}},
                            {"ahc.controller", {{"heave_source", "mru"}, {"mru_delay", "0.5"},
                                                {"mru_noise", "0.002"}}}});
}

TEST(Scene, ParallelDataMatchSequentialThroughTheMru) {
  ModelPtr model = MruScene();
  const mjModel* m = model.get();
  const int steps = 45000;
  std::vector<double> seq, par_a, par_b;
  {
    DataPtr a(mj_makeData(m));
    seq = Trajectory(m, a.get(), steps);
  }
  {
    DataPtr a(mj_makeData(m)), b(mj_makeData(m));
    std::thread ta([&] { par_a = Trajectory(m, a.get(), steps); });
    std::thread tb([&] { par_b = Trajectory(m, b.get(), steps); });
    ta.join();
    tb.join();
  }
  EXPECT_EQ(seq, par_a);
  EXPECT_EQ(seq, par_b);
}

TEST(Scene, CopiedDataStepsIdenticallyThroughTheMru) {
  ModelPtr model = MruScene();
  const mjModel* m = model.get();
  DataPtr a(mj_makeData(m));
  Trajectory(m, a.get(), 35000);
  DataPtr b(mj_copyData(nullptr, m, a.get()));
  EXPECT_EQ(Trajectory(m, a.get(), 10000), Trajectory(m, b.get(), 10000));
}


// payload.mass alone: the rope length, holding pressure and nominal mass follow; a payload the
// cylinder cannot hold is refused with its capacity; a hand-typed rope length that does not hold
// the payload is refused with the derived one.
// The model timestep against the stiffest explicit springs: the rope on the moving pulley and the
// payload (ahc.cable, 103 rad/s): 10 ms is refused with its limit (7.25 ms); the rod on its oil
// columns (ahc.cylinder, 340 rad/s) refuses 5 ms; 2 ms loads. In the deep scene a stiff rope cut
// into short segments is refused on the payload.
TEST(Scene, TimestepAboveTheRopesStabilityLimitIsRefused) {
  const std::string xml = ahc::testing::Slurp(kScene);
  auto with_dt = [&](const char* dt, const char* control_period) {
    std::string x = xml;
    x.replace(x.find("timestep=\"0.001\""), 17, std::string("timestep=\"") + dt + "\"");
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("ahc_dt_" + std::string(dt) + ".xml")).string();
    std::ofstream(path) << x;
    return LoadModel(path, {{"ahc.controller", {{"control_period", control_period}}}});
  };
  const std::string e = ahc::testing::ErrorOf([&] { with_dt("0.01", "0.01"); });
  std::printf("10 ms: %s\n", e.c_str());
  EXPECT_NE(e.find("<option timestep> = 0.01 s is too large for ahc.cable's rope"),
            std::string::npos) << e;
  EXPECT_NE(e.find("allowed: timestep <= 0.00725 s"), std::string::npos) << e;
  // The plugin's message alone, once and whole: not MuJoCo's generic "plugin->init failed"
  // line, nor its truncated second copy.
  EXPECT_EQ(e.find("plugin->init failed"), std::string::npos) << e;
  EXPECT_EQ(e.find("is too large"), e.rfind("is too large")) << e;
  // 5 ms passes the rope (limit 7.25 ms) but not the rod on its oil columns (4.62e7 N/m on
  // 400 kg, 340 rad/s: 2.94 ms allowed); 2 ms loads.
  const std::string oil = ahc::testing::ErrorOf([&] { with_dt("0.005", "0.005"); });
  EXPECT_NE(oil.find("\"cylinder\"'s oil columns (beta A^2 / V on the rod): 4.62e+07 N/m on an "
                     "effective mass of 400 kg"), std::string::npos) << oil;
  EXPECT_NE(oil.find("allowed: timestep <= 0.00294 s"), std::string::npos) << oil;
  EXPECT_NO_THROW(with_dt("0.002", "0.002"));
  const std::string deep = std::string(AHC_SOURCE_DIR) + "/models/deep_scene.xml";
  const std::string r = ahc::testing::ErrorOf(
      [&] { LoadModel(deep, {{"ahc.rope", {{"segments", "1000"}, {"ea", "1e10"},
                                           {"max_ratio", "1e9"}}}}); });
  std::printf("deep, 1000 segments of a 1e10 N rope: %s\n", r.c_str());
  EXPECT_NE(r.find("ahc.rope's bottom segment (EA / 1.001 m) on the hook body"),
            std::string::npos) << r;
  EXPECT_NE(r.find("Use fewer segments (rope.segments)"), std::string::npos) << r;
}

TEST(Scene, PayloadTheCylinderCannotHoldIsRefusedWithItsCapacity) {
  const std::string e =
      ahc::testing::ErrorOf([] { LoadModel(kScene, {{kPayloadOverride, {{"mass", "10000"}}}}); });
  std::printf("10 t: %s\n", e.c_str());
  EXPECT_NE(e.find("it can hold a payload of at most 5496 kg (this one is 10000 kg)"),
            std::string::npos) << e;
  EXPECT_NE(e.find("relief_pressure >="), std::string::npos) << e;
}

TEST(Scene, DerivedRopeAndPressureHoldAnyPayloadAtRest) {
  for (const char* mass : {"1000", "4000", "5000"}) {
    ModelPtr model = LoadModel(kScene, {{kPayloadOverride, {{"mass", mass}}},
                                        {"ahc.vessel", {{"amplitude", "0"}}}});
    const mjModel* m = model.get();
    DataPtr d(mj_makeData(m));
    const int t = ahc::testing::SignalAdr(m, "cable_tension");
    const int x = ahc::testing::SignalAdr(m, "piston_pos");
    double xmax = 0;
    for (int i = 0; i < 5000; ++i) {
      mj_step(m, d.get());
      xmax = std::max(xmax, std::abs(d->sensordata[x]));
    }
    const double weight = std::stod(mass) * 9.81;
    std::printf("payload %s kg at rest: tension %.2f N (weight %.2f N), max |x| %.2e m\n", mass,
                d->sensordata[t], weight, xmax);
    EXPECT_NEAR(d->sensordata[t], weight, 1e-3 * weight);
    EXPECT_LT(xmax, 1e-3);
  }
}

TEST(Scene, RopeLengthThatDoesNotHoldThePayloadIsRefused) {
  const std::string e = ahc::testing::ErrorOf(
      [] { LoadModel(kScene, {{"ahc.cable", {{"unstretched_length", "30"}}}}); });
  EXPECT_NE(e.find("unstretched_length' = 30 m"), std::string::npos) << e;
  EXPECT_NE(e.find("leave the attribute out to derive it"), std::string::npos) << e;
}

}  // namespace
}  // namespace ahc::app
