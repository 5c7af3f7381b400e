#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mjplugin.h>

#include "plugin/cable/cable.h"
#include "plugin/cable/rope.h"
#include "plugin/config.h"
#include "plugin/control/controller.h"
#include "plugin/hydraulics/cylinder.h"
#include "plugin/hydraulics/cylinder_sensor.h"
#include "plugin/sensor/heave.h"
#include "plugin/vessel/vessel.h"
#include "plugin/water/water.h"
#include "plugin/winch/winch.h"

namespace ahc::plugin {

mjPLUGIN_LIB_INIT(ahc) {
  Vessel::RegisterPlugin();
  Cable::RegisterPlugin();
  Rope::RegisterPlugin();
  WinchPlugin::RegisterPlugin();
  HeaveSensor::RegisterPlugin();
  CylinderActuator::RegisterPlugin();
  CylinderSensor::RegisterPlugin();
  ControllerBlock::RegisterPlugin();
  Water::RegisterPlugin();
}

}  // namespace ahc::plugin

// For loaders outside C++ (ahc_mujoco.load_model, through ctypes): 1 where an empty value of the
// attribute is its declared default, 0 where an empty value would silently replace one.
extern "C" __attribute__((visibility("default"))) int ahc_empty_means_default(const char* plugin,
                                                                              const char* key) {
  return plugin && key && ahc::plugin::EmptyMeansDefault(plugin, key) ? 1 : 0;
}

// For `ahc params`: the attributes of plugin instance `instance` that were given as 0 and derived
// at load, as "key=value" lines (17 significant digits), in out (size bytes, NUL-terminated).
// Returns the length the text needs (>= size: truncated), or -1 with the reason in out.
extern "C" __attribute__((visibility("default"))) int ahc_derived_attributes(const mjModel* m,
                                                                             int instance,
                                                                             char* out, int size) {
  using Values = std::vector<std::pair<std::string, double>>;
  std::string text;
  int status = 0;
  try {
    if (!m || instance < 0 || instance >= m->nplugin) {
      throw std::invalid_argument("no such instance");
    }
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[instance]);
    const std::string name = p && p->name ? p->name : "";
    Values values;
    if (name == "ahc.controller") values = ahc::plugin::ControllerBlock::Derived(m, instance);
    if (name == "ahc.cylinder") values = ahc::plugin::CylinderActuator::Derived(m, instance);
    if (name == "ahc.cable") values = ahc::plugin::Cable::Derived(m, instance);
    if (name == "ahc.rope") values = ahc::plugin::Rope::Derived(m, instance);
    char number[32];
    for (const auto& [key, value] : values) {
      std::snprintf(number, sizeof(number), "%.17g", value);
      text += key + "=" + number + "\n";
    }
  } catch (const std::exception& e) {
    text = e.what();
    status = -1;
  }
  if (out && size > 0) {
    const size_t n = std::min(text.size(), static_cast<size_t>(size - 1));
    std::memcpy(out, text.data(), n);
    out[n] = '\0';
  }
  return status < 0 ? -1 : static_cast<int>(text.size());
}
