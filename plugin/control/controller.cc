#include "plugin/control/controller.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.controller";

}  // namespace

ControllerParams ControllerBlock::Parse(const mjModel* m, int instance) {
  return ControllerParams::From(ReadConfig(m, instance, ControllerParams::Specs(), kName));
}

ControllerBlock::MruLayout ControllerBlock::Layout(const mjModel* m, int instance) {
  MruLayout l;
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  l.enabled = map.Text("heave_source") == "mru";
  l.mru = MruParams::From(ReadConfig(m, instance, MruParams::Specs(), kName));
  l.predictor = PredictorParams::From(ReadConfig(m, instance, PredictorParams::Specs(), kName));
  l.predictor.sample_rate = l.mru.sample_rate;
  l.predictor.horizon = map.Text("prediction") == "on" ? l.mru.delay : 0.0;
  const double d = l.mru.delay * l.mru.sample_rate;
  l.delay = static_cast<int>(std::lround(d));
  if (std::abs(d - l.delay) > 1e-6 * std::max(1.0, d)) {
    FailConfig(std::string(kName) + " attribute mru_delay = " + FormatNumber(l.mru.delay) +
               " s: must be a multiple of the MRU sample period " +
               FormatNumber(1.0 / l.mru.sample_rate) + " s");
  }
  l.line = MruParams::LineSize(l.delay);
  l.predictor_state = l.enabled ? SmopaPredictor(l.predictor).StateSize() : 0;
  return l;
}

std::unique_ptr<ControllerBlock> ControllerBlock::Create(const mjModel* m, int instance) {
  Parse(m, instance);
  Layout(m, instance);
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  if (!map.Text("heave_joint").empty()) {
    RequireId(m, mjOBJ_JOINT, map.Text("heave_joint"), std::string(kName) + " attribute 'heave_joint'");
  }
  if (!map.Text("tension_sensor").empty()) {
    RequireId(m, mjOBJ_SENSOR, map.Text("tension_sensor"),
              std::string(kName) + " attribute 'tension_sensor'");
  }
  return std::unique_ptr<ControllerBlock>(new ControllerBlock(Layout(m, instance)));
}

ControllerBlock::ControllerBlock(MruLayout layout) : layout_(std::move(layout)) {
  if (layout_.enabled) {
    SmopaPredictor predictor(layout_.predictor);
    predictor_initial_.resize(predictor.StateSize());
    predictor.Save(predictor_initial_.data());
  }
}

void ControllerBlock::Reset(mjtNum* state) const {
  for (int i = 0; i < kStateSize + layout_.size(); ++i) state[i] = 0;
  ControllerState::Initial().Save(state);
  state[kMode] = kOffMode;
  if (layout_.enabled) {
    // The predictor's own initial state (history empty, pre-lock model), not zeros.
    std::copy(predictor_initial_.begin(), predictor_initial_.end(),
              state + kStateSize + kMruLine + layout_.line);
  }
}

void ControllerBlock::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags = 0;  // a parameter block with state; ahc.cylinder runs it
  static const std::vector<const char*> attributes = PluginAttributeNames(kName);
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<ControllerBlock>(&plugin);
  plugin.nstate = +[](const mjModel* m, int instance) {
    try {
      return kStateSize + Layout(m, instance).size();
    } catch (const ConfigError&) {
      return kStateSize;  // init reports the error
    }
  };
  plugin.reset = +[](const mjModel*, mjtNum* state, void* data, int) {
    if (data) reinterpret_cast<const ControllerBlock*>(data)->Reset(state);  // null: left out (scratch)
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
