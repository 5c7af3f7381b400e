#include "src/app/runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <utility>

#include <tinyxml2.h>

#include "plugin/config.h"
#include "src/app/case.h"
#include "src/app/metrics.h"
#include "src/app/output.h"
#include "src/app/renderer.h"
#include "src/app/resolved.h"
#include "src/app/roles.h"
#include "src/app/version.h"
#include "src/core/base/params.h"
#include "src/core/control/controller.h"
#include "src/core/sea/sea_state.h"



namespace ahc::app {
namespace {

namespace fs = std::filesystem;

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
    {"fault", Role::kFault, 1.0, "%.0f"},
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

// The RAO tables the model reads (ahc.vessel rao_file), copied into the run folder as
// vessel_rao.csv (vessel_rao_K.csv for more vessels) and named so in its model.xml: the folder
// keeps the exact table that ran, and reruns anywhere.
std::string CopyRaoTables(const std::string& xml, const fs::path& out) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return xml;
  int copied = 0;
  for (std::vector<tinyxml2::XMLElement*> todo{doc.RootElement()}; !todo.empty();) {
    tinyxml2::XMLElement* e = todo.back();
    todo.pop_back();
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
    const char* key = e->Attribute("key");
    const char* value = e->Attribute("value");
    if (std::string(e->Name()) != "config" || !key || std::string(key) != "rao_file" || !value ||
        value[0] == '\0') {
      continue;
    }
    // A table that is not there is left named as it is: a heave-only vessel never reads it, a
    // six-DOF one was refused at load.
    if (!fs::is_regular_file(value)) continue;
    const std::string name =
        copied == 0 ? "vessel_rao.csv" : "vessel_rao_" + std::to_string(copied) + ".csv";
    ++copied;
    std::ifstream in(value, std::ios::binary);
    std::stringstream table;
    table << in.rdbuf();
    if (!in) FailConfig("rao_file \"" + std::string(value) + "\": cannot be read");
    WriteOutputFile(out / name, table.str());
    e->SetAttribute("value", name.c_str());
  }
  if (copied == 0) return xml;
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// The run folder's description of the run, written before it steps: the model as it ran, the
// resolved scenario, the columns' units. What an earlier run left (frames, video) goes first,
// from a folder with the run marker only (output.h).
void WriteRunFolder(const Scenario& s, const mjModel* m, const fs::path& out,
                    const std::string& resolved_xml, const std::vector<Column>& cols,
                    bool render) {
  PrepareRunFolder(out, {"frames", "run.mp4", "report.html", "metrics.json", "timeseries.csv",
                         "columns.json", "scenario.resolved.yaml", "model.xml"});
  WriteOutputFile(out / "model.xml", RelativeXml(CopyRaoTables(resolved_xml, out), out.string()));
  {
    DataPtr probe(mj_makeData(m));
    mj_forward(m, probe.get());
    WriteOutputFile(
        out / "scenario.resolved.yaml",
        "# Every scenario key of this run, defaults and the model's values included, on the\n"
        "# model as it ran (model.xml beside it); rerun with: ahc run scenario.resolved.yaml\n"
        "# --out DIR\n" + ResolvedScenarioYaml(s, m, probe.get(), "model.xml"));
  }
  std::error_code ec;
  if (render && !fs::create_directories(out / "frames", ec) && ec) {
    errno = ec.value();
    FailOutput(out / "frames", "the folder cannot be created");
  }
  WriteOutputFile(out / "columns.json", ColumnsJson(m, cols).dump(2) + "\n");
}

// The overlay of the signals the model has: (labels, values), one line each.
std::pair<std::string, std::string> Overlay(const mjData* d, double t, bool mru,
                                            const std::vector<int>& overlay_adr) {
  std::string labels = "time", values = FormatOverlay("%.2f s", t);
  for (size_t i = 0; i < std::size(kOverlay); ++i) {
    const OverlayLine& line = kOverlay[i];
    if (overlay_adr[i] < 0 || (line.mru && !mru)) continue;
    const double v = d->sensordata[overlay_adr[i]];
    labels.append("\n").append(line.label);
    values.append("\n").append(line.sensor == Role::kCtrlMode ? ControllerModeName(v)
                                : line.sensor == Role::kFault
                                    ? FaultName(v)
                                    : FormatOverlay(line.format, v * line.scale));
  }
  return {labels, values};
}

// metrics.json: the case's results and the run's provenance.
nlohmann::json RunMetrics(const Metrics& metrics, const Case& c, const RunOptions& options,
                          double wall, int frames) {
  const Scenario& s = c.scenario();
  nlohmann::json j = CaseResults(metrics.Finish(), c);
  j["wall_time"] = wall;
  j["realtime_factor"] = wall > 0 ? s.duration / wall : 0.0;
  j["frames"] = frames;
  j["ahc_version"] = AhcVersion();
  j["mujoco_version"] = mj_versionString();
  j["scenario"] = s.path.empty() ? nlohmann::json() : nlohmann::json(s.path);
  j["command_line"] =
      options.command_line.empty() ? nlohmann::json() : nlohmann::json(options.command_line);
  return j;
}

// metrics.json of a run the monitor (or MuJoCo) stopped: the failure and the run's settings and
// provenance, and no metric that could be read as a result.
nlohmann::json FailureMetrics(const Failure& f, const Case& c, const RunOptions& options,
                              double wall) {
  const Scenario& s = c.scenario();
  nlohmann::json j;
  j["failure"] = FailureJson(f);
  j["sim_time"] = f.time;
  j["duration"] = s.duration;
  j["settle"] = s.settle;
  j["timestep"] = c.model()->opt.timestep;
  j["wall_time"] = wall;
  j["ahc_version"] = AhcVersion();
  j["mujoco_version"] = mj_versionString();
  j["scenario"] = s.path.empty() ? nlohmann::json() : nlohmann::json(s.path);
  j["command_line"] =
      options.command_line.empty() ? nlohmann::json() : nlohmann::json(options.command_line);
  return j;
}

// timeseries.csv: every column, every log.interval; complete (Commit) or not there.
class CsvSink : public Sink {
 public:
  CsvSink(const fs::path& file, const std::vector<Column>& cols, long every)
      : file_(file), every_(every) {
    for (const Column& c : cols) adrs_.push_back(c.adr);
    file_.Write("time");
    for (const Column& c : cols) file_.Printf(",%s", c.name.c_str());
    file_.Write("\n");
  }
  void Sample(long step, double t, const mjData* d) override {
    if (step % every_ != 0) return;
    file_.Printf("%.9g", t);
    for (int a : adrs_) file_.Printf(",%.9g", d->sensordata[a]);
    file_.Write("\n");
  }
  void Commit() { file_.Commit(); }

 private:
  OutputFile file_;
  std::vector<int> adrs_;
  long every_;
};

RenderSettings RenderSettingsOf(const Scenario& s) {
  RenderSettings r;
  r.width = s.width;
  r.height = s.height;
  r.camera = s.camera;
  r.quality = ParseRenderQuality(s.quality);
  return r;
}

int RenderThreads(const Scenario& s) {
  if (s.render_threads > 0) return s.render_threads;
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
}

// frames/frame_NNNNN.png at render.fps, with the overlay, drawn on worker threads.
class FrameSink : public Sink {
 public:
  // A non-empty video path streams the frames to ffmpeg as they are drawn.
  FrameSink(const Case& c, const fs::path& dir, const std::string& video)
      : m_(c.model()), dir_(dir), fps_(c.scenario().fps), mru_(UsesMru(c.model())),
        writer_(c.model(), RenderSettingsOf(c.scenario()), RenderThreads(c.scenario()), video,
                c.scenario().fps) {
    for (const OverlayLine& line : kOverlay) overlay_adr_.push_back(RoleAddress(m_, line.sensor));
  }
  void Sample(long, double t, const mjData* d) override {
    if (t + 0.5 * m_->opt.timestep < frames_ / fps_) return;
    char name[64];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frames_);
    auto [labels, values] = Overlay(d, t, mru_, overlay_adr_);
    writer_.Write(d, std::move(labels), std::move(values), (dir_ / name).string());
    ++frames_;
  }
  // Every frame on disk (throws a worker's error).
  void Finish() { writer_.Finish(); }
  bool video_ok() const { return writer_.video_ok(); }
  int frames() const { return frames_; }

 private:
  const mjModel* m_;
  fs::path dir_;
  double fps_;
  bool mru_;
  FrameWriter writer_;
  std::vector<int> overlay_adr_;  // each overlay line's sensordata address (-1: not in the model)
  int frames_ = 0;
};

class ProgressSink : public Sink {
 public:
  ProgressSink(bool enabled, double duration) : progress_(enabled), duration_(duration) {}
  ~ProgressSink() override { progress_.Done(); }
  void Sample(long, double t, const mjData*) override { progress_.Update(t, duration_); }

 private:
  Progress progress_;
  double duration_;
};

}  // namespace

RunResult RunScenario(const Scenario& s, const std::string& out_dir, const RunOptions& options) {
  // Everything that can be refused is checked before the output folder is touched.
  if (out_dir.empty()) FailConfig("--out \"\": give the run's output folder");
  const fs::path out(out_dir);
  std::vector<std::pair<std::string, std::string>> inputs = {{"scenario", s.path},
                                                             {"model", s.model}};
  for (const auto& [key, value] : s.sea) {
    if (key == "file") inputs.emplace_back("sea.file", value);
  }
  RequireOutputApartFromInputs(out_dir, "--out", inputs);
  RequireNotAnInput(out, "--out", inputs);
  const Case c(s);
  const bool render = options.render && s.render;
  // A missing camera or too small an offscreen buffer is refused before the folder is written.
  if (render) CheckRenderSettings(c.model(), RenderSettingsOf(s));
  const std::vector<Column> cols = Columns(c.model());
  WriteRunFolder(s, c.model(), out, c.resolved_xml(), cols, render);
  const bool video = render && options.video && OnPath("ffmpeg");
  std::unique_ptr<FrameSink> frames;
  if (render) {
    frames = std::make_unique<FrameSink>(
        c, out / "frames", video ? (out / "run.mp4.partial").string() : std::string());
  }

  Metrics metrics(c.model(), s.settle);
  if (s.ideal_dt > 0) metrics.RecordIdeal(s.ideal_dt, s.duration);
  MetricsSink metrics_sink(&metrics);
  double wall = 0;
  nlohmann::json monitor;
  const auto start = std::chrono::steady_clock::now();
  CsvSink csv(out / "timeseries.csv", cols, c.log_every());
  try {
    ProgressSink progress(options.progress, s.duration);
    std::vector<Sink*> sinks = {&csv, &metrics_sink, &progress};
    if (frames) sinks.push_back(frames.get());
    c.Simulate(sinks, &monitor);
    if (frames) frames->Finish();
    // The wall time counts the frames still drawing when the physics ends.
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (const SimulationError& e) {
    // The time series up to the failure stays (what happened); metrics.json says it failed.
    try {
      if (frames) frames->Finish();
    } catch (const std::exception&) {  // the failure is the news, not a frame left unwritten
    }
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    csv.Commit();
    WriteOutputFile(out / "metrics.json",
                    FailureMetrics(e.failure(), c, options, wall).dump(2) + "\n");
    if (video) fs::remove(out / "run.mp4.partial");
    throw;
  }
  csv.Commit();
  RunResult result;
  result.frames = frames ? frames->frames() : 0;
  result.metrics = RunMetrics(metrics, c, options, wall, result.frames);
  result.metrics.update(monitor);
  WriteOutputFile(out / "metrics.json", result.metrics.dump(2) + "\n");
  if (video && !frames->video_ok()) {
    std::fprintf(stderr, "warning: ffmpeg failed; frames are in %s\n", (out / "frames").c_str());
  }
  // The video written under a temporary name: in place only whole, and of more than one frame.
  std::error_code ec;
  if (video && frames->video_ok() && result.frames > 1) {
    fs::rename(out / "run.mp4.partial", out / "run.mp4", ec);
    if (ec) {
      errno = ec.value();
      FailOutput(out / "run.mp4", "rename from its temporary");
    }
  }
  if (video) fs::remove(out / "run.mp4.partial", ec);
  if (options.report &&
      RunProgram({PythonPath(), DataDir() + "/scripts/report.py", out.string()}) != 0) {
    std::fprintf(stderr, "warning: report.html not written (scripts/report.py failed; it needs "
                         "the .venv's matplotlib: scripts/bootstrap)\n");
  }
  return result;
}

}  // namespace ahc::app
