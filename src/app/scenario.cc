#include "src/app/scenario.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <numbers>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "src/core/rope/winch.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sea/vessel_motion.h"
#include "src/core/sea/water.h"
#include "src/core/studies/ideal.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;

constexpr ParamSpec kScenarioSpecs[] = {
    Text("model", "", "MJCF scene, relative to the scenario file"),
    Real("duration", "s", 60.0, 0.001, 1.0e6, "simulated time"),
    Real("settle", "s", 20.0, 0.0, 1.0e6,
         "residual statistics start at t = settle (not given: min(20 s, duration / 3)); the "
         "safety figures count from t = 0"),
    Real("log.interval", "s", 0.01, 1.0e-4, 10.0,
         "time-series sample interval (a multiple of the model timestep)"),
    Choice("render.enabled", "true", "true|false", "write PNG frames (and run.mp4)"),
    Real("render.fps", "1/s", 10.0, 0.1, 120.0, "frames per simulated second"),
    Integer("render.width", 640, 16, 3840, "frame width [px]"),
    Integer("render.height", 360, 16, 2160, "frame height [px]"),
    Text("render.camera", "overview", "camera name in the model"),
    Choice("render.quality", "high", "fast|high",
           "high: sun shadows (1024 px map), 4x multisampling, 16-slice capsules; fast: no "
           "shadows, no anti-aliasing, 12 slices (about 2x the frame rate)"),
    Integer("render.threads", 0, 0, 16,
            "threads that draw and encode frames beside the simulation (0: one per hardware "
            "thread, at most 4); the frames do not depend on it"),
    Choice("metrics.ideal", "off", "off|on",
           "also solve the offline optimum on the run's own crane-tip heave (the controller's "
           "bounds; about the run's own time again) and report ideal_reduction and ideal_ratio"),
    Real("metrics.ideal_dt", "s", 0.05, 0.01, 1.0,
         "metrics.ideal: the optimum's sample interval (its QP has 3 variables per sample)"),
    Choice("controller.kind", "vs", "vs|vs_published|backstepping|off",
           "sets the ahc.controller kind (when given; otherwise the model's)"),
    Choice("controller.prediction", "on", "on|off",
           "SMOPA prediction of the MRU heave (when given; otherwise the model's)"),
    Real("mru.delay", "s", 0.5, 0.0, 5.0,
         "MRU delay; giving mru.* switches the controller to the MRU heave source"),
    Real("mru.noise", "m", 0.0, 0.0, 1.0, "MRU white noise (standard deviation)"),
    Choice("mru.kind", "position", "position|accelerometer",
           "MRU heave: as measured, or integrated from acceleration through a high-pass"),
    Real("mru.highpass_period", "s", 100.0, 1.0, 1000.0,
         "accelerometer MRU: corner period of its high-pass"),
    {"mru.position", "m", ParamKind::kText, 0, 0, 0, "[0, 0, 0]", "",
     "six-DOF vessel: the MRU's mounting point, vessel frame, each in [-500, 500] m (sets the "
     "ahc.controller's mru_x, mru_y, mru_z; inside a geom of the vessel's body)"},
    Real("mru.angle_noise", "rad", 0.0, 0.0, 0.1,
         "six-DOF vessel: white noise on the MRU's roll and pitch (standard deviation)"),
    Choice("controller.remote_heave", "on", "on|off",
           "six-DOF vessel: the crane tip's heave from the MRU's heave, roll and pitch through the "
           "nominal lever arm (off: the MRU's own heave)"),
    {"controller.lever_arm_error", "m", ParamKind::kText, 0, 0, 0, "[0, 0, 0]", "",
     "six-DOF vessel: error of the controller's nominal crane-tip position, each in [-100, 100] "
     "m (a mismatch case)"},
    Real("payload.mass", "kg", 4000.0, 1.0, 1.0e6,
         "mass of the body the rope ends at (when given; otherwise the model's); the rope's "
         "length, the cylinder's holding pressure and the controller's nominal mass follow"),
    Real("rope.length", "m", 1000.0, 1.0, 20000.0,
         "paid-out (unstretched) length of an ahc.rope below the sheave (when given; otherwise "
         "the model's): the payload is placed where it hangs at rest on that length"),
    Choice("valve.kind", "none", "none|constant|sine|square",
           "open-loop valve command of the ahc.cylinder actuator (none: centred)"),
    Real("valve.offset", "1", 0.0, -1.0, 1.0, "valve command: constant part"),
    Real("valve.amplitude", "1", 0.0, -1.0, 1.0, "valve command: amplitude of the sine/square"),
    Real("valve.frequency", "Hz", 0.5, 0.0, 200.0, "valve command: frequency of the sine/square"),
    Choice("fault.kind", "none",
           "none|pump_trip|stuck_valve|mru_freeze|mru_dropout|mru_spike|tension_sensor",
           "injected hardware fault (src/core/control/faults.h): the controller detects it and goes to its "
           "safe state"),
    Real("fault.time", "s", 0.0, 0.0, 1.0e6, "when the fault starts"),
    Real("fault.duration", "s", 2.0, 0.0, 1.0e6, "MRU freeze and dropout: how long"),
    Real("fault.size", "m", 0.5, -10.0, 10.0, "MRU spike: its offset"),
};

}  // namespace

void LimitYamlSize(const YAML::Node& root, const std::string& what) {
  // Aliases share nodes: a few hundred bytes can name 10^9 of them. Counted before anything
  // walks the tree, stopping at the limit.
  std::vector<YAML::Node> todo{root};
  long seen = 0;
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (++seen > kMaxYamlNodes) {
      FailConfig(what + ": more than " + std::to_string(kMaxYamlNodes) + " entries once its " +
                 "aliases (*name) are expanded; a scenario or a campaign has a few hundred");
    }
    if (n.IsSequence()) {
      for (const auto& item : n) todo.push_back(item);
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        todo.push_back(kv.first);
        todo.push_back(kv.second);
      }
    }
  }
}

void RejectDuplicateKeys(const YAML::Node& node, const std::string& prefix) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], prefix + "[" + std::to_string(i) + "].");
    }
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    const std::string key = prefix + (kv.first.IsScalar() ? kv.first.Scalar() : "?");
    const YAML::Mark mark = kv.first.Mark();
    if (const auto [it, fresh] = seen.emplace(key, mark); !fresh) {
      auto at = [](const YAML::Mark& m) {
        return std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
      };
      FailConfig(key + ": given twice (line:column " + at(it->second) + " and " + at(mark) +
                 "); give each key once");
    }
    RejectDuplicateKeys(kv.second, key + ".");
  }
}

namespace {

bool IsVectorKey(const std::string& key) {
  return key == "mru.position" || key == "controller.lever_arm_error";
}

// Flattens nested YAML maps into dotted keys; every leaf must be a scalar (a vector key's, a list
// of scalars).
void Flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>* out) {
  if (!node.IsMap()) {
    FailConfig((prefix.empty() ? std::string("scenario") : prefix) +
               ": expected a mapping of keys");
  }
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      Flatten(kv.second, key + ".", out);
    } else if (kv.second.IsScalar()) {
      out->emplace_back(key, kv.second.Scalar());
    } else if (kv.second.IsNull()) {
      FailConfig(key + ": no value given");
    } else if (kv.second.IsSequence() && IsVectorKey(key)) {
      // A vector ([x, y, z]) as its numbers separated by blanks.
      std::string joined;
      for (const auto& item : kv.second) {
        if (!item.IsScalar()) FailConfig(key + ": expected a list of numbers [x, y, z]");
        joined += (joined.empty() ? "" : " ") + item.Scalar();
      }
      out->emplace_back(key, joined);
    } else {
      FailConfig(key + ": expected a single value, not a list");
    }
  }
}

std::string KnownKeys() {
  std::string known;
  for (const ParamSpec& s : kScenarioSpecs) known += (known.empty() ? "" : ", ") + std::string(s.name);
  for (const ParamSpec& s : SeaStateParams::Specs()) known += ", sea." + std::string(s.name);
  for (const ParamSpec& s : VesselMotionParams::Specs()) known += ", vessel." + std::string(s.name);
  for (const ParamSpec& s : WaterParams::Specs()) known += ", sea." + std::string(s.name);
  for (const ParamSpec& s : PayloadHydroParams::Specs()) {
    known += ", payload." + std::string(s.name);
  }
  for (const ParamSpec& s : ValidityParams::Specs()) known += ", monitor." + std::string(s.name);
  for (const ParamSpec& s : WireRopeParams::Specs()) known += ", rope." + std::string(s.name);
  for (const ParamSpec& s : WinchParams::Specs()) known += ", winch." + std::string(s.name);
  return known;
}

std::vector<std::string> SplitKnownKeys() {
  std::vector<std::string> keys;
  std::stringstream in(KnownKeys());
  for (std::string k; std::getline(in, k, ',');) keys.push_back(k.substr(k.find_first_not_of(' ')));
  return keys;
}

}  // namespace

std::span<const ParamSpec> ScenarioSpecs() { return kScenarioSpecs; }

const ParamSpec* FindScenarioKey(std::string_view key) {
  auto find = [](std::span<const ParamSpec> specs, std::string_view name) -> const ParamSpec* {
    for (const ParamSpec& s : specs) if (s.name == name) return &s;
    return nullptr;
  };
  if (key.rfind("sea.", 0) == 0) {
    if (const ParamSpec* s = find(SeaStateParams::Specs(), key.substr(4))) return s;
    if (const ParamSpec* s = find(WaterParams::Specs(), key.substr(4))) return s;
  }
  if (key.rfind("payload.", 0) == 0) {
    if (const ParamSpec* s = find(PayloadHydroParams::Specs(), key.substr(8))) return s;
  }
  if (key.rfind("vessel.", 0) == 0) {
    if (const ParamSpec* s = find(VesselMotionParams::Specs(), key.substr(7))) return s;
  }
  if (key.rfind("monitor.", 0) == 0) {
    if (const ParamSpec* s = find(ValidityParams::Specs(), key.substr(8))) return s;
  }
  if (key.rfind("rope.", 0) == 0) {
    if (const ParamSpec* s = find(WireRopeParams::Specs(), key.substr(5))) return s;
  }
  if (key.rfind("winch.", 0) == 0) {
    if (const ParamSpec* s = find(WinchParams::Specs(), key.substr(6))) return s;
  }
  return find(kScenarioSpecs, key);
}

double ValveCommand::At(double t) const {
  const double phase = 2 * std::numbers::pi * frequency * t;
  switch (kind) {
    case Kind::kNone: return 0.0;
    case Kind::kConstant: return offset + amplitude;
    case Kind::kSine: return offset + amplitude * std::sin(phase);
    case Kind::kSquare: return offset + (std::sin(phase) >= 0 ? amplitude : -amplitude);
  }
  return 0.0;
}

namespace {

using Entries = std::vector<std::pair<std::string, std::string>>;

// The YAML's leaves, then the --set overrides (later entries win).
Entries CollectEntries(const std::string& yaml_text, const std::vector<std::string>& overrides) {
  Entries entries;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    LimitYamlSize(root, "scenario YAML");
    RejectDuplicateKeys(root, "");
    Flatten(root, "", &entries);
  } catch (const YAML::Exception& e) {
    FailConfig(std::string("scenario YAML: ") + e.what());
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      FailConfig("--set \"" + o + "\": expected key=value");
    }
    entries.emplace_back(o.substr(0, eq), o.substr(eq + 1));
  }
  return entries;
}

std::string ModelPath(const ParamSet& top, const std::string& base_dir) {
  if (!top.IsSet("model") || top.Text("model").empty()) {
    FailConfig("model: required, not given (an MJCF path relative to the scenario file)");
  }
  fs::path model = top.Text("model");
  if (model.is_relative()) model = fs::path(base_dir) / model;
  RequireInputFile(model.string(), "model = \"" + top.Text("model") + "\"", kMaxScenarioBytes,
                   model.lexically_normal().string());
  return fs::absolute(model).lexically_normal().string();
}

void ReadRun(const ParamSet& top, Scenario* s) {
  s->duration = top.Real("duration");
  // Not given: 20 s, or a third of a short run (so `--set duration=5` just works).
  s->settle = top.IsSet("settle") ? top.Real("settle") : std::min(20.0, s->duration / 3);
  if (s->settle >= s->duration) {
    FailConfig("settle = " + FormatNumber(s->settle) + ": must be below duration = " +
               FormatNumber(s->duration) + " s");
  }
  s->log_interval = top.Real("log.interval");
  s->render = top.Text("render.enabled") == "true";
  s->fps = top.Real("render.fps");
  s->width = static_cast<int>(top.Integer("render.width"));
  s->height = static_cast<int>(top.Integer("render.height"));
  s->camera = top.Text("render.camera");
  s->quality = top.Text("render.quality");
  s->render_threads = static_cast<int>(top.Integer("render.threads"));
  s->ideal_dt = top.Text("metrics.ideal") == "on" ? top.Real("metrics.ideal_dt") : 0.0;
  if (s->ideal_dt > 0 && s->duration / s->ideal_dt > kIdealMaxSamples) {
    FailConfig("metrics.ideal: duration = " + FormatNumber(s->duration) + " s at metrics.ideal_dt"
               " = " + FormatNumber(s->ideal_dt) + " s is " + FormatFigure(s->duration /
               s->ideal_dt) + " samples; allowed: at most " + FormatFigure(kIdealMaxSamples) +
               " (a longer ideal_dt, or a shorter run)");
  }
}

// A vector key ("x y z", from [x, y, z]) as three ahc.controller attributes, each checked
// against its declaration.
void SetVector(const ParamSet& top, const std::string& key, std::array<const char*, 3> names,
               std::vector<std::pair<std::string, std::string>>* out) {
  const std::string text = top.Text(key);
  // "x y z" (a YAML list, flattened), or "[x, y, z]" / "x,y,z" as typed in a --set.
  std::string blanks = text;
  std::replace_if(
      blanks.begin(), blanks.end(), [](char c) { return c == '[' || c == ']' || c == ','; }, ' ');
  std::istringstream in(blanks);
  std::vector<std::string> parts;
  for (std::string part; in >> part;) parts.push_back(part);
  ParamSet check(RemoteHeaveParams::Specs(), key + " ");
  if (parts.size() != 3) {
    FailConfig(key + " = \"" + text + "\": expected three numbers [x, y, z] in m (vessel frame)");
  }
  for (int i = 0; i < 3; ++i) {
    check.Set(names[i], parts[i]);  // names the key, the value and the range
    out->emplace_back(names[i], parts[i]);
  }
}

// The plugin attributes the scenario overrides: controller, MRU, payload; the open-loop valve.
// off_by_override: a --set controller.kind=off on a scenario that measures through an MRU (the
// same run uncompensated): its mru.* keys are moot, not a contradiction, and are left out.
void ReadOverrides(const ParamSet& top, bool off_by_override, Scenario* s) {
  if (top.IsSet("controller.kind")) s->controller.emplace_back("kind", top.Text("controller.kind"));
  if (top.IsSet("controller.prediction")) {
    s->controller.emplace_back("prediction", top.Text("controller.prediction"));
  }
  // Any mru.* key switches the controller to the MRU heave source.
  bool mru = false;
  for (const char* key : {"delay", "noise", "kind", "highpass_period", "angle_noise"}) {
    const std::string name = std::string("mru.") + key;
    if (!top.IsSet(name) || off_by_override) continue;
    mru = true;
    s->controller.emplace_back(std::string("mru_") + key, top.ValueText(name));
  }
  if (top.IsSet("mru.position") && !off_by_override) {
    mru = true;
    SetVector(top, "mru.position", {"mru_x", "mru_y", "mru_z"}, &s->controller);
  }
  if (mru) s->controller.emplace_back("heave_source", "mru");
  if (top.IsSet("controller.remote_heave")) {
    s->controller.emplace_back("remote_heave", top.Text("controller.remote_heave"));
  }
  if (top.IsSet("controller.lever_arm_error")) {
    SetVector(top, "controller.lever_arm_error",
              {"lever_arm_error_x", "lever_arm_error_y", "lever_arm_error_z"}, &s->controller);
  }
  if (top.IsSet("payload.mass")) s->payload.emplace_back("mass", top.ValueText("payload.mass"));
  if (top.IsSet("rope.length")) s->rope.emplace_back("length", top.ValueText("rope.length"));
  // fault.*: the plant's own faults on the cylinder, the MRU's and the tension signal's on the
  // controller (which measures through them).
  const std::string& fault = top.Text("fault.kind");
  const std::string time = top.ValueText("fault.time");
  if (fault == "pump_trip" || fault == "stuck_valve") {
    s->cylinder = {{"fault", fault}, {"fault_time", time}};
  } else if (fault.rfind("mru_", 0) == 0) {
    s->controller.emplace_back("mru_fault", fault.substr(4));
    s->controller.emplace_back("mru_fault_time", time);
    if (top.IsSet("fault.duration")) {
      s->controller.emplace_back("mru_fault_duration", top.ValueText("fault.duration"));
    }
    if (top.IsSet("fault.size")) {
      s->controller.emplace_back("mru_fault_size", top.ValueText("fault.size"));
    }
  } else if (fault == "tension_sensor") {
    s->controller.emplace_back("tension_fault", "lost");
    s->controller.emplace_back("tension_fault_time", time);
  }
  if (fault == "none" && (top.IsSet("fault.time") || top.IsSet("fault.duration") ||
                          top.IsSet("fault.size"))) {
    FailConfig("fault.time/duration/size given without fault.kind: name the fault to inject");
  }
  const std::string& valve = top.Text("valve.kind");
  s->valve.kind = valve == "none"       ? ValveCommand::Kind::kNone
                  : valve == "constant" ? ValveCommand::Kind::kConstant
                  : valve == "sine"     ? ValveCommand::Kind::kSine
                                        : ValveCommand::Kind::kSquare;
  s->valve.offset = top.Real("valve.offset");
  s->valve.amplitude = top.Real("valve.amplitude");
  s->valve.frequency = top.Real("valve.frequency");
}

// The sea section, validated as a whole (cross-checks) even though the model applies it; a
// file's path resolved and its record checked to cover the run. A --set sea.kind=... switches the
// sea: the file's keys of another kind are moot and left out (the same keys in one source
// contradict each other: Case refuses them).
// A --set (or a campaign's) sea.spectrum switches the spectrum as sea.kind switches the kind:
// the file's keys that the new spectrum does not read (a JONSWAP gamma under a Torsethaugen sea)
// are moot and left out. In one source they contradict each other (SeaStateParams refuses them).
ParamSet WithoutMootSpectrumKeys(const ParamSet& sea, const std::set<std::string>& set_keys) {
  if (!set_keys.count("sea.spectrum")) return sea;
  const std::vector<const char*> unread = SpectrumUnreadKeys(sea.Text("spectrum"));
  ParamSet out(sea.specs(), sea.prefix());
  for (const ParamSpec& spec : sea.specs()) {
    if (!sea.IsSet(spec.name)) continue;
    const bool moot = !set_keys.count("sea." + std::string(spec.name)) &&
                      std::any_of(unread.begin(), unread.end(),
                                  [&](const char* k) { return spec.name == k; });
    if (!moot) out.Set(spec.name, sea.ValueText(spec.name));
  }
  return out;
}

void ReadSea(const ParamSet& given, const std::string& base_dir,
             const std::set<std::string>& set_keys, Scenario* s) {
  const ParamSet sea = WithoutMootSpectrumKeys(given, set_keys);
  SeaStateParams sea_params = SeaStateParams::From(sea);
  std::error_code ec;
  const bool kind_set = set_keys.count("sea.kind") > 0;
  for (const ParamSpec& spec : SeaStateParams::Specs()) {
    if (!sea.IsSet(spec.name)) continue;
    const std::string owner = SeaKeyKind(std::string(spec.name));
    if (kind_set && !owner.empty() && owner != sea.Text("kind") &&
        !set_keys.count("sea." + std::string(spec.name))) {
      continue;
    }
    std::string value = sea.ValueText(spec.name);
    if (spec.name == "file") {
      fs::path f = value;
      if (f.is_relative()) f = fs::path(base_dir) / f;
      RequireInputFile(f.string(), "sea.file = \"" + value + "\"", kMaxRecordBytes,
                       f.lexically_normal().string());
      value = fs::absolute(f).lexically_normal().string();
      sea_params.file = value;
    }
    s->sea.emplace_back(std::string(spec.name), value);
  }
  if (sea_params.kind == SeaStateParams::Kind::kFile && sea.IsSet("file")) {
    const HeaveRecord rec = HeaveRecord::Read(sea_params.file, "sea.file");  // malformed rows
    rec.CheckPlausible(sea.Text("file"), "sea.file", sea_params.max_velocity,
                       sea_params.max_acceleration);
    if (rec.t.back() < s->duration) {
      FailConfig("sea.file = \"" + sea.Text("file") + "\": record ends at t = " +
                 FormatNumber(rec.t.back()) + " s, before duration = " +
                 FormatNumber(s->duration) + " s");
    }
  }
}

// vessel.*: the ahc.vessel's motion attributes; an RAO table resolved like sea.file and read
// whole (a malformed table is refused before the run).
void ReadVessel(const ParamSet& vessel, const std::string& base_dir, Scenario* s) {
  for (const ParamSpec& spec : VesselMotionParams::Specs()) {
    if (!vessel.IsSet(spec.name)) continue;
    std::string value = vessel.ValueText(spec.name);
    if (spec.name == "rao_file" && !value.empty()) {
      fs::path f = value;
      if (f.is_relative()) f = fs::path(base_dir) / f;
      RequireInputFile(f.string(), "vessel.rao_file = \"" + value + "\"", kMaxScenarioBytes,
                       f.lexically_normal().string());
      value = fs::absolute(f).lexically_normal().string();
      RaoTable::Read(value, "vessel.rao_file");
    }
    s->sea.emplace_back(std::string(spec.name), value);
  }
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& base_dir,
                       const std::vector<std::string>& overrides) {
  ParamSet top(kScenarioSpecs, "");
  ParamSet sea(SeaStateParams::Specs(), "sea.");
  // The ahc.water's attributes: the water under sea.*, the payload's hydrodynamics under
  // payload.* (the core's declarations, checked here as in the plugin).
  ParamSet water(WaterParams::Specs(), "sea.");
  ParamSet hydro(PayloadHydroParams::Specs(), "payload.");
  ParamSet vessel(VesselMotionParams::Specs(), "vessel.");
  ParamSet monitor(ValidityParams::Specs(), "monitor.");
  // rope.* and winch.*: the ahc.rope's and ahc.winch's own attributes (when given; otherwise
  // the model's), declared once in the core.
  ParamSet rope(WireRopeParams::Specs(), "rope.");
  ParamSet winch(WinchParams::Specs(), "winch.");
  bool off_by_override = false;
  std::set<std::string> set_keys;  // the keys the overrides give
  for (const std::string& o : overrides) {
    off_by_override |= o == "controller.kind=off";
    set_keys.insert(o.substr(0, o.find('=')));
  }
  for (const auto& [key, value] : CollectEntries(yaml_text, overrides)) {
    if (key.rfind("monitor.", 0) == 0 && monitor.Has(key.substr(8))) {
      monitor.Set(key.substr(8), value);
    } else if (key.rfind("sea.", 0) == 0 && sea.Has(key.substr(4))) {
      sea.Set(key.substr(4), value);
    } else if (key.rfind("vessel.", 0) == 0 && vessel.Has(key.substr(7))) {
      vessel.Set(key.substr(7), value);
    } else if (key.rfind("sea.", 0) == 0 && water.Has(key.substr(4))) {
      water.Set(key.substr(4), value);
    } else if (key.rfind("payload.", 0) == 0 && hydro.Has(key.substr(8))) {
      hydro.Set(key.substr(8), value);
    } else if (key.rfind("rope.", 0) == 0 && rope.Has(key.substr(5))) {
      rope.Set(key.substr(5), value);
    } else if (key.rfind("winch.", 0) == 0 && winch.Has(key.substr(6))) {
      winch.Set(key.substr(6), value);
    } else if (top.Has(key)) {
      top.Set(key, value);
    } else {
      // A section given a value ("sea: 5"), or a value given a mapping ("sea.kind: {..}").
      const std::string section = key + ".";
      std::string members;
      for (const std::string& k : SplitKnownKeys()) {
        if (k.rfind(section, 0) == 0) members += (members.empty() ? "" : ", ") + k;
        if (key.rfind(k + ".", 0) == 0) {
          FailConfig(k + ": expected a single value, not a mapping (it has no key \"" +
                     key.substr(k.size() + 1) + "\")");
        }
      }
      if (!members.empty()) {
        FailConfig(key + " = \"" + value + "\": " + key + " is a section, not a value; give a " +
                   "mapping of its keys (" + members + ")");
      }
      FailConfig(key + ": unknown scenario key (known: " + KnownKeys() + ")");
    }
  }
  Scenario s;
  s.model = ModelPath(top, base_dir);
  ReadRun(top, &s);
  ReadOverrides(top, off_by_override, &s);
  ReadSea(sea, base_dir, set_keys, &s);
  ReadVessel(vessel, base_dir, &s);
  s.monitor = ValidityParams::From(monitor);
  WaterParams::From(water);  // its cross-key rules, by the scenario's key names
  for (const ParamSpec& spec : ValidityParams::Specs()) {
    s.monitor_text.emplace_back(std::string(spec.name), monitor.ValueText(spec.name));
  }
  for (const ParamSpec& spec : WireRopeParams::Specs()) {
    if (rope.IsSet(spec.name)) {
      s.rope.emplace_back(std::string(spec.name), rope.ValueText(spec.name));
    }
  }
  for (const ParamSpec& spec : WinchParams::Specs()) {
    if (winch.IsSet(spec.name)) {
      s.winch.emplace_back(std::string(spec.name), winch.ValueText(spec.name));
    }
  }
  for (const ParamSet* set : {&water, &hydro}) {
    for (const ParamSpec& spec : set == &water ? WaterParams::Specs()
                                               : PayloadHydroParams::Specs()) {
      if (set->IsSet(spec.name)) s.water.emplace_back(std::string(spec.name), set->ValueText(spec.name));
    }
  }
  return s;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  RequireInputFile(path, "scenario \"" + path + "\"", kMaxScenarioBytes);
  std::ifstream in(path);
  if (!in) FailConfig("scenario \"" + path + "\": cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  const std::string dir = fs::absolute(fs::path(path)).parent_path().string();
  Scenario s = ParseScenario(text.str(), dir, overrides);
  s.path = path;
  return s;
}

}  // namespace ahc::app
