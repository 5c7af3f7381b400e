#include <mujoco/mjplugin.h>

#include "plugin/cable/cable.h"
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
