// ahc.cylinder: the servo-valve-controlled hydraulic cylinder (src/core/hydraulics.h) as an
// actuator plugin on the AHC rod's slide joint.
//
// Contract
//   <extension><plugin plugin="ahc.cylinder"><instance name=...>: the plant's parameters (the
//     cylinder table and the friction_* LuGre table of plugin/README.md).
//   <actuator><plugin joint=ROD plugin="ahc.cylinder" instance=... ctrlrange="-1 1"/>: one
//     actuator per instance, on a limited slide joint (the range is the mechanical stroke), gear 1,
//     no activation (actdim 0). ctrl is the valve command u in [-1, 1], open loop.
//   compute: actuator_force = A_cap p_cap - A_rod p_rod - F_LuGre(z, v) from the state at the
//     step's start.
//   advance: after MuJoCo integrates the rod, Cylinder::Step advances the spool (exact), the
//     bristle state (exact) and the pressures (backward Euler) to the new rod position and velocity.
//   plugin_state (5): p_cap [Pa], p_rod [Pa], spool [1], spool rate [1/s], LuGre z [m]; reset to
//     the initial pressures with the spool centred. plugin_data holds config only.
//   Sensors: ahc.cylinder_sensor (plugin/hydraulics/cylinder_sensor.h) reads this state.
#ifndef AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
#define AHC_PLUGIN_HYDRAULICS_CYLINDER_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "src/core/hydraulics.h"

namespace ahc::plugin {

class CylinderActuator {
 public:
  static constexpr int kStateSize = 5;
  static void RegisterPlugin();
  static std::unique_ptr<CylinderActuator> Create(const mjModel* m, int instance);  // throws

  void Reset(mjtNum* plugin_state) const;
  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Advance(const mjModel* m, mjData* d, int instance) const;

  // State and signals of this instance in d (used by the sensor plugin).
  CylinderState State(const mjModel* m, const mjData* d, int instance) const;
  double Command(const mjData* d) const;
  double Velocity(const mjData* d) const;
  const Cylinder& cylinder() const { return cylinder_; }

 private:
  CylinderActuator(Cylinder cylinder, int actuator, int qpos_adr, int dof_adr, int ctrl_adr,
                   int out_adr)
      : cylinder_(std::move(cylinder)), actuator_(actuator), qpos_adr_(qpos_adr),
        dof_adr_(dof_adr), ctrl_adr_(ctrl_adr), out_adr_(out_adr) {}

  Cylinder cylinder_;
  int actuator_, qpos_adr_, dof_adr_, ctrl_adr_, out_adr_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
