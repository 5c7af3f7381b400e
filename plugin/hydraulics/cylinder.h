// ahc.cylinder: the servo-valve-controlled hydraulic cylinder (src/core/hydraulics/hydraulics.h) as an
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
//   Faults (src/core/control/faults.h; `fault`, `fault_time`): a pump trip decays the supply pressure
//     (pump_trip_time_constant) behind a check valve; a stuck valve freezes the spool. The
//     controller's blocking-valve command scales the valve's flows (1 open, 0 shut).
//   plugin_state (5): CylinderState::Fields(): p_cap [Pa], p_rod [Pa], spool [1], spool rate
//     [1/s], LuGre z [m]; reset to the initial pressures with the spool centred. plugin_data holds
//     config only.
//   Derived at load (reference pose qpos0): the static load on the rod, F = sum over the
//     ahc.cable ropes of T dL/dx + the rod's own weight; initial_cap_pressure = 0 holds it; a
//     load the cylinder cannot hold while still reaching the controller's velocity bound with
//     the valve full open is refused, with the payload it can hold and the bore or supply it
//     would need (Statics() also gives the controller its derived nominal masses).
//   Closed loop: with `controller` naming an ahc.controller instance (plugin/control/controller.h)
//     the valve command is that controller's, read from its state (its one output channel); ctrl
//     is then the compensation switch the controller reads (<= -0.5 off), unless its kind is
//     off, when ctrl is the open-loop command again. This plugin never writes the controller's
//     state, nor the controller this one's.
//   Sensors: ahc.cylinder_sensor (plugin/hydraulics/cylinder_sensor.h) reads this state through
//     ReadState() and builds its own copy of the plant model (PlantModel()).
#ifndef AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
#define AHC_PLUGIN_HYDRAULICS_CYLINDER_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/control/faults.h"
#include "src/core/hydraulics/hydraulics.h"

namespace ahc::plugin {

// The static load on the rod at the reference pose and what it carries.
struct RodStatics {
  double force = 0;         // hydraulic force that holds the rod still [N]
  double rod_mass = 0;      // the rod body's subtree mass [kg]
  double reflected = 0;     // sum (dL/dx)^2 m_payload [kg]
  double payload_mass = 0;  // hung mass [kg] (the first rope over the rod)
  double ratio = 0;         // dL/dx of that rope [1]
  double rope_period = 0, rope_damping_ratio = 0;  // that rope's axial mode [s], [1] (0: none)
};

// Where an ahc.cylinder instance acts, checked: its one actuator, the rod's joint, the ctrl, and
// the controller instance that commands it (-1: open loop).
struct CylinderWiring {
  int actuator = -1, joint = -1, ctrl = -1, out = -1;
  int controller = -1;
  bool closed_loop = false;  // a controller whose kind is not off
};

class CylinderActuator {
 public:
  static constexpr int kStateSize = CylinderState::kSize;
  static void RegisterPlugin();
  static std::unique_ptr<CylinderActuator> Create(const mjModel* m, int instance);  // throws

  static CylinderWiring Wire(const mjModel* m, int instance);  // throws ConfigError
  static RodStatics Statics(const mjModel* m, int joint);      // at the reference pose
  // The attributes given as 0 and derived at load (initial_cap_pressure), as Create derives them.
  static std::vector<std::pair<std::string, double>> Derived(const mjModel* m, int instance);
  // The plant model of `instance` as configured (pressures as given, nothing derived).
  static Cylinder PlantModel(const mjModel* m, int instance);  // throws ConfigError
  // The state of `instance` in d, through CylinderState::Fields().
  static CylinderState ReadState(const mjModel* m, const mjData* d, int instance);
  // The valve command in force: the controller's held command, or the clamped ctrl.
  static double ValveCommand(const mjModel* m, const mjData* d, const CylinderWiring& w);

  void Reset(mjtNum* plugin_state) const;
  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Advance(const mjModel* m, mjData* d, int instance) const;
  // The supply pressure at the valve at time t: the nominal, or after a pump trip its decay
  // (src/core/control/faults.h) [Pa].
  double SupplyPressure(double t) const;

 private:
  CylinderActuator(Cylinder cylinder, CylinderWiring wiring, int qpos_adr, int dof_adr,
                   PlantFaultParams fault)
      : cylinder_(std::move(cylinder)), wiring_(wiring), qpos_adr_(qpos_adr), dof_adr_(dof_adr),
        fault_(fault) {}

  Cylinder cylinder_;
  CylinderWiring wiring_;
  int qpos_adr_, dof_adr_;
  PlantFaultParams fault_;  // the plant's injected fault
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
