#include "plugin/hydraulics/cylinder_sensor.h"

#include <algorithm>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/control/controller.h"
#include "plugin/hydraulics/cylinder.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cylinder_sensor";

}  // namespace

std::unique_ptr<CylinderSensor> CylinderSensor::Create(const mjModel* m, int instance) {
  const ParamSet set = ReadConfig(m, instance, kCylinderSensorAttributes, kName);
  const std::string& q = set.Text("quantity");
  const Quantity quantity = q == "p_cap"            ? Quantity::kPCap
                            : q == "p_rod"          ? Quantity::kPRod
                            : q == "valve_cmd"      ? Quantity::kValveCmd
                            : q == "spool"          ? Quantity::kSpool
                            : q == "cylinder_force" ? Quantity::kCylinderForce
                            : q == "friction_force" ? Quantity::kFrictionForce
                            : q == "ctrl_mode"      ? Quantity::kCtrlMode
                            : q == "friction_est"   ? Quantity::kFrictionEst
                            : q == "position_ref"   ? Quantity::kPositionRef
                            : q == "velocity_ref"   ? Quantity::kVelocityRef
                            : q == "heave_input"    ? Quantity::kHeaveInput
                            : q == "heave_measured" ? Quantity::kHeaveMeasured
                                                    : Quantity::kHeavePred;
  const std::string attr = std::string(kName) + " attribute 'actuator'";
  const int actuator = RequireId(m, mjOBJ_ACTUATOR, set.Text("actuator"), attr);
  const int cylinder = m->actuator_plugin[actuator];
  const mjpPlugin* p = cylinder >= 0 ? mjp_getPluginAtSlot(m->plugin[cylinder]) : nullptr;
  if (!p || std::string(p->name) != "ahc.cylinder") {
    FailConfig(attr + " = \"" + set.Text("actuator") + "\": not an ahc.cylinder actuator");
  }
  int adr = -1;
  for (int j = 0; j < m->nsensor; ++j) {
    if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) adr = m->sensor_adr[j];
  }
  return std::unique_ptr<CylinderSensor>(new CylinderSensor(quantity, cylinder, adr));
}

void CylinderSensor::Compute(const mjModel* m, mjData* d, int, int) const {
  if (sensor_adr_ < 0) return;
  const auto& act = InstanceOf<CylinderActuator>(d, cylinder_instance_);
  const CylinderState s = act.State(m, d, cylinder_instance_);
  double value = 0;
  switch (quantity_) {
    case Quantity::kPCap: value = s.p_cap; break;
    case Quantity::kPRod: value = s.p_rod; break;
    case Quantity::kValveCmd: value = act.Command(m, d); break;
    case Quantity::kSpool: value = s.spool; break;
    case Quantity::kCylinderForce: value = act.cylinder().HydraulicForce(s); break;
    case Quantity::kFrictionForce: value = act.cylinder().FrictionForce(s, act.Velocity(d)); break;
    case Quantity::kCtrlMode: value = act.ControllerValue(m, d, ControllerBlock::kMode); break;
    case Quantity::kFrictionEst:
      value = act.ControllerValue(m, d, ControllerBlock::kFrictionEst);
      break;
    case Quantity::kPositionRef:
      value = act.ControllerValue(m, d, ControllerBlock::kPositionRef);
      break;
    case Quantity::kVelocityRef: value = act.ControllerValue(m, d, ControllerBlock::kPhi2); break;
    case Quantity::kHeaveInput: value = act.ControllerValue(m, d, ControllerBlock::kHeave); break;
    case Quantity::kHeaveMeasured:
      value = act.MruValue(m, d, ControllerBlock::kMruMeasured);
      break;
    case Quantity::kHeavePred: value = act.MruValue(m, d, ControllerBlock::kMruPred); break;
  }
  d->sensordata[sensor_adr_] = value;
}

void CylinderSensor::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags |= mjPLUGIN_SENSOR;
  plugin.needstage = mjSTAGE_ACC;
  static const std::vector<const char*> attributes = PluginAttributeNames(kName);
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<CylinderSensor>(&plugin);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
