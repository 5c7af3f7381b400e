// Runner, scenario and renderer tests: `ahc run` end to end.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_util.h"

#include "src/app/bench_cmd.h"
#include "src/app/model.h"
#include "src/app/params_cmd.h"
#include "src/app/renderer.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
const std::string kSource = AHC_SOURCE_DIR;
const std::string kScenarios = kSource + "/models/scenarios";

using ahc::testing::ErrorOf;
using ahc::testing::Shell;
using ahc::testing::Slurp;

fs::path TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("ahc_app_test_" + name);
  fs::remove_all(p);
  return p;
}

Scenario Parse(const std::string& yaml, std::vector<std::string> sets = {}) {
  return ParseScenario(yaml, kScenarios, sets);
}

TEST(Scenario, BadInputNamesKeyValueAndRange) {
  const std::string base = "model: ../ahc_scene.xml\n";
  const std::string hs = ErrorOf([&] { Parse(base + "sea:\n  kind: irregular\n  hs: -1\n"); });
  EXPECT_NE(hs.find("sea.hs = \"-1\": out of range; allowed: [0, 20] m"), std::string::npos)
      << hs;
  const std::string unknown = ErrorOf([&] { Parse(base + "sea:\n  heigth: 2\n"); });
  EXPECT_NE(unknown.find("sea.heigth: unknown scenario key"), std::string::npos) << unknown;
  const std::string top = ErrorOf([&] { Parse(base + "duraton: 5\n"); });
  EXPECT_NE(top.find("duraton: unknown scenario key"), std::string::npos) << top;
  const std::string missing = ErrorOf([&] { Parse("model: ../no_such_scene.xml\n"); });
  EXPECT_NE(missing.find("model = \"../no_such_scene.xml\": file not found"), std::string::npos)
      << missing;
  const std::string trailing = ErrorOf([&] { Parse(base + "duration: 2.0x\n"); });
  EXPECT_NE(trailing.find("duration = \"2.0x\": not a number"), std::string::npos) << trailing;
  const std::string set = ErrorOf([&] { Parse(base, {"sea.period=-3"}); });
  EXPECT_NE(set.find("sea.period = \"-3\": out of range"), std::string::npos) << set;
  const std::string settle = ErrorOf([&] { Parse(base + "duration: 5\nsettle: 9\n"); });
  EXPECT_NE(settle.find("settle = 9"), std::string::npos) << settle;
  const std::string flag = ErrorOf([&] { Parse(base + "render:\n  enabled: yes\n"); });
  EXPECT_NE(flag.find("render.enabled = \"yes\""), std::string::npos) << flag;
}

TEST(Scenario, EveryShippedScenarioParses) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_EQ(ErrorOf([&] { LoadScenario(e.path().string(), {}); }), "") << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(Runner, BadModelConfigLosesNothing) {
  // A malformed plugin value is refused at load, before the output folder is created.
  const fs::path out = TempDir("bad_model");
  Scenario s = Parse("model: ../ahc_scene.xml\nduration: 1\nsettle: 0\n");
  s.sea.emplace_back("amplitude", "0.2x");
  const std::string e = ErrorOf([&] { RunScenario(s, out.string(), RunOptions::DataOnly()); });
  EXPECT_NE(e.find("ahc.vessel attribute amplitude = \"0.2x\": not a number"), std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(out));
}

nlohmann::json RunRegular(const std::string& name, const std::string& extra) {
  const Scenario s = Parse("model: ../ahc_scene.xml\nduration: 60\nsettle: 20\n"
                           "sea:\n  kind: regular\n  amplitude: 0.2\n  period: 8\n" + extra);
  return RunScenario(s, TempDir(name).string(), RunOptions::DataOnly()).metrics;
}

// The rig scene with every sensor the metrics read and every plugin instance renamed, its roles
// declared in <custom> (src/app/roles.h): the same run gives the same metrics, value for value;
// without the declarations it is refused, naming the missing roles.
TEST(Runner, RenamedSceneGivesTheSameMetrics) {
  const std::string original = Slurp(kSource + "/models/ahc_scene.xml");
  std::string xml = original;
  const std::vector<std::pair<std::string, std::string>> renames = {
      {"name=\"crane_tip_z\"", "name=\"tip_heave\""},
      {"name=\"payload_z\"", "name=\"hook_heave\""},
      {"name=\"piston_pos\"", "name=\"ram_stroke\""},
      {"name=\"piston_vel\"", "name=\"ram_speed\""},
      {"name=\"cable_tension\"", "name=\"rope_load\""},
      {"value=\"cable_tension\"", "value=\"rope_load\""},
      {"<instance name=\"vessel\">", "<instance name=\"ship\">"},
      {"instance=\"vessel\"", "instance=\"ship\""},
      {"<instance name=\"cable\">", "<instance name=\"hoist\">"},
      {"instance=\"cable\"", "instance=\"hoist\""},
      {"<instance name=\"controller\">", "<instance name=\"law\">"},
      {"key=\"controller\" value=\"controller\"", "key=\"controller\" value=\"law\""},
      {"<instance name=\"cylinder\">", "<instance name=\"ram\">"},
      {"instance=\"cylinder\"", "instance=\"ram\""},
      {"<plugin name=\"cylinder\"", "<plugin name=\"ram_actuator\""},
      {"key=\"actuator\" value=\"cylinder\"", "key=\"actuator\" value=\"ram_actuator\""},
      {"name=\"cylinder_signals\"", "name=\"ram_signals\""},
  };
  for (const auto& [from, to] : renames) {
    size_t n = 0;
    for (size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at + to.size())) {
      xml.replace(at, from.size(), to);
      ++n;
    }
    ASSERT_GT(n, 0u) << from;
  }
  const fs::path dir = TempDir("renamed_scene");
  fs::create_directories(dir);
  std::ofstream(dir / "bare.xml") << xml;
  const std::string roles =
      "<custom><text name=\"ahc.role.crane_tip_z\" data=\"tip_heave\"/>"
      "<text name=\"ahc.role.payload_z\" data=\"hook_heave\"/>"
      "<text name=\"ahc.role.piston_pos\" data=\"ram_stroke\"/>"
      "<text name=\"ahc.role.piston_vel\" data=\"ram_speed\"/>"
      "<text name=\"ahc.role.cable_tension\" data=\"rope_load\"/></custom>\n</mujoco>";
  xml.replace(xml.rfind("</mujoco>"), 9, roles);
  std::ofstream(dir / "renamed.xml") << xml;

  const std::string body = "duration: 30\nsettle: 10\nsea:\n  kind: irregular\n  hs: 0.5\n"
                           "  tp: 7\n  seed: 3\n";
  auto run = [&](const std::string& model, const char* out) {
    const Scenario s = Parse("model: " + model + "\n" + body);
    return RunScenario(s, TempDir(out).string(), RunOptions::DataOnly()).metrics;
  };
  const nlohmann::json a = run("../ahc_scene.xml", "renamed_a");
  const nlohmann::json b = run((dir / "renamed.xml").string(), "renamed_b");
  int compared = 0;
  for (const auto& [key, value] : a.items()) {
    if (key == "wall_time" || key == "realtime_factor") continue;
    // A rope with mass's own metrics (ahc.rope): none for the rig's massless ahc.cable.
    const bool rope_only = key == "payload_tension_min" || key == "payload_tension_max" ||
                           key == "rope_length_final";
    // No snap in this run: no snap peak either; built in code: no scenario file, no command line.
    const bool no_snap = key == "snap_tension_max" && a["snap_events"] == 0;
    const bool not_cli = key == "command_line" || key == "scenario";
    const bool no_fault = key == "fault_detected_time" && a["fault"] == "none";
    EXPECT_EQ(value.is_null(), rope_only || no_snap || not_cli || no_fault) << key;
    EXPECT_EQ(b[key], value) << key;
    ++compared;
  }
  std::printf("renamed scene: %d metrics equal to the rig scene's (heave_reduction %.4f)\n",
              compared, b["heave_reduction"].get<double>());
  const std::string e = ErrorOf([&] { run((dir / "bare.xml").string(), "renamed_c"); });
  EXPECT_NE(e.find("no sensor for the role(s) crane_tip_z, payload_z, piston_pos, piston_vel, "
                   "cable_tension"), std::string::npos) << e;
}

TEST(Runner, RegularHeaveUncompensatedBaseline) {
  const nlohmann::json j = RunRegular("regular", "controller:\n  kind: off\n");
  const double vessel = j["vessel_heave_rms"], reduction = j["heave_reduction"];
  std::printf("regular 0.2 m / 8 s: vessel rms %.5f m (0.2/sqrt2 = %.5f), reduction %.4f\n",
              vessel, 0.2 / std::sqrt(2.0), reduction);
  EXPECT_NEAR(vessel, 0.2 / std::sqrt(2.0), 0.01 * 0.2 / std::sqrt(2.0));
  // Rod fixed: the payload follows the vessel.
  EXPECT_NEAR(reduction, 0.0, 0.02);
  EXPECT_EQ(j["endstop_hits"], 0);
  EXPECT_EQ(j["slack_events"], 0);
  EXPECT_NEAR(j["cable_tension_static"].get<double>(), 4000 * 9.81, 1e-6);
  // The payload rides the heave: tension peaks at m (g + w^2 A), so DAF - 1 = w^2 A / g (the
  // 2.5 Hz rope mode adds (w/wn)^2 ~ 0.25%).
  const double daf = j["dynamic_amplification"], expected = 0.2 * std::pow(2 * M_PI / 8, 2) / 9.81;
  std::printf("dynamic amplification %.5f, analytic 1 + w^2 A / g = %.5f\n", daf, 1 + expected);
  EXPECT_NEAR(daf - 1.0, expected, 0.02 * expected);
  for (const char* key :
       {"sim_time", "wall_time", "realtime_factor", "vessel_heave_rms", "payload_heave_rms",
        "heave_reduction", "payload_heave_peak", "piston_position_min", "piston_position_max",
        "piston_velocity_min", "piston_velocity_max", "position_bound", "velocity_bound",
        "endstop_hits", "cable_tension_min", "cable_tension_max", "cable_tension_mean",
        "cable_tension_static", "dynamic_amplification", "slack_events", "frames"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(Runner, SameSeedGivesByteIdenticalTimeseries) {
  const Scenario s = Parse("model: ../ahc_scene.xml\nduration: 20\nsettle: 5\n"
                           "sea:\n  kind: irregular\n  hs: 2\n  tp: 8\n  seed: 11\n");
  const fs::path a = TempDir("det_a"), b = TempDir("det_b");
  RunScenario(s, a.string(), RunOptions::DataOnly());
  RunScenario(s, b.string(), RunOptions::DataOnly());
  const std::string ca = Slurp(a / "timeseries.csv"), cb = Slurp(b / "timeseries.csv");
  EXPECT_GT(ca.size(), 10000u);
  EXPECT_EQ(ca, cb);
  // Every named sensor is a column, time first.
  const std::string header = ca.substr(0, ca.find('\n'));
  EXPECT_EQ(header.rfind("time,", 0), 0u) << header;
  for (const char* col :
       {"crane_tip_z", "payload_z", "piston_pos", "piston_vel", "cable_tension"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  const Scenario other = Parse("model: ../ahc_scene.xml\nduration: 20\nsettle: 5\n"
                               "sea:\n  kind: irregular\n  hs: 2\n  tp: 8\n  seed: 12\n");
  RunScenario(other, b.string(), RunOptions::DataOnly());
  EXPECT_NE(ca, Slurp(b / "timeseries.csv"));
}

TEST(Renderer, FrameShowsVesselCableAndPayload) {
  ModelPtr model = LoadModel(kSource + "/models/ahc_scene.xml");
  mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mj_forward(m, data.get());
  RenderSettings settings;
  settings.width = 320;
  settings.height = 180;
  settings.camera = "overview";
  OffscreenRenderer r(m, settings);
  const Image img = r.Render(data.get(), "time", "0.00 s");
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 180);
  ASSERT_EQ(img.rgb.size(), 320u * 180u * 3u);
  // Not blank: many distinct colours and real contrast.
  std::set<int> colours;
  int lo = 255, hi = 0;
  for (size_t i = 0; i < img.rgb.size(); i += 3) {
    colours.insert(img.rgb[i] << 16 | img.rgb[i + 1] << 8 | img.rgb[i + 2]);
    lo = std::min<int>(lo, img.rgb[i + 1]);
    hi = std::max<int>(hi, img.rgb[i + 1]);
  }
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(hi - lo, 100);
  // Segmentation: the vessel, the payload and the rope tendon each cover pixels in the frame.
  const std::vector<int> ids = r.RenderSegmentation(data.get());
  std::map<std::string, int> pixels;
  const int vessel = mj_name2id(m, mjOBJ_BODY, "vessel");
  const int payload = mj_name2id(m, mjOBJ_GEOM, "payload");
  const int cable = mj_name2id(m, mjOBJ_TENDON, "cable");
  for (int id : ids) {
    if (id <= 0 || id > r.scene().ngeom) continue;
    const mjvGeom& g = r.scene().geoms[id - 1];
    if (g.objtype == mjOBJ_GEOM && m->geom_bodyid[g.objid] == vessel) ++pixels["vessel"];
    if (g.objtype == mjOBJ_GEOM && g.objid == payload) ++pixels["payload"];
    if (g.objtype == mjOBJ_TENDON && g.objid == cable) ++pixels["cable"];
  }
  std::printf("segmentation pixels of %zu: vessel %d, payload %d, cable %d\n", ids.size(),
              pixels["vessel"],
              pixels["payload"], pixels["cable"]);
  EXPECT_GT(pixels["vessel"], 5000);
  EXPECT_GT(pixels["payload"], 100);
  EXPECT_GT(pixels["cable"], 50);
}

TEST(Runner, WritesFramesAtTheRequestedSize) {
  const Scenario s = Parse("model: ../ahc_scene.xml\nduration: 1\nsettle: 0\n"
                           "render:\n  fps: 4\n  width: 200\n  height: 120\n");
  const fs::path out = TempDir("frames");
  const RunResult r = RunScenario(s, out.string(), RunOptions::Frames());
  EXPECT_EQ(r.frames, 5);  // t = 0, 0.25, 0.5, 0.75, 1
  EXPECT_EQ(r.metrics["frames"], 5);
  const std::string png = Slurp(out / "frames" / "frame_00004.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](size_t at) {
    return (uint8_t(png[at]) << 24) | (uint8_t(png[at + 1]) << 16) | (uint8_t(png[at + 2]) << 8) |
           uint8_t(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 200u);
  EXPECT_EQ(be32(20), 120u);
}

// The frames do not depend on how many threads draw them: one worker and three give the same
// bytes, frame for frame (each worker has its own GL context; the scenes are snapshots).
TEST(Runner, FramesDoNotDependOnTheRenderThreads) {
  auto run = [](int threads) {
    const Scenario s = Parse("model: ../ahc_scene.xml\nduration: 2\nsettle: 0\n"
                             "sea:\n  kind: irregular\n  hs: 2\n"
                             "render:\n  fps: 5\n  width: 240\n  height: 136\n  threads: " +
                             std::to_string(threads) + "\n");
    const fs::path out = TempDir("threads_" + std::to_string(threads));
    EXPECT_EQ(RunScenario(s, out.string(), RunOptions::Frames()).frames, 11);
    return out;
  };
  const fs::path one = run(1), three = run(3);
  std::set<std::string> distinct;
  for (int i = 0; i <= 10; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", i);
    const std::string a = Slurp(one / "frames" / name);
    ASSERT_GT(a.size(), 1000u) << name;
    EXPECT_EQ(a, Slurp(three / "frames" / name)) << name;
    distinct.insert(a);
  }
  EXPECT_EQ(distinct.size(), 11u);  // the vessel moves: every frame differs from the others
}

// Both qualities draw the scene: many colours, and the vessel, the payload and the cable
// visible. high draws the sun's shadow (the same frame with the sun casting none has hundreds of
// lighter pixels); fast draws none (the two are the same).
TEST(Renderer, BothQualitiesShowTheScene) {
  ModelPtr model = LoadModel(kSource + "/models/ahc_scene.xml");
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mj_forward(m, data.get());
  for (RenderQuality q : {RenderQuality::kFast, RenderQuality::kHigh}) {
    RenderSettings settings;
    settings.width = 320;
    settings.height = 180;
    settings.camera = "overview";
    settings.quality = q;
    OffscreenRenderer r(m, settings);
    const Image img = r.Render(data.get(), "", "");
    std::set<int> colours;
    for (size_t i = 0; i < img.rgb.size(); i += 3) {
      colours.insert(img.rgb[i] << 16 | img.rgb[i + 1] << 8 | img.rgb[i + 2]);
    }
    // The same frame with the sun casting no shadow.
    ModelPtr no_shadow(mj_copyModel(nullptr, m));
    for (int l = 0; l < m->nlight; ++l) no_shadow->light_castshadow[l] = 0;
    const Image lit = OffscreenRenderer(no_shadow.get(), settings).Render(data.get(), "", "");
    int shaded = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3) {
      shaded += lit.rgb[i] + lit.rgb[i + 1] + lit.rgb[i + 2] >
                img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] + 30;
    }
    std::printf("%s: %zu colours, %d pixels in shadow\n", RenderQualityName(q), colours.size(),
                shaded);
    if (q == RenderQuality::kHigh) {
      EXPECT_GT(shaded, 300);
    } else {
      EXPECT_EQ(img.rgb, lit.rgb);
    }
    EXPECT_GT(colours.size(), q == RenderQuality::kHigh ? 1000u : 200u);
    const std::vector<int> ids = r.RenderSegmentation(data.get());
    int vessel = 0, payload = 0, cable = 0;
    for (int id : ids) {
      if (id <= 0 || id > r.scene().ngeom) continue;
      const mjvGeom& g = r.scene().geoms[id - 1];
      vessel += g.objtype == mjOBJ_GEOM &&
                m->geom_bodyid[g.objid] == mj_name2id(m, mjOBJ_BODY, "vessel");
      payload += g.objtype == mjOBJ_GEOM && g.objid == mj_name2id(m, mjOBJ_GEOM, "payload");
      cable += g.objtype == mjOBJ_TENDON;
    }
    EXPECT_GT(vessel, 5000) << RenderQualityName(q);
    EXPECT_GT(payload, 100) << RenderQualityName(q);
    EXPECT_GT(cable, 50) << RenderQualityName(q);
  }
  EXPECT_EQ(ParseRenderQuality("high"), RenderQuality::kHigh);
  const std::string e = ahc::testing::ErrorOf([] { ParseRenderQuality("ultra"); });
  EXPECT_NE(e.find("render.quality = \"ultra\": allowed: fast | high"), std::string::npos) << e;
}

TEST(Params, ResolvedParamsOfTheScene) {
  // Nested by instance name ({instance: {plugin, attributes: {name: {value, unit, ...}}}}); a
  // sensor's instance goes by the sensor's name.
  const nlohmann::json j = ResolvedParams(kSource + "/models/ahc_scene.xml");
  EXPECT_EQ(j["cable"]["plugin"], "ahc.cable");
  EXPECT_EQ(j["cable"]["attributes"]["ea"]["value"], 4e7);
  EXPECT_EQ(j["cable"]["attributes"]["ea"]["unit"], "N");
  EXPECT_EQ(j["vessel"]["attributes"]["period"]["value"], 8.0);
  EXPECT_EQ(j["vessel"]["attributes"]["gamma"]["value"], 3.3);  // a default, resolved
  EXPECT_EQ(j["vessel"]["attributes"]["gamma"]["given"], false);
  EXPECT_EQ(j["vessel"]["attributes"]["kind"]["value"], "regular");
  EXPECT_EQ(j["controller"]["attributes"]["kind"]["value"], "vs");
  for (const auto& [name, inst] : j.items()) {
    EXPECT_EQ(name.rfind("plugin", 0), std::string::npos) << name << ": an unnamed instance";
    EXPECT_TRUE(inst["plugin"].is_string()) << name;
  }
  EXPECT_EQ(j["crane_tip_z"]["plugin"], "ahc.heave");  // a sensor instance, by its sensor
}

TEST(Params, DerivedAttributesShowTheValuesThePluginsUse) {
  // Left out (0: derived), they read as what the plugins derived at load, marked derived; each
  // against its physics: the rig's 400 kg rod under a 4 t payload on a 2:1 pulley (dL/dx = 2).
  const nlohmann::json j = ResolvedParams(kSource + "/models/ahc_scene.xml");
  const auto& c = j["controller"]["attributes"];
  const double g = 9.81, m_rod = 400, m_p = 4000;
  EXPECT_EQ(c["nominal_mass"]["given"], false);
  EXPECT_EQ(c["nominal_mass"]["derived"], true);
  EXPECT_NEAR(c["nominal_rod_mass"]["value"].get<double>(), m_rod, 1e-9);
  EXPECT_NEAR(c["nominal_mass"]["value"].get<double>(), m_rod + 4 * m_p, 1e-6);
  // The rope's axial mode on the derived unstretched length: 2 pi sqrt(m L0 / EA).
  const auto& rope = j["cable"]["attributes"];
  const double l0 = rope["unstretched_length"]["value"].get<double>();
  const double ea = rope["ea"]["value"].get<double>();
  EXPECT_EQ(rope["unstretched_length"]["derived"], true);
  EXPECT_FALSE(rope["ea"].contains("derived"));  // given
  EXPECT_NEAR(c["rope_period"]["value"].get<double>(), 2 * M_PI * std::sqrt(m_p * l0 / ea), 1e-9);
  // The cap pressure that holds the rod still: A_cap p_cap - A_rod p_rod = 2 m_p g + m_rod g.
  const auto& cyl = j["cylinder"]["attributes"];
  const double bore = cyl["bore_diameter"]["value"].get<double>();
  const double rod = cyl["rod_diameter"]["value"].get<double>();
  const double a_cap = M_PI / 4 * bore * bore, a_rod = a_cap - M_PI / 4 * rod * rod;
  const double p_cap = cyl["initial_cap_pressure"]["value"].get<double>();
  const double p_rod = cyl["initial_rod_pressure"]["value"].get<double>();
  EXPECT_EQ(cyl["initial_cap_pressure"]["derived"], true);
  EXPECT_NEAR(a_cap * p_cap - a_rod * p_rod, (2 * m_p + m_rod) * g, 1e-6 * m_p * g);
  // The deep scene's wire rope: EA, mass and MBL from its 25 mm diameter (6x36 IWRC catalogue).
  const nlohmann::json deep = ResolvedParams(kSource + "/models/deep_scene.xml");
  const auto& wr = deep["rope"]["attributes"];
  const double d = wr["diameter"]["value"].get<double>();
  EXPECT_NEAR(wr["ea"]["value"].get<double>(), 0.58 * d * d * 110e9, 1.0);
  EXPECT_NEAR(wr["mass_per_length"]["value"].get<double>(), 4160 * d * d, 1e-9);
  EXPECT_NEAR(wr["mbl"]["value"].get<double>(), 0.356 * d * d * 1960e6, 1.0);
  // The massless rope's MBL from its EA, as the same rope class: 0.356 x 1960 MPa / (0.58 x 110
  // GPa) of EA.
  EXPECT_EQ(rope["mbl"]["derived"], true);
  EXPECT_NEAR(rope["mbl"]["value"].get<double>(), ea * 0.356 * 1960e6 / (0.58 * 110e9), 1.0);
  // The swing: a simple pendulum of the rope below the exit point plus the hook's 1.45 m to the
  // payload's centre, 2 pi sqrt((l + a) / g), within the payload body's rocking correction.
  const double swing = j["cable"]["derived"]["swing_period"]["value"].get<double>();
  EXPECT_EQ(j["cable"]["derived"]["swing_period"]["unit"], "s");
  EXPECT_NEAR(swing, 2 * M_PI * std::sqrt((18.2 - 6.45 + 1.45) / g), 0.01 * swing);
  EXPECT_GT(j["cable"]["derived"]["rocking_period"]["value"].get<double>(), 0.5);
  EXPECT_LT(j["cable"]["derived"]["rocking_period"]["value"].get<double>(), 0.2 * swing);
  // With mass, in the water (the deep scene's 1000 m): longer than the massless rope's
  // 2 pi sqrt(L / g), 63.4 s, the payload's added mass and buoyancy against it.
  const double deep_swing = deep["rope"]["derived"]["swing_period"]["value"].get<double>();
  EXPECT_GT(deep_swing, 2 * M_PI * std::sqrt(1000 / g));
  EXPECT_LT(deep_swing, 2 * 2 * M_PI * std::sqrt(1000 / g));
}

std::string Between(const std::string& text, const std::string& begin, const std::string& end) {
  const size_t b = text.find(begin), e = text.find(end);
  if (b == std::string::npos || e == std::string::npos) return "<markers missing>";
  return text.substr(b + begin.size(), e - b - begin.size());
}

TEST(Params, ReadmeTablesAreGeneratedFromTheDeclarations) {
  EXPECT_EQ(Between(Slurp(kSource + "/plugin/README.md"),
                    "<!-- BEGIN ATTRIBUTE TABLES (ahc params --markdown) -->\n",
                    "<!-- END ATTRIBUTE TABLES -->"),
            AttributeTablesMarkdown())
      << "regenerate with: build/bin/ahc params --markdown";
  EXPECT_EQ(Between(Slurp(kSource + "/docs/scenarios.md"),
                    "<!-- BEGIN SCENARIO KEYS (ahc params --scenario-markdown) -->\n",
                    "<!-- END SCENARIO KEYS -->"),
            ScenarioTableMarkdown())
      << "regenerate with: build/bin/ahc params --scenario-markdown";
  EXPECT_EQ(Between(Slurp(kSource + "/docs/campaigns.md"),
                    "<!-- BEGIN CAMPAIGN KEYS (ahc params --campaign-markdown) -->\n",
                    "<!-- END CAMPAIGN KEYS -->"),
            CampaignTableMarkdown())
      << "regenerate with: scripts/gen-docs";
}

}  // namespace
}  // namespace ahc::app

namespace ahc::app {
namespace {

TEST(Runner, OpenLoopValveRunsTheRodIntoItsStops) {
  const Scenario s = LoadScenario(kScenarios + "/endstop.yaml", {"render.enabled=false"});
  const nlohmann::json j = RunScenario(s, TempDir("endstop").string(), RunOptions::DataOnly()).metrics;
  std::printf("open-loop square valve: rod in [%.4f, %.4f] m, endstop_hits %d\n",
              j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>(),
              j["endstop_hits"].get<int>());
  // 0.6 opening for 4 s moves the rod ~0.4 m: it reaches each stop every half period.
  EXPECT_GE(j["endstop_hits"].get<int>(), 4);
  EXPECT_LT(j["piston_position_max"].get<double>(), 0.155);
  EXPECT_GT(j["piston_position_min"].get<double>(), -0.155);
  const std::string e = ErrorOf([] {
    Parse("model: ../ahc_scene.xml\nvalve:\n  kind: sine\n  amplitude: 1.5\n");
  });
  EXPECT_NE(e.find("valve.amplitude = \"1.5\": out of range; allowed: [-1, 1]"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace ahc::app

#include "src/app/study.h"

namespace ahc::app {
namespace {

// metrics.ideal: the offline optimum on the run's own heave. In range (0.2 m / 8 s: x = -w/2
// is within every bound from rest) it removes the whole heave; over range (0.4 m: twice the
// velocity bound) it is what `ahc study ideal` finds on the run's logged heave, another path to
// the same QP; the run never beats it. Without a controller there are no bounds: null.
TEST(Runner, IdealInEveryRunIsTheOfflineOptimumOfItsOwnHeave) {
  const nlohmann::json in = RunRegular("ideal_in", "metrics:\n  ideal: on\n");
  const double ideal_in = in["ideal_reduction"], run_in = in["heave_reduction"];
  EXPECT_GT(ideal_in, 0.999);
  EXPECT_DOUBLE_EQ(in["ideal_ratio"].get<double>(), run_in / ideal_in);
  EXPECT_LE(run_in, ideal_in + 1e-3);
  const Scenario over = Parse("model: ../ahc_scene.xml\nduration: 60\nsettle: 20\nsea:\n"
                              "  kind: regular\n  amplitude: 0.4\n  period: 8\nmetrics:\n"
                              "  ideal: on\n");
  const fs::path dir = TempDir("ideal_over");
  const nlohmann::json j = RunScenario(over, dir.string(), RunOptions::DataOnly()).metrics;
  IdealOptions o;
  o.settle = 20;
  const nlohmann::json study = IdealStudy((dir / "timeseries.csv").string(),
                                          TempDir("ideal_over_study").string(), o);
  const double ideal = j["ideal_reduction"], run = j["heave_reduction"];
  std::printf("ideal in every run: in range %.5f (run %.4f, ratio %.4f); over range %.4f, "
              "ahc study ideal on its log %.4f (run %.4f, ratio %.4f)\n", ideal_in, run_in,
              in["ideal_ratio"].get<double>(), ideal, study["heave_reduction"].get<double>(), run,
              j["ideal_ratio"].get<double>());
  EXPECT_NEAR(ideal, study["heave_reduction"].get<double>(), 2e-3);
  EXPECT_LT(ideal, 0.9);
  EXPECT_LE(run, ideal);
  const nlohmann::json off = RunRegular("ideal_off", "metrics:\n  ideal: on\ncontroller:\n"
                                        "  kind: off\n");
  EXPECT_TRUE(off["ideal_reduction"].is_null());
  EXPECT_TRUE(off["ideal_ratio"].is_null());
  EXPECT_FALSE(RunRegular("ideal_none", "").contains("ideal_reduction"));
  const std::string e = ErrorOf([] {
    Parse("model: ../ahc_scene.xml\nduration: 100000\nmetrics:\n  ideal: on\n  ideal_dt: 0.01\n");
  });
  EXPECT_NE(e.find("metrics.ideal: duration = 100000 s"), std::string::npos) << e;
}

TEST(Study, DoubleIntegratorWritesTheCsvAndPlots) {
  const fs::path out = TempDir("study");
  const nlohmann::json s = DoubleIntegratorStudy(out.string(), true);
  const std::string csv = Slurp(out / "double_integrator.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,x_d,x1_A,x2_A,u_A,x1_B,x2_B,u_B,x1_ideal,x2_ideal");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2002);  // 0..1 s: property iii is in it
  // Property iii, as docs/double_integrator.md states it: tracking again within 2 mm before 0.9 s.
  EXPECT_LE(s["tracking_error_B_after_0.85s"].get<double>(), 2e-3);
  EXPECT_GT(s["tracking_within_2mm_B_from"].get<double>(), 0.55);
  EXPECT_LT(s["tracking_within_2mm_B_from"].get<double>(), 0.9);
  EXPECT_TRUE(s["plots"].get<bool>());
  EXPECT_GT(fs::file_size(out / "fig5_states.png"), 10000u);
  EXPECT_GT(fs::file_size(out / "fig6_errors.png"), 10000u);
  EXPECT_LT(s["rms_error_to_ideal_B"].get<double>(), s["rms_error_to_ideal_A"].get<double>());
}

}  // namespace
}  // namespace ahc::app

namespace ahc::app {
namespace {

TEST(Scenario, MruKeysSwitchTheHeaveSource) {
  const Scenario s = Parse("model: ../ahc_scene.xml\nmru:\n  delay: 0.5\n  noise: 0.002\n"
                           "controller:\n  prediction: off\n");
  std::map<std::string, std::string> c(s.controller.begin(), s.controller.end());
  EXPECT_EQ(c["heave_source"], "mru");
  EXPECT_EQ(c["mru_delay"], "0.5");
  EXPECT_EQ(c["prediction"], "off");
  const std::string e = ErrorOf([] { Parse("model: ../ahc_scene.xml\nmru:\n  delay: -1\n"); });
  EXPECT_NE(e.find("mru.delay = \"-1\": out of range"), std::string::npos) << e;
  const std::string odd = ErrorOf([] {
    LoadModel(kSource + "/models/ahc_scene.xml",
              {{"ahc.controller", {{"heave_source", "mru"}, {"mru_delay", "0.51"}}}});
  });
  EXPECT_NE(odd.find("mru_delay = 0.51 s: must be a multiple of the MRU sample period"),
            std::string::npos) << odd;
  const Scenario a = Parse("model: ../ahc_scene.xml\nmru:\n  kind: accelerometer\n"
                           "  highpass_period: 50\n");
  std::map<std::string, std::string> ca(a.controller.begin(), a.controller.end());
  EXPECT_EQ(ca["heave_source"], "mru");
  EXPECT_EQ(ca["mru_kind"], "accelerometer");
  EXPECT_EQ(ca["mru_highpass_period"], "50");
  const std::string k = ErrorOf([] { Parse("model: ../ahc_scene.xml\nmru:\n  kind: gps\n"); });
  EXPECT_NE(k.find("mru.kind"), std::string::npos) << k;
  EXPECT_NE(k.find("gps"), std::string::npos) << k;
  EXPECT_NE(k.find("position|accelerometer"), std::string::npos) << k;
}

}  // namespace
}  // namespace ahc::app

namespace ahc::app {
namespace {

// settle, when not given, is min(20 s, duration / 3): a short `--set duration=5` just works.
// A --set sea.spectrum switches the spectrum as sea.kind switches the kind: the file's JONSWAP
// gamma is moot under a Torsethaugen sea and left out; in one source the two contradict.
TEST(Scenario, SetSpectrumLeavesTheFilesKeysOfAnotherSpectrumOut) {
  const std::string file = "model: ../ahc_scene.xml\nsea:\n  kind: irregular\n  gamma: 3.3\n"
                           "  hs: 1\n";
  const Scenario s = Parse(file, {"sea.spectrum=torsethaugen"});
  bool gamma = false, spectrum = false;
  for (const auto& [k, v] : s.sea) gamma |= k == "gamma", spectrum |= k == "spectrum";
  EXPECT_FALSE(gamma);
  EXPECT_TRUE(spectrum);
  const std::string e = ErrorOf([&] { Parse(file + "  spectrum: torsethaugen\n"); });
  EXPECT_NE(e.find("sea.gamma = 3.3: not a key of sea.spectrum = torsethaugen"),
            std::string::npos) << e;
  // Given by the same --set, it is the user's contradiction again.
  EXPECT_NE(ErrorOf([&] { Parse(file, {"sea.spectrum=torsethaugen", "sea.gamma=2"}); })
                .find("sea.gamma = 2"),
            std::string::npos);
}

TEST(Scenario, SettleDefaultsToAThirdOfAShortRun) {
  const std::string base = "model: ../ahc_scene.xml\n";
  EXPECT_DOUBLE_EQ(Parse(base + "duration: 5\n").settle, 5.0 / 3);
  EXPECT_DOUBLE_EQ(Parse(base + "duration: 600\n").settle, 20.0);
  EXPECT_DOUBLE_EQ(Parse(base + "duration: 5\nsettle: 1\n").settle, 1.0);
  EXPECT_DOUBLE_EQ(Parse(base, {"duration=3"}).settle, 1.0);
}

// With ffmpeg on PATH the frames stream into run.mp4 as they are drawn: it has every frame.
// An ffmpeg that fails (here one that exits at once) costs the video, not the run: every frame
// is still written, with a warning, and no SIGPIPE.
TEST(Cli, VideoHasEveryFrameAndAFailingEncoderLosesNoFrame) {
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  const std::string scenario = kSource + "/models/scenarios/default.yaml";
  const std::string sets = " --set duration=3 --set render.fps=5 --set render.width=160"
                           " --set render.height=90";
  std::string log;
  if (Shell("command -v ffprobe", &log) == 0) {
    const fs::path out = TempDir("video");
    ASSERT_EQ(Shell(ahc + " run " + scenario + " --out " + out.string() + sets, &log), 0) << log;
    ASSERT_EQ(Shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                    "stream=nb_read_frames,width,height -of csv=p=0 " +
                    (out / "run.mp4").string(), &log), 0) << log;
    EXPECT_EQ(log, "160,90,16\n");
  } else {
    std::printf("ffprobe not on PATH: the video half is skipped\n");
  }
  const fs::path bin = TempDir("fake_ffmpeg");
  fs::create_directories(bin);
  std::ofstream(bin / "ffmpeg") << "#!/bin/sh\nexit 3\n";
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  const fs::path out = TempDir("video_fails");
  ASSERT_EQ(Shell("PATH=" + bin.string() + ":$PATH " + ahc + " run " + scenario + " --out " +
                  out.string() + sets, &log), 0) << log;
  EXPECT_NE(log.find("warning: ffmpeg failed; frames are in"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00015.png"));
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

// ahc bench's baseline is the same scene in MuJoCo's own elements: the same bodies, joints, dofs,
// geoms and tendon, no plugin. A cost baseline, not a physics twin: its payload hangs on the
// tendon's spring within a metre of the scene's pose (the unpowered rod rests on its end stop,
// 2 x 0.15 m of rope; the vessel's servo sags 0.1 m).
TEST(Bench, BareSceneIsTheSceneWithoutPlugins) {
  ModelPtr scene = LoadModel(kSource + "/models/ahc_scene.xml");
  ModelPtr bare = LoadBareScene(kSource + "/models/ahc_scene.xml");
  EXPECT_EQ(bare->nplugin, 0);
  EXPECT_EQ(bare->nbody, scene->nbody);
  EXPECT_EQ(bare->njnt, scene->njnt);
  EXPECT_EQ(bare->nv, scene->nv);
  EXPECT_EQ(bare->ngeom, scene->ngeom);
  EXPECT_EQ(bare->ntendon, scene->ntendon);
  EXPECT_EQ(bare->nwrap, scene->nwrap);
  DataPtr d(mj_makeData(bare.get()));
  for (int i = 0; i < 5000; ++i) mj_step(bare.get(), d.get());
  const int payload = mj_name2id(bare.get(), mjOBJ_BODY, "payload");
  EXPECT_TRUE(std::isfinite(d->xpos[3 * payload + 2]));
  EXPECT_NEAR(d->xpos[3 * payload + 2], scene->body_pos[3 * payload + 2], 1.0);
}

// `ahc bench --json` prints every documented key (the figures themselves are not asserted).
TEST(Cli, BenchJsonHasEveryKey) {
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  std::string out;
  ASSERT_EQ(Shell(ahc + " bench --json --no-demo --rounds 1 --steps 200", &out), 0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const char* key : {"bare_step_us", "scene_step_us", "jonswap_step_us", "mru_step_us",
                          "overhead_ratio", "render_fps_fast", "render_fps_high"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_GT(j[key].get<double>(), 0) << key;
  }
  EXPECT_TRUE(j.contains("demo_realtime_factor"));
  EXPECT_TRUE(j["demo_realtime_factor"].is_null());  // --no-demo
  EXPECT_EQ(Shell(ahc + " bench --rounds 0", &out), 64) << out;
}

// The command line's exit codes, as `ahc --help` documents them, and --version.
TEST(Cli, ExitCodesAreTheDocumentedOnes) {
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  const std::string scenario = kSource + "/models/scenarios/default.yaml";
  std::string out;
  EXPECT_EQ(Shell(ahc + " --version", &out), 0);
  std::printf("--version: %s", out.c_str());
  EXPECT_NE(out.find("ahc 0."), std::string::npos) << out;
  EXPECT_NE(out.find("MuJoCo"), std::string::npos) << out;
  EXPECT_EQ(Shell(ahc + " run " + scenario + " --out /proc/ahc_cannot --no-render", &out), 4)
      << out;
  EXPECT_NE(out.find("error: "), std::string::npos) << out;
  EXPECT_EQ(Shell(ahc + " run /nonexistent.yaml --out " +
                  (fs::temp_directory_path() / "ahc_cli_x").string(), &out), 64) << out;
  EXPECT_EQ(Shell(ahc + " run " + scenario + " --out " +
                  (fs::temp_directory_path() / "ahc_cli_y").string() +
                  " --no-render --set duration=abc", &out), 2) << out;
  EXPECT_NE(out.find("duration = \"abc\""), std::string::npos) << out;
}

// A run folder describes its run: columns.json gives every CSV column with its SI unit and
// meaning, metrics.json the versions, the scenario, the command line and the seed; a rerun
// without frames into the same folder leaves no frames or video of the earlier run; without a
// terminal the progress comes as lines.
TEST(Cli, RunFolderDescribesItsRun) {
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  const std::string scenario = kSource + "/models/scenarios/splash.yaml";
  const fs::path out = TempDir("provenance");
  std::string log;
  ASSERT_EQ(Shell(ahc + " run " + scenario + " --out " + out.string() +
                  " --set duration=0.4 --set settle=0.1 --set render.fps=5", &log), 0) << log;
  ASSERT_TRUE(fs::exists(out / "frames" / "frame_00002.png"));
  ASSERT_EQ(Shell(ahc + " run " + scenario + " --out " + out.string() +
                  " --set duration=0.4 --set settle=0.1 --set sea.seed=9 --no-render", &log), 0)
      << log;
  EXPECT_FALSE(fs::exists(out / "frames"));
  EXPECT_FALSE(fs::exists(out / "run.mp4"));
  EXPECT_NE(log.find("progress 100 %"), std::string::npos) << log;
  const nlohmann::json cols = nlohmann::json::parse(Slurp(out / "columns.json"));
  std::ifstream csv(out / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  ASSERT_EQ(cols.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(cols[i]["name"], names[i]);
    EXPECT_FALSE(cols[i]["unit"].get<std::string>().empty()) << names[i];
    EXPECT_FALSE(cols[i]["meaning"].get<std::string>().empty()) << names[i];
  }
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "metrics.json"));
  std::printf("provenance: %s, MuJoCo %s, seed %s, %zu columns with units\n",
              j["ahc_version"].dump().c_str(), j["mujoco_version"].dump().c_str(),
              j["seed"].dump().c_str(), cols.size());
  EXPECT_EQ(j["mujoco_version"], mj_versionString());
  EXPECT_NE(j["ahc_version"].get<std::string>().find("0."), std::string::npos);
  EXPECT_EQ(j["scenario"], scenario);
  EXPECT_NE(j["command_line"].get<std::string>().find("--set sea.seed=9"), std::string::npos);
  EXPECT_EQ(j["seed"], 9);
}

// scenario.resolved.yaml holds every key the run ran with (the model's values included): run
// again from it, the rig with a --set, the rig in six DOF through the MRU and the splash lift
// (rope, winch, water), the time series are byte-identical.
TEST(Runner, ResolvedScenarioRerunsTheRun) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"default.yaml", {"duration=3", "settle=1", "sea.amplitude=0.3"}},
      {"default.yaml", {"duration=3", "settle=1", "vessel.motion=six_dof", "sea.direction=60",
                        "mru.position=[-4.3, 0, 2.8]", "mru.angle_noise=0.0002",
                        "controller.lever_arm_error=[0, 0.5, 0]"}},
      {"splash.yaml", {"duration=8", "settle=2", "winch.start=1", "winch.speed=1"}}};
  for (const auto& [file, sets] : cases) {
    const Scenario s = LoadScenario(kSource + "/models/scenarios/" + file, sets);
    const fs::path a = TempDir("resolved_a"), b = TempDir("resolved_b");
    RunScenario(s, a.string(), RunOptions::DataOnly());
    const Scenario again = LoadScenario((a / "scenario.resolved.yaml").string(), {});
    RunScenario(again, b.string(), RunOptions::DataOnly());
    // The folder is self-contained: moved elsewhere, it reruns the same (its model.xml names no
    // absolute path).
    const fs::path moved = TempDir("resolved_moved"), c = TempDir("resolved_c");
    fs::create_directories(moved);
    for (const char* f : {"scenario.resolved.yaml", "model.xml", "vessel_rao.csv"}) {
      if (fs::exists(a / f)) fs::copy_file(a / f, moved / f);
    }
    EXPECT_EQ(Slurp(a / "model.xml").find(kSource), std::string::npos);
    RunScenario(LoadScenario((moved / "scenario.resolved.yaml").string(), {}), c.string(),
                RunOptions::DataOnly());
    const std::string x = Slurp(a / "timeseries.csv"), y = Slurp(b / "timeseries.csv");
    std::printf("%s rerun from scenario.resolved.yaml: %zu bytes, %s\n", file.c_str(), x.size(),
                x == y ? "byte-identical" : "DIFFERENT");
    EXPECT_FALSE(x.empty());
    EXPECT_EQ(x, y) << file;
    EXPECT_EQ(x, Slurp(c / "timeseries.csv")) << file << ", moved";
    EXPECT_NE(Slurp(a / "scenario.resolved.yaml").find("\nsea.kind: "), std::string::npos);
  }
}

// `ahc predict` on a run's timeseries.csv: it finds time and crane_tip_z by name (or the column
// --column names), writes the error figures beside the prediction, predicts better than the
// delayed measurement on the regular sea, and refuses an --out that is its input and a column
// the file lacks, by name.
TEST(Cli, PredictReadsARunsColumns) {
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  const fs::path dir = TempDir("predict");
  std::string log;
  ASSERT_EQ(Shell(ahc + " run " + kSource + "/models/scenarios/default.yaml --out " +
                  dir.string() + " --set duration=40 --no-render", &log), 0) << log;
  const std::string csv = (dir / "timeseries.csv").string();
  ASSERT_EQ(Shell(ahc + " predict --input " + csv + " --horizon 0.5 --out " +
                  (dir / "pred.csv").string(), &log), 0) << log;
  const nlohmann::json e = nlohmann::json::parse(Slurp(dir / "pred.json"));
  std::printf("predict on a run's crane_tip_z: SMOPA %.4f, delayed %.4f\n",
              e["smopa"].get<double>(), e["delayed"].get<double>());
  EXPECT_LT(e["smopa"].get<double>(), 0.5 * e["delayed"].get<double>());
  EXPECT_EQ(Shell(ahc + " predict --input " + csv + " --horizon 0.5 --column heave_ref --out " +
                  (dir / "ref.csv").string(), &log), 0) << log;
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir / "ref.json"))["column"], "heave_ref");
  EXPECT_EQ(Shell(ahc + " predict --input " + csv + " --horizon 0.5 --out " + csv, &log), 2);
  EXPECT_NE(log.find("is the input"), std::string::npos) << log;
  EXPECT_EQ(Shell(ahc + " predict --input " + csv + " --horizon 0.5 --column nope --out " +
                  (dir / "x.csv").string(), &log), 2);
  EXPECT_NE(log.find("the column \"nope\""), std::string::npos) << log;
}

}  // namespace
}  // namespace ahc::app
