#include "plugin/hydraulics/cylinder_sensor.h"

#include <cmath>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/control/controller.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cylinder_sensor";

}  // namespace

std::unique_ptr<CylinderSensor> CylinderSensor::Create(const mjModel* m, int instance) {
  const ParamSet set = ReadConfig(m, instance, kCylinderSensorAttributes, kName);
  const std::string attr = std::string(kName) + " attribute 'actuator'";
  const int actuator = RequireId(m, mjOBJ_ACTUATOR, set.Text("actuator"), attr);
  const int cylinder = m->actuator_plugin[actuator];
  const mjpPlugin* p = cylinder >= 0 ? mjp_getPluginAtSlot(m->plugin[cylinder]) : nullptr;
  if (!p || std::string(p->name) != "ahc.cylinder") {
    FailConfig(attr + " = \"" + set.Text("actuator") + "\": not an ahc.cylinder actuator");
  }
  int adr = -1;
  for (int j = 0; j < m->nsensor; ++j) {
    if (m->sensor_type[j] != mjSENS_PLUGIN || m->sensor_plugin[j] != instance) continue;
    if (adr >= 0) FailConfig(std::string(kName) + ": one sensor per instance");
    adr = m->sensor_adr[j];
  }
  const CylinderWiring w = CylinderActuator::Wire(m, cylinder);
  return std::unique_ptr<CylinderSensor>(new CylinderSensor(
      CylinderActuator::PlantModel(m, cylinder), w, cylinder, m->jnt_dofadr[w.joint], adr));
}

void CylinderSensor::Compute(const mjModel* m, mjData* d, int, int) const {
  if (sensor_adr_ < 0) return;
  const CylinderState s = CylinderActuator::ReadState(m, d, cylinder_instance_);
  const bool ctrl = wiring_.controller >= 0;
  const ControllerOutputs out =
      ctrl ? ControllerBlock::Outputs(m, d, wiring_.controller) : ControllerOutputs{};
  const MruSample mru = ctrl ? ControllerBlock::Mru(m, d, wiring_.controller) : MruSample{};
  const double nan = std::nan("");
  mjtNum* value = d->sensordata + sensor_adr_;
  for (int i = 0; i < kCylinderQuantityCount; ++i) {
    double v = 0;
    switch (kCylinderQuantities[i].id) {
      case CylinderQuantity::kPCap: v = s.p_cap; break;
      case CylinderQuantity::kPRod: v = s.p_rod; break;
      case CylinderQuantity::kValveCmd: v = CylinderActuator::ValveCommand(m, d, wiring_); break;
      case CylinderQuantity::kSpool: v = s.spool; break;
      case CylinderQuantity::kCylinderForce: v = plant_.HydraulicForce(s); break;
      case CylinderQuantity::kFrictionForce: v = plant_.FrictionForce(s, d->qvel[dof_adr_]); break;
      case CylinderQuantity::kCtrlMode: v = ctrl ? out.mode : nan; break;
      case CylinderQuantity::kFrictionEst: v = ctrl ? out.friction_est : nan; break;
      case CylinderQuantity::kPositionRef: v = ctrl ? out.position_ref : nan; break;
      case CylinderQuantity::kVelocityRef: v = ctrl ? out.phi2 : nan; break;
      case CylinderQuantity::kHeaveInput: v = ctrl ? out.heave : nan; break;
      case CylinderQuantity::kHeaveMeasured: v = ctrl ? mru.measured : nan; break;
      case CylinderQuantity::kHeavePred: v = ctrl ? mru.pred : nan; break;
      case CylinderQuantity::kFault: v = ctrl ? out.fault : nan; break;
      case CylinderQuantity::kValveGainEst: v = ctrl ? out.valve_gain : nan; break;
    }
    value[i] = v;
  }
}

void CylinderSensor::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<CylinderSensor>(kName, mjPLUGIN_SENSOR, mjSTAGE_VEL);
  plugin.nsensordata = +[](const mjModel*, int, int) { return kCylinderQuantityCount; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
