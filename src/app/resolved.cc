#include "src/app/resolved.h"

#include <algorithm>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/app/roles.h"
#include "src/core/base/params.h"
#include "src/core/rope/winch.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sea/vessel_motion.h"
#include "src/core/sea/water.h"
#include "src/core/sensing/predictor.h"

namespace ahc::app {
namespace {

// YAML scalar: quoted where it is text.
std::string Scalar(const ParamSpec& spec, const std::string& value) {
  if (spec.kind == ParamKind::kText || spec.kind == ParamKind::kChoice) return "\"" + value + "\"";
  return value;
}

class Writer {
 public:
  void Key(const std::string& key, const std::string& value) {
    out_ << key << ": " << value << "\n";
  }
  // Every attribute of `specs` of a plugin instance, as `prefix` + name (without `strip`).
  void Plugin(const mjModel* m, int instance, std::span<const ParamSpec> specs,
              const std::string& plugin, const std::string& prefix,
              const std::string& strip = "",
              const std::function<bool(const ParamSpec&)>& keep = nullptr) {
    const ParamSet set = plugin::ReadConfig(m, instance, specs, plugin);
    for (const ParamSpec& spec : specs) {
      if (keep && !keep(spec)) continue;
      const std::string value = set.ValueText(spec.name);
      if (spec.kind == ParamKind::kText && value.empty()) continue;  // none given
      std::string name(spec.name);
      if (!strip.empty() && name.rfind(strip, 0) == 0) name = name.substr(strip.size());
      Key(prefix + name, Scalar(spec, value));
    }
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

}  // namespace

std::string ResolvedScenarioYaml(const Scenario& s, const mjModel* m, const mjData* d,
                                 const std::string& model) {
  Writer w;
  w.Key("model", "\"" + model + "\"");
  w.Key("duration", FormatNumber(s.duration));
  w.Key("settle", FormatNumber(s.settle));
  w.Key("log.interval", FormatNumber(s.log_interval));
  w.Key("render.enabled", s.render ? "\"true\"" : "\"false\"");
  w.Key("render.fps", FormatNumber(s.fps));
  w.Key("render.width", std::to_string(s.width));
  w.Key("render.height", std::to_string(s.height));
  w.Key("render.camera", "\"" + s.camera + "\"");
  w.Key("render.quality", "\"" + s.quality + "\"");
  w.Key("render.threads", std::to_string(s.render_threads));
  static constexpr const char* kValve[] = {"none", "constant", "sine", "square"};
  w.Key("valve.kind", std::string("\"") + kValve[static_cast<int>(s.valve.kind)] + "\"");
  w.Key("valve.offset", FormatNumber(s.valve.offset));
  w.Key("valve.amplitude", FormatNumber(s.valve.amplitude));
  w.Key("valve.frequency", FormatNumber(s.valve.frequency));
  for (const auto& [name, value] : s.monitor_text) {
    for (const ParamSpec& spec : ValidityParams::Specs()) {
      if (spec.name == name) w.Key("monitor." + name, Scalar(spec, value));
    }
  }
  if (const int v = FirstInstance(m, "ahc.vessel"); v >= 0) {
    // The keys of the sea's own kind and the common ones: another kind's would be moot (and
    // are refused as a contradiction).
    const ParamSet sea = plugin::ReadConfig(m, v, SeaStateParams::Specs(), "ahc.vessel");
    const std::string kind = sea.Text("kind");
    const std::vector<const char*> unread = SpectrumUnreadKeys(sea.Text("spectrum"));
    w.Plugin(m, v, SeaStateParams::Specs(), "ahc.vessel", "sea.", "",
             [&](const ParamSpec& spec) {
               const std::string owner = SeaKeyKind(std::string(spec.name));
               const bool read = kind != "irregular" ||
                                 std::none_of(unread.begin(), unread.end(),
                                              [&](const char* k) { return spec.name == k; });
               return (owner.empty() || owner == kind) && read;
             });
    // vessel.motion; the RAO table is the model's (model.xml names the run folder's copy).
    const ParamSet motion =
        plugin::ReadConfig(m, v, VesselMotionParams::Specs(), "ahc.vessel");
    w.Key("vessel.motion", "\"" + motion.Text("motion") + "\"");
  }
  if (const int c = FirstInstance(m, "ahc.controller"); c >= 0) {
    const ParamSet ctrl = plugin::ReadConfig(m, c, ControllerParams::Specs(), "ahc.controller");
    const ParamSet map = plugin::ReadConfig(m, c, plugin::kControllerMapping, "ahc.controller");
    w.Key("controller.kind", "\"" + ctrl.Text("kind") + "\"");
    w.Key("controller.prediction", "\"" + map.Text("prediction") + "\"");
    // mru.* only where the controller uses the MRU: giving one switches the heave source.
    if (map.Text("heave_source") == "mru") {
      const ParamSet mru = plugin::ReadConfig(m, c, MruParams::Specs(), "ahc.controller");
      for (const char* key : {"delay", "noise", "kind", "highpass_period"}) {
        w.Key(std::string("mru.") + key, mru.ValueText(std::string("mru_") + key));
      }
    }
    // The six-DOF vessel's remote heave: the MRU's mounting and the nominal lever arm.
    const ParamSet rh = plugin::ReadConfig(m, c, RemoteHeaveParams::Specs(), "ahc.controller");
    auto vec = [&](const char* x, const char* y, const char* z) {
      return "[" + rh.ValueText(x) + ", " + rh.ValueText(y) + ", " + rh.ValueText(z) + "]";
    };
    if (map.Text("heave_source") == "mru") {
      w.Key("mru.position", vec("mru_x", "mru_y", "mru_z"));
      w.Key("mru.angle_noise", rh.ValueText("mru_angle_noise"));
    }
    w.Key("controller.remote_heave", "\"" + rh.Text("remote_heave") + "\"");
    w.Key("controller.lever_arm_error",
          vec("lever_arm_error_x", "lever_arm_error_y", "lever_arm_error_z"));
  }
  if (const int r = FirstInstance(m, "ahc.rope"); r >= 0) {
    const ParamSet rope = plugin::ReadConfig(m, r, WireRopeParams::Specs(), "ahc.rope");
    const Column paid = FindColumn(m, "paid_out");
    if (paid.sensor >= 0) w.Key("rope.length", FormatNumber(d->sensordata[paid.adr]));
    for (const char* key : {"segments", "diameter", "ea", "mass_per_length", "mbl",
                            "damping_ratio"}) {
      w.Key(std::string("rope.") + key, rope.ValueText(key));
    }
    const ParamSet map = plugin::ReadConfig(m, r, plugin::kRopeMapping, "ahc.rope");
    const int hook = mj_name2id(m, mjOBJ_SITE, map.Text("hook").c_str());
    if (hook >= 0) {
      w.Key("payload.mass", FormatNumber(m->body_subtreemass[m->site_bodyid[hook]]));
    }
  }
  if (const int wi = FirstInstance(m, "ahc.winch"); wi >= 0) {
    w.Plugin(m, wi, WinchParams::Specs(), "ahc.winch", "winch.");
  }
  if (const int wa = FirstInstance(m, "ahc.water"); wa >= 0) {
    w.Plugin(m, wa, WaterParams::Specs(), "ahc.water", "sea.");
    w.Plugin(m, wa, PayloadHydroParams::Specs(), "ahc.water", "payload.");
  }
  return w.str();
}

}  // namespace ahc::app
