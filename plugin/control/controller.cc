#include "plugin/control/controller.h"

#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.controller";

std::vector<const char*> Attributes() {
  std::vector<const char*> names = AttributeNames(ControllerParams::Specs());
  for (const char* n : AttributeNames(kControllerMapping)) names.push_back(n);
  return names;
}

}  // namespace

ControllerParams ControllerBlock::Parse(const mjModel* m, int instance) {
  return ControllerParams::From(ReadConfig(m, instance, ControllerParams::Specs(), kName));
}

std::unique_ptr<ControllerBlock> ControllerBlock::Create(const mjModel* m, int instance) {
  Parse(m, instance);
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  if (!map.Text("heave_joint").empty()) {
    RequireId(m, mjOBJ_JOINT, map.Text("heave_joint"), std::string(kName) + " attribute 'heave_joint'");
  }
  if (!map.Text("tension_sensor").empty()) {
    RequireId(m, mjOBJ_SENSOR, map.Text("tension_sensor"),
              std::string(kName) + " attribute 'tension_sensor'");
  }
  return std::unique_ptr<ControllerBlock>(new ControllerBlock());
}

void ControllerBlock::Reset(mjtNum* state) {
  for (int i = 0; i < kStateSize; ++i) state[i] = 0;
  state[3] = kOffMode;
  state[kMode] = kOffMode;
}

void ControllerBlock::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags = 0;  // a parameter block with state; ahc.cylinder runs it
  static const std::vector<const char*> attributes = Attributes();
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<ControllerBlock>(&plugin);
  plugin.nstate = +[](const mjModel*, int) { return kStateSize; };
  plugin.reset = +[](const mjModel*, mjtNum* state, void*, int) { Reset(state); };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
