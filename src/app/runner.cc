#include "src/app/runner.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "plugin/config.h"
#include "src/app/metrics.h"
#include "src/app/renderer.h"
#include "src/app/resolved.h"
#include "src/app/roles.h"
#include "src/core/params.h"
#include "src/core/sea_state.h"

extern char** environ;

#ifndef AHC_VERSION
#define AHC_VERSION "unknown"
#endif

namespace ahc::app {
namespace {

namespace fs = std::filesystem;

// Steps per interval; the interval must be a whole number of model steps.
long StepsPer(double interval, double dt, const std::string& key) {
  const double n = interval / dt;
  const long steps = std::lround(n);
  if (steps < 1 || std::abs(n - steps) > 1e-6 * n) {
    FailConfig(key + " = " + FormatNumber(interval) + " s: must be a positive multiple of the " +
               "model timestep " + FormatNumber(dt) + " s");
  }
  return steps;
}

// Overlay lines, drawn when the model has the sensor (the MRU ones only when the controller
// reads the MRU: otherwise they repeat the true heave).
struct OverlayLine {
  const char* label;
  Role sensor;
  double scale;
  const char* format;
  bool mru = false;
};
constexpr OverlayLine kOverlay[] = {
    {"crane-tip heave", Role::kCraneTip, 1.0, "%+.3f m"},
    {"MRU heave", Role::kHeaveMeasured, 1.0, "%+.3f m", true},
    {"predicted heave", Role::kHeavePred, 1.0, "%+.3f m", true},
    {"payload heave", Role::kPayload, 1.0, "%+.3f m"},
    {"rod stroke", Role::kPistonPos, 1.0, "%+.3f m"},
    {"valve command", Role::kValveCmd, 1.0, "%+.2f"},
    {"cap pressure", Role::kCapPressure, 1e-6, "%.2f MPa"},
    {"cable tension", Role::kTension, 1e-3, "%.1f kN"},
    {"payload tension", Role::kPayloadTension, 1e-3, "%.1f kN"},
    {"paid out", Role::kPaidOut, 1.0, "%.1f m"},
    {"controller mode", Role::kCtrlMode, 1.0, "%.0f"},
};

// Whether an ahc.controller in the model reads the MRU (heave_source = mru).
bool UsesMru(const mjModel* m) {
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (p && std::string(p->name) == "ahc.controller") {
      const char* v = mj_getPluginConfig(m, i, "heave_source");
      if (v && std::string(v) == "mru") return true;
    }
  }
  return false;
}

std::string FormatOverlay(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

bool OnPath(const char* program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p(path);
  size_t start = 0;
  while (start <= p.size()) {
    size_t colon = p.find(':', start);
    const std::string dir = p.substr(start, colon == std::string::npos ? colon : colon - start);
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return false;
}

bool EncodeVideo(const std::string& frames_dir, double fps, const std::string& out) {
  const std::string rate = FormatNumber(fps);
  const std::string pattern = frames_dir + "/frame_%05d.png";
  std::vector<std::string> args = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate,
                                   "-i", pattern, "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, "ffmpeg", nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// A bar on a terminal; elsewhere (a log, CI) a line every 10 %.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO)) {}
  void Update(double t, double duration) {
    if (!enabled_) return;
    const int percent = static_cast<int>(100.0 * t / duration);
    if (percent == last_) return;
    last_ = percent;
    if (!tty_) {
      if (percent % 10 == 0) {
        std::fprintf(stderr, "progress %3d %%  t = %.1f / %.1f s\n", percent, t, duration);
      }
      return;
    }
    const int width = 40, filled = percent * width / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%%  t = %.1f / %.1f s",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                 percent, t, duration);
    std::fflush(stderr);
  }
  void Done() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, tty_;
  int last_ = -1;
};

}  // namespace

namespace {

// The seed of the model's (first) ahc.vessel sea state, if it has one.
nlohmann::json SeaSeed(const mjModel* m) {
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (!p || std::string(p->name) != "ahc.vessel") continue;
    const ParamSet set = plugin::ReadConfig(m, i, SeaStateParams::Specs(), "ahc.vessel");
    return set.Integer("seed");
  }
  return nullptr;
}

}  // namespace

void CheckSimulationWarnings(const mjModel* m, const mjData* d, double t) {
  struct Kind {
    int warning;
    const char* what;
    mjtObj obj;
  };
  static constexpr Kind kKinds[] = {{mjWARN_BADQPOS, "position (qpos)", mjOBJ_JOINT},
                                    {mjWARN_BADQVEL, "velocity (qvel)", mjOBJ_DOF},
                                    {mjWARN_BADQACC, "acceleration (qacc)", mjOBJ_DOF},
                                    {mjWARN_BADCTRL, "control (ctrl)", mjOBJ_ACTUATOR}};
  for (const Kind& k : kKinds) {
    if (d->warning[k.warning].number == 0) continue;
    const int index = d->warning[k.warning].lastinfo;
    std::string name = "index " + std::to_string(index);
    if (k.obj == mjOBJ_DOF && index >= 0 && index < m->nv) {
      const char* j = mj_id2name(m, mjOBJ_JOINT, m->dof_jntid[index]);
      name = std::string("joint \"") + (j ? j : "?") + "\" (dof " + std::to_string(index) + ")";
    } else if (k.obj == mjOBJ_ACTUATOR && index >= 0 && index < m->nu) {
      const char* a = mj_id2name(m, mjOBJ_ACTUATOR, index);
      name = std::string("actuator \"") + (a ? a : "?") + "\"";
    }
    throw SimulationError("simulation diverged at t = " + FormatNumber(t) + " s: MuJoCo found a " +
                          "NaN, Inf or huge " + k.what + " at " + name +
                          " and reset the state (the model's timestep or an input is out of hand)");
  }
}

std::vector<PluginOverride> ScenarioOverrides(const Scenario& s) {
  std::vector<std::pair<std::string, std::string>> rope_attrs, placement;
  for (const auto& kv : s.rope) (kv.first == "length" ? placement : rope_attrs).push_back(kv);
  return {{"ahc.vessel", s.sea},         {"ahc.controller", s.controller},
          {kPayloadOverride, s.payload}, {"ahc.rope", rope_attrs},
          {"ahc.winch", s.winch},        {"ahc.water", s.water},
          {kRopeLengthOverride, placement}};
}

namespace {

// The open-loop valve command drives the first ahc.cylinder actuator: its ctrl address (-1: none).
// Refuses a valve command the model cannot take.
int ValveCtrl(const Scenario& s, const mjModel* m) {
  int valve_ctrl = -1;
  for (int i = 0; i < m->nactuator && valve_ctrl < 0; ++i) {
    const int inst = m->actuator_plugin[i];
    const mjpPlugin* p = inst >= 0 ? mjp_getPluginAtSlot(m->plugin[inst]) : nullptr;
    if (p && std::string(p->name) == "ahc.cylinder") valve_ctrl = m->actuator_ctrladr[i];
  }
  const bool closed_loop = [&] {
    for (const auto& [k, v] : s.controller) if (k == "kind") return v != "off";
    return false;
  }();
  if (s.valve.kind != ValveCommand::Kind::kNone && closed_loop) {
    FailConfig("valve.kind: an open-loop valve command needs controller.kind = off");
  }
  if (s.valve.kind != ValveCommand::Kind::kNone && valve_ctrl < 0) {
    FailConfig("valve.kind: the scenario drives a valve but model \"" + s.model +
               "\" has no ahc.cylinder actuator");
  }
  return valve_ctrl;
}

// The run folder's description of the run, written before it steps: the model as it ran, the
// resolved scenario, the columns' units. What an earlier run left (frames, video) goes first.
void WriteRunFolder(const Scenario& s, const mjModel* m, const fs::path& out,
                    const std::string& resolved_xml, const std::vector<Column>& cols,
                    bool render) {
  fs::create_directories(out);
  fs::remove_all(out / "frames");
  fs::remove(out / "run.mp4");
  std::ofstream(out / "model.xml") << resolved_xml;
  {
    DataPtr probe(mj_makeData(m));
    mj_forward(m, probe.get());
    std::ofstream(out / "scenario.resolved.yaml")
        << "# Every scenario key of this run, defaults and the model's values included; rerun\n"
        << "# with: ahc run scenario.resolved.yaml --out DIR\n"
        << ResolvedScenarioYaml(s, m, probe.get());
  }
  if (render) fs::create_directories(out / "frames");
  nlohmann::json units = nlohmann::json::array();
  units.push_back({{"name", "time"}, {"unit", "s"}, {"meaning", "simulated time"}});
  for (const Column& c : cols) {
    const ColumnInfo info = DescribeColumn(m, c);
    units.push_back({{"name", c.name}, {"unit", info.unit}, {"meaning", info.meaning}});
  }
  std::ofstream(out / "columns.json") << units.dump(2) << "\n";
}

// One frame with the overlay of the signals the model has.
void WriteFrame(const mjModel* m, mjData* d, double t, bool mru,
                const std::vector<int>& overlay_adr, OffscreenRenderer* renderer,
                const fs::path& file) {
  std::string labels = "time", values = FormatOverlay("%.2f s", t);
  for (size_t i = 0; i < std::size(kOverlay); ++i) {
    const OverlayLine& line = kOverlay[i];
    if (overlay_adr[i] < 0 || (line.mru && !mru)) continue;
    const double v = d->sensordata[overlay_adr[i]];
    labels.append("\n").append(line.label);
    values.append("\n").append(FormatOverlay(line.format, v * line.scale));
  }
  WritePng(file.string(), renderer->Render(m, d, labels, values));
}

// The metrics and the run's provenance, as metrics.json has them.
nlohmann::json RunMetrics(const Metrics& metrics, const Scenario& s, const mjModel* m,
                          const RunOptions& options, double wall, int frames) {
  nlohmann::json j = metrics.Finish();
  j["sim_time"] = s.duration;
  j["wall_time"] = wall;
  j["realtime_factor"] = wall > 0 ? s.duration / wall : 0.0;
  j["frames"] = frames;
  j["settle"] = s.settle;
  j["timestep"] = m->opt.timestep;
  j["ahc_version"] = AHC_VERSION;
  j["mujoco_version"] = mj_versionString();
  j["scenario"] = s.path.empty() ? nlohmann::json() : nlohmann::json(s.path);
  j["command_line"] =
      options.command_line.empty() ? nlohmann::json() : nlohmann::json(options.command_line);
  j["seed"] = SeaSeed(m);
  return j;
}

}  // namespace

RunResult RunScenario(const Scenario& s, const std::string& out_dir, const RunOptions& options) {
  // Everything that can be refused is checked before the output folder is touched.
  const fs::path out(out_dir);
  std::string resolved_xml;
  ModelPtr model = LoadModel(s.model, ScenarioOverrides(s), &resolved_xml);
  mjModel* m = model.get();
  RequireScoredRoles(m, s.model.c_str());
  const double dt = m->opt.timestep;
  const long log_every = StepsPer(s.log_interval, dt, "log.interval");
  const long steps = std::lround(s.duration / dt);
  const bool render = options.render && s.render;
  DataPtr data(mj_makeData(m));
  if (!data) FailConfig("model \"" + s.model + "\": mj_makeData failed");
  mjData* d = data.get();
  std::unique_ptr<OffscreenRenderer> renderer;
  if (render) renderer = std::make_unique<OffscreenRenderer>(m, s.width, s.height, s.camera);
  const bool mru = UsesMru(m);
  const int valve_ctrl = ValveCtrl(s, m);

  const std::vector<Column> cols = Columns(m);
  WriteRunFolder(s, m, out, resolved_xml, cols, render);
  std::vector<int> adrs;
  for (const Column& c : cols) adrs.push_back(c.adr);
  std::FILE* csv = std::fopen((out / "timeseries.csv").c_str(), "w");
  if (!csv) FailConfig("cannot write " + (out / "timeseries.csv").string());
  std::fprintf(csv, "time");
  for (const Column& c : cols) std::fprintf(csv, ",%s", c.name.c_str());
  std::fprintf(csv, "\n");

  Metrics metrics(m, s.settle);
  std::vector<int> overlay_adr;  // each overlay line's sensordata address (-1: not in the model)
  for (const OverlayLine& line : kOverlay) overlay_adr.push_back(RoleAddress(m, line.sensor));
  Progress progress(options.progress);
  int frames = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  mj_resetData(m, d);
  for (long step = 0; step <= steps; ++step) {
    // After mj_step, sensordata and the kinematics describe the state at the step's start time.
    const double t = step * dt;
    d->time = t;  // exact multiples of dt: no drift from repeated addition
    if (s.valve.kind != ValveCommand::Kind::kNone) d->ctrl[valve_ctrl] = s.valve.At(t);
    if (step < steps) {
      mj_step(m, d);
      CheckSimulationWarnings(m, d, t);
    } else {
      mj_forward(m, d);
    }
    if (step % log_every == 0) {
      std::fprintf(csv, "%.9g", t);
      for (int a : adrs) std::fprintf(csv, ",%.9g", d->sensordata[a]);
      std::fprintf(csv, "\n");
    }
    metrics.Add(t, d->sensordata);
    if (render && t + 0.5 * dt >= frames / s.fps) {
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%05d.png", frames);
      WriteFrame(m, d, t, mru, overlay_adr, renderer.get(), out / "frames" / name);
      ++frames;
    }
    progress.Update(t, s.duration);
  }
  progress.Done();
  std::fclose(csv);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  RunResult result;
  result.frames = frames;
  result.metrics = RunMetrics(metrics, s, m, options, wall, frames);
  std::ofstream(out / "metrics.json") << result.metrics.dump(2) << "\n";
  if (render && options.video && frames > 1 && OnPath("ffmpeg")) {
    if (!EncodeVideo((out / "frames").string(), s.fps, (out / "run.mp4").string())) {
      std::fprintf(stderr, "warning: ffmpeg failed; frames are in %s\n",
                   (out / "frames").c_str());
    }
  }
  return result;
}

}  // namespace ahc::app
