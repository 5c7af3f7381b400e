#include <mujoco/mjplugin.h>

#include "plugin/cable/cable.h"
#include "plugin/config.h"
#include "plugin/cable/rope.h"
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
