// Bad input, broken models and misuse: each example of the hardening campaign re-run, refused by
// name (field, value, why, what is allowed) or run to a documented behaviour.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "tests/test_util.h"

#include "src/app/case.h"
#include "src/app/model.h"
#include "src/app/roles.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using ahc::testing::ErrorOf;
using ahc::testing::Shell;
using ahc::testing::Slurp;

const std::string kSource = AHC_SOURCE_DIR;
const std::string kScene = kSource + "/models/ahc_scene.xml";
const std::string kAhc = std::string(AHC_BINARY_DIR) + "/bin/ahc";

fs::path Temp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ahc_hardening_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A t,z record of n samples, dt apart, z(t) given.
template <typename F>
std::string Record(const fs::path& path, int n, double dt, F z) {
  std::ofstream out(path);
  out << "t,z\n";
  char line[64];
  for (int i = 0; i < n; ++i) {
    std::snprintf(line, sizeof(line), "%.6f,%.12g\n", i * dt, z(i * dt));
    out << line;
  }
  return path.string();
}

// The scene with `from` replaced by `to` (which must occur), written to dir/name.
std::string EditedScene(const fs::path& dir, const std::string& name, const std::string& from,
                        const std::string& to) {
  std::string xml = Slurp(kScene);
  const size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) xml.replace(at, from.size(), to);
  const fs::path p = dir / name;
  std::ofstream(p) << xml;
  return p.string();
}

// The scene's text without the extension block of `plugin`.
std::string WithoutPlugin(std::string xml, const std::string& plugin) {
  const size_t a = xml.find("<plugin plugin=\"" + plugin + "\">");
  EXPECT_NE(a, std::string::npos) << plugin;
  if (a != std::string::npos) xml.erase(a, xml.find("</plugin>", a) + 9 - a);
  return xml;
}

// Without its controller: the ahc.controller block gone, the cylinder's `controller` attribute
// replaced by `attribute` ("" drops it).
std::string WithoutController(const std::string& xml, const std::string& attribute) {
  return std::regex_replace(WithoutPlugin(xml, "ahc.controller"),
                            std::regex("<config key=\"controller\" value=\"controller\"/>"),
                            attribute);
}

std::string Scenario(const fs::path& dir, const std::string& name, const std::string& yaml) {
  const fs::path p = dir / name;
  std::ofstream(p) << yaml;
  return p.string();
}

// `ahc predict` takes the record's sample period as the predictor's: a 100 s period divided by
// zero (SIGFPE) and 1 us allocated 17 GB. Both are refused with the MRU's range of rates.
TEST(Hardening, PredictRefusesASamplePeriodOutsideTheMruRates) {
  const fs::path dir = Temp("predict");
  for (const double dt : {100.0, 1e-6}) {
    const std::string rec = Record(dir / "r.csv", 50, dt, [](double t) { return std::sin(t); });
    std::string log;
    EXPECT_EQ(Shell(kAhc + " predict --input " + rec + " --horizon 1 --out " +
                        (dir / "p.csv").string(), &log), 2) << log;
    EXPECT_NE(log.find("sample period " + FormatNumber(dt) +
                       " s is out of range; allowed: [0.001, 1] s"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir / "p.csv"));
  }
}

// A heave record is checked for plausibility before it runs: a 1e300 m sample, a 10 m step in
// 1 ms, and a kink of 5 m/s in one 50 ms sample are refused by rate or acceleration, with the
// time, the figure and the bound; the scenario parser and the vessel plugin (the model's own
// `file`) refuse alike. A heavy but real sea (Hs 8 m, Tp 12 s, at 10 Hz) passes, and so does a
// record whose user raised the bound.
TEST(Hardening, ImplausibleHeaveRecordsAreRefusedByRateAndAcceleration) {
  const fs::path dir = Temp("records");
  const std::string huge = Record(dir / "huge.csv", 400, 0.1, [](double t) {
    return std::abs(t - 20) < 1e-9 ? 1e300 : 0.2 * std::sin(t);
  });
  const std::string step = Record(dir / "step.csv", 60001, 0.001, [](double t) {
    return t < 30 ? 0.0 : 10.0;
  });
  const std::string kink = Record(dir / "kink.csv", 801, 0.05, [](double t) {
    return t < 20 ? 0.0 : 5.0 * (t - 20);  // 5 m/s from rest in one sample: 100 m/s^2
  });
  // A heavy sea: the sum of a few swells, 8 m significant, 12 s peak (|v| ~ 3 m/s, |a| ~ 2 m/s^2).
  const std::string heavy = Record(dir / "heavy.csv", 1200, 0.1, [](double t) {
    return 2.8 * std::sin(2 * M_PI * t / 12) + 1.4 * std::sin(2 * M_PI * t / 9 + 1) +
           0.8 * std::sin(2 * M_PI * t / 15 + 2);
  });
  auto scenario_error = [&](const std::string& file, const std::string& extra = "") {
    return ErrorOf([&] {
      ParseScenario("model: " + kScene + "\nduration: 40\nsea: {kind: file, file: " + file + extra +
                        "}\n", dir.string(), {});
    });
  };
  const std::string e_huge = scenario_error(huge);
  std::printf("1e300 sample: %s\n", e_huge.c_str());
  EXPECT_NE(e_huge.find("heave rate 1e+301 m/s between t = 19.9 and 20 s"), std::string::npos)
      << e_huge;
  EXPECT_NE(e_huge.find("exceeds sea.max_velocity = 10 m/s"), std::string::npos) << e_huge;
  const std::string e_step = scenario_error(step);
  EXPECT_NE(e_step.find("heave rate 1e+04 m/s between t = 29.999 and 30 s (z 0 -> 10 m)"),
            std::string::npos) << e_step;
  const std::string e_kink = scenario_error(kink);
  std::printf("5 m/s kink: %s\n", e_kink.c_str());
  EXPECT_NE(e_kink.find("heave acceleration 100 m/s^2 around t = 20 s exceeds "
                        "sea.max_acceleration = 20 m/s^2"), std::string::npos) << e_kink;
  EXPECT_EQ(scenario_error(heavy), "");
  EXPECT_EQ(scenario_error(kink, ", max_acceleration: 200"), "");
  // The model's own record, through the vessel plugin.
  const std::string model = EditedScene(
      dir, "file_scene.xml", "<config key=\"kind\" value=\"regular\"/>",
      "<config key=\"kind\" value=\"file\"/><config key=\"file\" value=\"kink.csv\"/>");
  const std::string e_plugin = ErrorOf([&] { LoadModel(model); });
  EXPECT_NE(e_plugin.find("heave acceleration 100 m/s^2 around t = 20 s"), std::string::npos)
      << e_plugin;
}

// The controller compensates the heave of the joint an ahc.vessel drives, and no other:
// heave_joint = "rod" compensated the rod's own motion. A model without an ahc.vessel lets the
// vessel fall freely: the controller refuses it, and so does the runner without a controller.
TEST(Hardening, ControllerHeaveJointMustBeTheVessels) {
  const fs::path dir = Temp("heave_joint");
  const std::string rod = EditedScene(dir, "rod.xml", "key=\"heave_joint\" value=\"vessel_heave\"",
                                      "key=\"heave_joint\" value=\"rod\"");
  const std::string e = ErrorOf([&] { LoadModel(rod); });
  std::printf("heave_joint = rod: %s\n", e.c_str());
  EXPECT_NE(e.find("ahc.controller attribute 'heave_joint' = \"rod\": no ahc.vessel drives it"),
            std::string::npos) << e;
  EXPECT_NE(e.find("allowed: the joint an ahc.vessel drives (\"vessel_heave\")"),
            std::string::npos) << e;
  // No vessel: the extension's ahc.vessel block and the sensor that reads it removed.
  std::string xml = std::regex_replace(WithoutPlugin(Slurp(kScene), "ahc.vessel"),
                                       std::regex("<plugin name=\"heave_ref\"[^>]*/>"), "");
  std::ofstream(dir / "no_vessel.xml") << xml;
  const std::string nv = ErrorOf([&] { LoadModel((dir / "no_vessel.xml").string()); });
  EXPECT_NE(nv.find("'heave_joint' = \"vessel_heave\": no ahc.vessel drives it"),
            std::string::npos) << nv;
  EXPECT_NE(nv.find("the model has no ahc.vessel"), std::string::npos) << nv;
  // ... and without the controller as well: the runner refuses to score a falling vessel.
  std::ofstream(dir / "bare.xml") << WithoutController(xml, "");
  const std::string scenario =
      Scenario(dir, "bare.yaml", "model: bare.xml\nduration: 2\nrender: {enabled: false}\n");
  const std::string bare = ErrorOf([&] {
    RunScenario(LoadScenario(scenario, {}), (dir / "out").string(), RunOptions::DataOnly());
  });
  EXPECT_NE(bare.find("has no ahc.vessel, so nothing prescribes the vessel's heave"),
            std::string::npos) << bare;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// An open-loop cylinder (no controller, `controller` left out or empty, its declared default)
// logs no controller columns: they would be NaN on every row (1407 NaN cells before).
TEST(Hardening, OpenLoopModelLogsNoNanColumns) {
  const fs::path dir = Temp("open_loop");
  std::ofstream(dir / "open.xml")
      << WithoutController(Slurp(kScene), "<config key=\"controller\" value=\"\"/>");
  const std::string scenario =
      Scenario(dir, "open.yaml", "model: open.xml\nduration: 2\nrender: {enabled: false}\n");
  RunScenario(LoadScenario(scenario, {}), (dir / "out").string(), RunOptions::DataOnly());
  const std::string csv = Slurp(dir / "out" / "timeseries.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("ctrl_mode"), std::string::npos);
  EXPECT_NE(csv.find("p_cap"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

// An empty attribute value is compiled by MuJoCo as the default, silently: refused, by line,
// plugin, instance and key. Duplicate config keys are MuJoCo's own error.
TEST(Hardening, EmptyAttributeIsRefusedNotDefaulted) {
  const fs::path dir = Temp("empty");
  const std::string model =
      EditedScene(dir, "empty.xml", "key=\"k1\" value=\"4\"", "key=\"k1\" value=\"\"");
  const std::string e = ErrorOf([&] { LoadModel(model); });
  std::printf("k1 = \"\": %s\n", e.c_str());
  EXPECT_NE(e.find("ahc.controller instance \"controller\" attribute 'k1' = \"\": an empty value "
                   "would silently be the default"), std::string::npos) << e;
  EXPECT_NE(e.find("empty.xml\" line "), std::string::npos) << e;
  const std::string dup =
      EditedScene(dir, "dup.xml", "<config key=\"k1\" value=\"4\"/>",
                  "<config key=\"k1\" value=\"4\"/><config key=\"k1\" value=\"5\"/>");
  EXPECT_NE(ErrorOf([&] { LoadModel(dup); }).find("duplicate config key: k1"), std::string::npos);
}

// Duplicate YAML keys (the last one won) and a section given a value ("sea: 5" was an "unknown
// key") are refused by name and position; a value given a mapping says so.
TEST(Hardening, ScenarioKeysAreUniqueAndSectionsAreMappings) {
  auto error = [](const std::string& yaml) {
    return ErrorOf([&] { ParseScenario("model: " + kScene + "\n" + yaml, kSource, {}); });
  };
  EXPECT_NE(error("duration: 2\nduration: 3\n").find("duration: given twice (line:column 2:1 and "
                                                     "3:1); give each key once"),
            std::string::npos);
  EXPECT_NE(error("sea: {amplitude: 0.1, amplitude: 0.3}\n").find("sea.amplitude: given twice"),
            std::string::npos);
  const std::string s5 = error("sea: 5\n");
  EXPECT_NE(s5.find("sea = \"5\": sea is a section, not a value; give a mapping of its keys "
                    "(sea.kind, sea.spectrum, sea.amplitude"), std::string::npos) << s5;
  EXPECT_NE(error("sea: {kind: {a: 1}}\n").find("sea.kind: expected a single value, not a "
                                                "mapping"), std::string::npos);
  // A denormal is a number, too small to be a normal double: said so, with the range.
  const std::string dn = error("sea: {amplitude: 1e-310}\n");
  EXPECT_NE(dn.find("sea.amplitude = \"1e-310\": below the smallest normal double"),
            std::string::npos) << dn;
  EXPECT_NE(dn.find("allowed: [0, 10] m"), std::string::npos) << dn;
}

// A device, a folder or a pipe given as an input is refused as what it is: /dev/zero was read
// without end (the run was killed) or called "file not found".
TEST(Hardening, InputThatIsNotAFileIsRefusedAsWhatItIs) {
  std::string log;
  EXPECT_EQ(Shell(kAhc + " run /dev/zero --out " + Temp("devzero").string(), &log), 2) << log;
  EXPECT_NE(log.find("scenario \"/dev/zero\": is not a regular file (a device, pipe or socket)"),
            std::string::npos) << log;
  const std::string model = ErrorOf([] { ParseScenario("model: /dev/zero\n", kSource, {}); });
  EXPECT_NE(model.find("model = \"/dev/zero\": is not a regular file"),
            std::string::npos) << model;
  const std::string record = ErrorOf([] {
    ParseScenario("model: " + kScene + "\nsea: {kind: file, file: /tmp}\n", kSource, {});
  });
  EXPECT_NE(record.find("sea.file = \"/tmp\": is a folder, not a file (looked for /tmp)"),
            std::string::npos) << record;
  EXPECT_EQ(Shell(kAhc + " predict --input /dev/zero --horizon 1 --out " +
                      (Temp("devzero_p") / "p.csv").string(), &log), 2) << log;
  EXPECT_NE(log.find("--input \"/dev/zero\": is not a regular file"), std::string::npos) << log;
}

// The output folder may not be an input's folder: `--out` equal to the scenario's folder
// overwrote the input model.xml (a run folder rerun into itself). Refused before anything is
// written; `predict --out` equal to `--input` is refused too (Cli.PredictReadsARunsColumns).
TEST(Hardening, OutputFolderIsNotAnInputsFolder) {
  const fs::path dir = Temp("out_in");
  fs::copy_file(kScene, dir / "model.xml");
  const std::string scenario =
      Scenario(dir, "s.yaml", "model: model.xml\nduration: 1\nrender: {enabled: false}\n");
  const std::string before = Slurp(dir / "model.xml");
  const std::string e = ErrorOf([&] {
    RunScenario(LoadScenario(scenario, {}), dir.string(), RunOptions::DataOnly());
  });
  EXPECT_NE(e.find("is the folder of the scenario \"" + scenario + "\"; the outputs written "
                   "there could overwrite it"), std::string::npos) << e;
  EXPECT_EQ(Slurp(dir / "model.xml"), before);
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
  // A run folder rerun from its own resolved scenario, into another folder: fine.
  const fs::path a = dir / "a", b = dir / "b";
  RunScenario(LoadScenario(scenario, {}), a.string(), RunOptions::DataOnly());
  const std::string resolved = (a / "scenario.resolved.yaml").string();
  EXPECT_NE(ErrorOf([&] {
              RunScenario(LoadScenario(resolved, {}), a.string(), RunOptions::DataOnly());
            }).find("is the folder of the scenario"), std::string::npos);
  EXPECT_NO_THROW(RunScenario(LoadScenario(resolved, {}), b.string(), RunOptions::DataOnly()));
}

// A plugin's relative `file` attribute resolves against the model's folder, like MuJoCo's own
// file attributes (it resolved against the working directory): the run works from any folder.
TEST(Hardening, ModelFileAttributeResolvesAgainstTheModelsFolder) {
  const fs::path dir = Temp("model_file");
  fs::create_directories(dir / "scene");
  Record(dir / "scene" / "heave.csv", 400, 0.05, [](double t) {
    return 0.2 * std::sin(2 * M_PI * t / 8);
  });
  EditedScene(dir / "scene", "scene.xml", "<config key=\"kind\" value=\"regular\"/>",
              "<config key=\"kind\" value=\"file\"/><config key=\"file\" value=\"heave.csv\"/>");
  std::string log;
  ASSERT_EQ(Shell("cd / && " + kAhc + " run " +
                      Scenario(dir, "s.yaml", "model: scene/scene.xml\nduration: 10\n") +
                      " --out " + (dir / "out").string() + " --no-render --no-report", &log),
            0) << log;
  // The heave is the file's: 0.2 m at 8 s, ramped in over the first 10 s (rms below 0.2 / sqrt 2).
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "out" / "metrics.json"));
  EXPECT_GT(j["vessel_heave_rms"].get<double>(), 0.03);
  EXPECT_LT(j["vessel_heave_rms"].get<double>(), 0.2 / std::sqrt(2.0));
}


// What no sea, vessel or rope can be (issue #37): refused by name, each with the bound a user
// raises where they mean it.
TEST(Hardening, PhysicallyImpossibleInputsAreRefusedByName) {
  const fs::path dir = Temp("impossible");
  auto run_error = [&](const std::string& model, const std::string& yaml) {
    return ErrorOf([&] { Case(ParseScenario("model: " + model + "\n" + yaml, dir.string(), {})); });
  };
  // A regular 10 m / 1 s heave: 395 m/s^2; with ramp 0, the vessel jumps.
  EXPECT_NE(run_error(kScene, "sea: {kind: regular, amplitude: 10, period: 1}\n")
                .find("past sea.max_acceleration = 20 m/s^2"), std::string::npos);
  EXPECT_NE(run_error(kScene, "sea: {kind: regular, amplitude: 0.2, period: 8, ramp: 0}\n")
                .find("sea.ramp = 0 s: the sea starts at z = 0 m, z' = 0.1571 m/s, where the "
                      "vessel rests at z = 0: it would jump there in one 0.001 s step"),
            std::string::npos);
  EXPECT_EQ(run_error(kScene, "sea: {kind: regular, amplitude: 10, period: 1, max_acceleration: "
                              "1e6, max_velocity: 1e6}\n"), "");
  // JONSWAP Hs 20 m at Tp 2 s: steeper than breaking.
  const std::string steep = run_error(kScene, "sea: {kind: irregular, hs: 20, tp: 2}\n");
  EXPECT_NE(steep.find("sea.hs = 20 m with sea.tp = 2 s: steepness Hs / lambda_p = 3.204"),
            std::string::npos) << steep;
  // A record starting 3 m off, ramp 0.
  const std::string off = Record(dir / "off.csv", 2000, 0.05, [](double t) {
    return 3 + 0.2 * std::sin(2 * M_PI * t / 8);
  });
  EXPECT_NE(run_error(kScene, "duration: 50\nsea: {kind: file, file: " + off + ", ramp: 0}\n")
                .find("the sea starts at z = 3 m"), std::string::npos);
  // RAO tables with 100 deg/m of roll, 100 m/m of heave.
  std::string table = Slurp(kSource + "/models/rao/supply_vessel.csv");
  const size_t row = table.find('\n', table.find("period,direction")) + 1;
  std::string line = table.substr(row, table.find('\n', row) - row);
  std::vector<std::string> cells;
  for (std::stringstream in(line); std::getline(in, line, ',');) cells.push_back(line);
  for (const auto& [cell, what] : {std::pair<int, std::string>{8, "roll RAO"}, {6, "heave RAO"}}) {
    std::vector<std::string> bad = cells;
    bad[cell] = "100";
    std::string joined;
    for (const std::string& c : bad) joined += (joined.empty() ? "" : ",") + c;
    std::string t = table;
    t.replace(row, t.find('\n', row) - row, joined);
    std::ofstream(dir / "rao.csv") << t;
    const std::string e = run_error(kScene, "vessel: {motion: six_dof, rao_file: " +
                                                (dir / "rao.csv").string() + "}\n");
    EXPECT_NE(e.find("the " + what + " at period"), std::string::npos) << e;
    EXPECT_NE(e.find("is 100 "), std::string::npos) << e;
  }
  // Gravity along +z, and none.
  for (const char* g : {"0 0 9.81", "0 0 0"}) {
    const std::string model = EditedScene(dir, "g.xml", "gravity=\"0 0 -9.81\"",
                                          std::string("gravity=\"") + g + "\"");
    EXPECT_NE(run_error(model, "").find("a vessel at sea needs the Earth's gravity along -z"),
              std::string::npos) << g;
  }
  // A wire rope of EA 1 N.
  EXPECT_NE(run_error(kSource + "/models/deep_scene.xml", "rope: {ea: 1}\n")
                .find("ea = 1 N: a 25 mm wire rope has about 3.988e+07 N"), std::string::npos);
}

// Keys that contradict the model or each other (issue #37): refused, naming both.
TEST(Hardening, ContradictoryKeysAreRefused) {
  const fs::path dir = Temp("contradictions");
  auto run_error = [&](const std::string& model, const std::string& yaml) {
    return ErrorOf([&] { Case(ParseScenario("model: " + model + "\n" + yaml, dir.string(), {})); });
  };
  // An open-loop valve command on the closed-loop scene (the model's controller, not a key).
  EXPECT_NE(run_error(kScene, "valve: {kind: sine, amplitude: 0.5}\n")
                .find("valve.kind: an open-loop valve command needs controller.kind = off"),
            std::string::npos);
  // sea.file with sea.kind regular (the file would be ignored).
  const std::string rec = Record(dir / "r.csv", 2000, 0.05, [](double t) { return 0.0; });
  EXPECT_NE(run_error(kScene, "duration: 50\nsea: {kind: regular, file: " + rec + "}\n")
                .find("a file sea's key, but the sea is regular"), std::string::npos);
  EXPECT_NE(run_error(kScene, "sea: {hs: 2}\n").find("an irregular sea's key"), std::string::npos);
  // The MRU with no controller to read it.
  EXPECT_NE(run_error(kScene, "controller: {kind: off}\nmru: {delay: 0.5}\n")
                .find("mru.*: the scenario sets the MRU"), std::string::npos);
  // Two ahc.vessel instances on one joint.
  const std::string two = EditedScene(
      dir, "two.xml", "<plugin plugin=\"ahc.cable\">",
      "<plugin plugin=\"ahc.vessel\"><instance name=\"again\"><config key=\"joint\" "
      "value=\"vessel_heave\"/></instance></plugin><plugin plugin=\"ahc.cable\">");
  EXPECT_NE(run_error(two, "").find("another ahc.vessel instance"), std::string::npos);
  // The payload's heave read from a world-fixed site.
  const std::string fixed = EditedScene(
      dir, "fixed.xml", "objtype=\"site\" objname=\"payload_cog\"/>",
      "objtype=\"site\" objname=\"still\"/>");
  std::string xml = Slurp(fixed);
  xml.replace(xml.find("<worldbody>"), 11, "<worldbody><site name=\"still\" pos=\"0 12 5\"/>");
  std::ofstream(fixed) << xml;
  EXPECT_NE(run_error(fixed, "").find("reads a point fixed to the world"), std::string::npos);
}

// Exit codes on the paths that escaped them: a MuJoCo fatal error (its arena too small) exits 3
// with MuJoCo's message, not 1; a prediction of a record of zeros is refused (2), never -nan.
TEST(Hardening, ExitCodesOfMujocoFatalErrorsAndEmptyPredictions) {
  const fs::path dir = Temp("exit_codes");
  EditedScene(dir, "small.xml", "<size memory=\"8M\"/>", "<size memory=\"2K\"/>");
  fs::copy(kSource + "/models/rao", dir / "rao");
  std::string log;
  EXPECT_EQ(Shell(kAhc + " run " + Scenario(dir, "s.yaml", "model: small.xml\nduration: 1\n") +
                  " --out " + (dir / "out").string() + " --no-render --no-report", &log), 3)
      << log;
  EXPECT_NE(log.find("error: MuJoCo: mj_stackAlloc: out of memory"), std::string::npos) << log;
  const std::string flat = Record(dir / "flat.csv", 6000, 0.05, [](double) { return 0.0; });
  EXPECT_EQ(Shell(kAhc + " predict --input " + flat + " --horizon 0.5 --out " +
                  (dir / "p.csv").string(), &log), 2) << log;
  EXPECT_NE(log.find("the heave after the lock-on is zero throughout"), std::string::npos) << log;
  EXPECT_EQ(log.find("nan"), std::string::npos) << log;
}

// Plugins declared in an <include>d file: the scenario's keys reach them, the run folder's
// model.xml holds the whole model.
TEST(Hardening, PluginsInAnIncludedFileTakeTheScenariosKeys) {
  const fs::path dir = Temp("include");
  std::string xml = Slurp(kScene);
  const size_t a = xml.find("  <extension>"), b = xml.find("  </extension>") + 14;
  std::ofstream(dir / "ext.xml") << "<mujoco>\n" << xml.substr(a, b - a) << "\n</mujoco>\n";
  xml.replace(a, b - a, "  <include file=\"ext.xml\"/>");
  std::ofstream(dir / "main.xml") << xml;
  fs::copy(kSource + "/models/rao", dir / "rao");
  const app::Scenario s = ParseScenario("model: main.xml\nduration: 20\nsettle: 12\nsea: "
                                        "{amplitude: 0.3}\n", dir.string(), {});
  const nlohmann::json j = RunScenario(s, (dir / "out").string(), RunOptions::DataOnly()).metrics;
  EXPECT_NEAR(j["vessel_heave_rms"].get<double>(), 0.3 / std::sqrt(2.0), 0.01);  // the key's
  EXPECT_NE(Slurp(dir / "out" / "model.xml").find("ahc.vessel"), std::string::npos);
}

}  // namespace
}  // namespace ahc::app
