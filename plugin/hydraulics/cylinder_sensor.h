// ahc.cylinder_sensor: every measured quantity of an ahc.cylinder actuator and its controller.
//
// Contract
//   <sensor><plugin name=... plugin="ahc.cylinder_sensor"> with config `actuator` (the
//     ahc.cylinder actuator's name). One sensor per actuator gives all of kCylinderQuantities
//     (plugin/attributes.h, the only list), in that order: p_cap, p_rod, valve_cmd, spool,
//     cylinder_force, friction_force (the plant), then ctrl_mode, friction_est, position_ref,
//     velocity_ref, heave_input (NaN when open loop), heave_measured, heave_pred (equal to
//     heave_input unless heave_source = mru).
//   Stage: velocity. Everything is the state at the step's start; only friction_force needs the
//     rod velocity, and none needs the acceleration stage.
//   Reads the cylinder's and the controller's state through their declared layouts, and its own
//   copy of the plant model (for the forces). No state.
#ifndef AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_
#define AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "plugin/hydraulics/cylinder.h"

namespace ahc::plugin {

class CylinderSensor {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<CylinderSensor> Create(const mjModel* m, int instance);  // throws

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;

 private:
  CylinderSensor(Cylinder plant, CylinderWiring wiring, int cylinder_instance, int dof_adr,
                 int sensor_adr)
      : plant_(std::move(plant)), wiring_(wiring), cylinder_instance_(cylinder_instance),
        dof_adr_(dof_adr), sensor_adr_(sensor_adr) {}
  Cylinder plant_;
  CylinderWiring wiring_;
  int cylinder_instance_, dof_adr_, sensor_adr_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_
