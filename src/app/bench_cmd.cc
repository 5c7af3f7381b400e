#include "src/app/bench_cmd.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>
#include <vector>

#include <tinyxml2.h>

#include "src/app/renderer.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/core/base/params.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using tinyxml2::XMLElement;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void RemoveAll(XMLElement* parent, const char* name) {
  while (XMLElement* e = parent->FirstChildElement(name)) parent->DeleteChild(e);
}

std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// One kind of step: its model and data, and the time spent stepping it.
struct Stepper {
  std::string name;
  ModelPtr model;
  DataPtr data;
  int vessel_actuator = -1;  // the bare scene: its heave servo, driven as ahc.vessel drives it
  double seconds = 0;
  long steps = 0;
  void Run(int n) {
    const mjModel* m = model.get();
    mjData* d = data.get();
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) {
      if (vessel_actuator >= 0) {
        d->ctrl[vessel_actuator] = 0.2 * std::sin(2 * std::numbers::pi * d->time / 8.0);
      }
      mj_step(m, d);
    }
    seconds += Seconds(t0);
    steps += n;
  }
  double Microseconds() const { return steps ? 1e6 * seconds / steps : 0; }
};

}  // namespace

ModelPtr LoadBareScene(const std::string& scene) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(scene.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    FailConfig("bench: cannot read \"" + scene + "\"");
  }
  XMLElement* root = doc.RootElement();
  RemoveAll(root, "extension");
  // The rope: the tendon's own spring (EA / L of a ~25 m path) and damping.
  if (XMLElement* tendon = root->FirstChildElement("tendon")) {
    for (XMLElement* s = tendon->FirstChildElement("spatial"); s;
         s = s->NextSiblingElement("spatial")) {
      s->SetAttribute("stiffness", "1.6e6");
      s->SetAttribute("damping", "0");
    }
  }
  XMLElement* actuator = root->FirstChildElement("actuator");
  if (!actuator) actuator = root->InsertNewChildElement("actuator");
  RemoveAll(actuator, "plugin");
  XMLElement* motor = actuator->InsertNewChildElement("motor");
  motor->SetAttribute("name", "cylinder");
  motor->SetAttribute("joint", "rod");
  XMLElement* servo = actuator->InsertNewChildElement("position");
  servo->SetAttribute("name", "vessel");
  servo->SetAttribute("joint", "vessel_heave");
  servo->SetAttribute("kp", "6e8");
  servo->SetAttribute("kv", "1e8");
  XMLElement* sensor = root->FirstChildElement("sensor");
  if (!sensor) sensor = root->InsertNewChildElement("sensor");
  RemoveAll(sensor, "plugin");
  auto add = [&](const char* type, const char* name, const char* attr, const char* value) {
    XMLElement* e = sensor->InsertNewChildElement(type);
    e->SetAttribute("name", name);
    e->SetAttribute(attr, value);
  };
  add("framepos", "crane_tip_z", "objname", "crane_tip");
  sensor->LastChildElement()->SetAttribute("objtype", "site");
  add("framepos", "payload_z", "objname", "payload_cog");
  sensor->LastChildElement()->SetAttribute("objtype", "site");
  add("jointpos", "heave_ref", "joint", "vessel_heave");
  add("tendonpos", "cable_tension", "tendon", "cable");
  add("actuatorfrc", "cylinder_signals", "actuator", "cylinder");
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  char error[1000] = "";
  mjSpec* spec = mj_parseXMLString(printer.CStr(), nullptr, error, sizeof(error));
  if (!spec) FailConfig(std::string("bench: the bare scene does not parse: ") + error);
  // Relative asset paths (none in the shipped scene) would resolve against the scene's folder.
  mjs_setString(spec->modelfiledir, fs::path(scene).parent_path().string().c_str());
  mjModel* m = mj_compile(spec, nullptr);
  const std::string compile_error = m ? "" : mjs_getError(spec);
  mj_deleteSpec(spec);
  if (!m) FailConfig("bench: the bare scene does not compile: " + compile_error);
  return ModelPtr(m);
}

nlohmann::json RunBench(const BenchOptions& o) {
  auto say = [&](const char* what) {
    if (o.progress) std::fprintf(stderr, "bench: %s\n", what);
  };
  const std::string scene = DataDir() + "/models/ahc_scene.xml";
  std::vector<Stepper> kinds(4);
  kinds[0].name = "bare";
  kinds[0].model = LoadBareScene(scene);
  kinds[0].vessel_actuator = mj_name2id(kinds[0].model.get(), mjOBJ_ACTUATOR, "vessel");
  kinds[1].name = "scene";
  kinds[1].model = LoadModel(scene, {{"ahc.vessel", {{"kind", "regular"}}}});
  kinds[2].name = "jonswap";
  kinds[2].model = LoadModel(scene, {{"ahc.vessel", {{"kind", "irregular"}}}});
  kinds[3].name = "mru";
  kinds[3].model = LoadModel(
      scene, {{"ahc.vessel", {{"kind", "irregular"}}},
              {"ahc.controller", {{"heave_source", "mru"}, {"mru_delay", "0.5"}}}});
  for (Stepper& k : kinds) {
    k.data.reset(mj_makeData(k.model.get()));
    // Warm-up past SMOPA's 180 s window: its identifications then score a full window, as in
    // any run longer than that (a shorter warm-up would time cheap early ones).
    k.Run(200000);
    k.seconds = 0;
    k.steps = 0;
  }
  say("steps (bare MuJoCo, scene, JONSWAP, MRU + SMOPA), interleaved");
  for (int r = 0; r < o.rounds; ++r) {
    for (Stepper& k : kinds) k.Run(o.steps);
  }

  say("frames (fast, high), interleaved");
  ModelPtr frame_model = LoadModel(scene);
  DataPtr frame_data(mj_makeData(frame_model.get()));
  for (int i = 0; i < 3000; ++i) mj_step(frame_model.get(), frame_data.get());
  double render_s[2] = {0, 0};
  {
    RenderSettings s;
    s.camera = "overview";
    s.quality = RenderQuality::kFast;
    OffscreenRenderer fast(frame_model.get(), s);
    s.quality = RenderQuality::kHigh;
    OffscreenRenderer high(frame_model.get(), s);
    OffscreenRenderer* r[2] = {&fast, &high};
    for (OffscreenRenderer* each : r) each->Render(frame_data.get(), "time", "0 s");  // warm-up
    const int rounds = 3;
    for (int round = 0; round < rounds; ++round) {
      for (int q = 0; q < 2; ++q) {
        const auto t0 = Clock::now();
        for (int f = 0; f < o.frames / rounds + 1; ++f) {
          r[q]->Render(frame_data.get(), "time", "0 s");
        }
        render_s[q] += Seconds(t0);
      }
    }
    for (double& s : render_s) s /= rounds * (o.frames / rounds + 1);
  }

  nlohmann::json j;
  j["bare_step_us"] = kinds[0].Microseconds();
  j["scene_step_us"] = kinds[1].Microseconds();
  j["jonswap_step_us"] = kinds[2].Microseconds();
  j["mru_step_us"] = kinds[3].Microseconds();
  j["overhead_ratio"] = kinds[1].Microseconds() / kinds[0].Microseconds();
  j["jonswap_ratio"] = kinds[2].Microseconds() / kinds[1].Microseconds();
  j["mru_ratio"] = kinds[3].Microseconds() / kinds[1].Microseconds();
  j["steps_per_kind"] = kinds[0].steps;
  j["render_fps_fast"] = 1.0 / render_s[0];
  j["render_fps_high"] = 1.0 / render_s[1];
  j["render_size"] = "640x360";

  if (o.demo) {
    say("the demo scenario, end to end (frames, video)");
    const std::string path = o.demo_scenario.empty()
                                 ? DataDir() + "/models/scenarios/default.yaml"
                                 : o.demo_scenario;
    const Scenario s = LoadScenario(path, {});
    const fs::path out = fs::temp_directory_path() /
                         ("ahc_bench_demo_" + std::to_string(static_cast<long>(getpid())));
    RunOptions options;
    const auto t0 = Clock::now();
    const RunResult r = RunScenario(s, out.string(), options);
    const double wall = Seconds(t0);
    fs::remove_all(out);
    j["demo_scenario"] = path;
    j["demo_frames"] = r.frames;
    j["demo_wall_s"] = wall;
    j["demo_realtime_factor"] = s.duration / wall;
  } else {
    j["demo_realtime_factor"] = nullptr;
  }
  utsname u;
  uname(&u);
  j["machine"] = {{"cpu", CpuName()},
                  {"hardware_threads", std::thread::hardware_concurrency()},
                  {"kernel", std::string(u.sysname) + " " + u.release},
                  {"gl", "OSMesa (llvmpipe)"},
                  {"mujoco", mj_versionString()}};
  return j;
}

std::string FormatBench(const nlohmann::json& j) {
  char buf[4096];
  const auto& m = j["machine"];
  std::string out;
  std::snprintf(buf, sizeof(buf),
                "machine         %s, %d hardware threads, %s, MuJoCo %s\n"
                "step            bare MuJoCo %.2f us | scene %.2f us | JONSWAP %.2f us | "
                "MRU + SMOPA %.2f us (%ld steps each)\n"
                "ratios          scene / bare %.2f | JONSWAP / scene %.2f | MRU / scene %.2f\n"
                "render 640x360  fast %.1f fps | high %.1f fps (one canvas)\n",
                m["cpu"].get<std::string>().c_str(), m["hardware_threads"].get<int>(),
                m["gl"].get<std::string>().c_str(), m["mujoco"].get<std::string>().c_str(),
                j["bare_step_us"].get<double>(), j["scene_step_us"].get<double>(),
                j["jonswap_step_us"].get<double>(), j["mru_step_us"].get<double>(),
                j["steps_per_kind"].get<long>(), j["overhead_ratio"].get<double>(),
                j["jonswap_ratio"].get<double>(), j["mru_ratio"].get<double>(),
                j["render_fps_fast"].get<double>(), j["render_fps_high"].get<double>());
  out += buf;
  if (!j["demo_realtime_factor"].is_null()) {
    std::snprintf(buf, sizeof(buf), "demo            %.2f x real time (%d frames, %.1f s wall)\n",
                  j["demo_realtime_factor"].get<double>(), j["demo_frames"].get<int>(),
                  j["demo_wall_s"].get<double>());
    out += buf;
  }
  return out;
}

}  // namespace ahc::app
