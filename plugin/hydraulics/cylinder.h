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
//   Derived at load (reference pose qpos0): the static load on the rod, F = sum over the
//     ahc.cable ropes of T dL/dx + the rod's own weight; initial_cap_pressure = 0 holds it; a
//     load the cylinder cannot hold while still reaching the controller's velocity bound with
//     the valve full open is refused, with the payload it can hold and the bore or supply it
//     would need. The controller's nominal_mass = 0 becomes m_rod + sum (dL/dx)^2 m_payload and
//     nominal_rod_mass = 0 the rod body's mass.
//   Closed loop: with `controller` naming an ahc.controller instance, the valve command is the
//     controller's (held between ticks, computed in advance from the measured rod position and
//     velocity, both pressures, the rope tension sensor and the heave joint, never from the
//     plant's parameters). ctrl is then the compensation switch: ctrl <= -0.5 is off (valve
//     centred, mode 3), anything else is on. The control period must be a multiple of the
//     timestep.
//   Sensors: ahc.cylinder_sensor (plugin/hydraulics/cylinder_sensor.h) reads this state.
#ifndef AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
#define AHC_PLUGIN_HYDRAULICS_CYLINDER_H_

#include <memory>
#include <optional>
#include <vector>

#include <mujoco/mujoco.h>

#include "plugin/control/controller.h"
#include "src/core/controller.h"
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
  double Command(const mjModel* m, const mjData* d) const;  // the valve command in force
  double Velocity(const mjData* d) const;
  // A slot of the controller's state (ControllerBlock::Slot); NaN when open loop.
  double ControllerValue(const mjModel* m, const mjData* d, int slot) const;
  // A slot of the MRU part; without the MRU model, the (ideally measured) heave input.
  double MruValue(const mjModel* m, const mjData* d, int slot) const;
  const Cylinder& cylinder() const { return cylinder_; }

 private:
  struct Loop {
    VsController law;
    int instance;       // the ahc.controller instance (owns the state)
    long period_steps;  // control period / timestep
    int heave_qpos = -1, heave_dof = -1;
    int tension_adr = -1;
    ControllerBlock::MruLayout mru;
    long mru_period_steps = 0;
    // Working copy of the predictor; its state lives in plugin_state (Load/Save around each
    // sample), so this object is scratch owned by this mjData.
    std::shared_ptr<SmopaPredictor> predictor;
    // Scratch of the reference planner (kind vs): its solve depends only on its inputs.
    std::shared_ptr<ReferencePlanner> planner;
    // Scratch: SMOPA's forecast over the planner's horizon (MRU with prediction, kind vs).
    std::shared_ptr<std::vector<double>> forecast;
  };
  CylinderActuator(Cylinder cylinder, int qpos_adr, int dof_adr, int ctrl_adr, int out_adr,
                   std::optional<Loop> loop)
      : cylinder_(std::move(cylinder)), qpos_adr_(qpos_adr), dof_adr_(dof_adr),
        ctrl_adr_(ctrl_adr), out_adr_(out_adr), loop_(std::move(loop)) {}
  void Tick(const mjModel* m, mjData* d, const CylinderState& s, long step) const;

  Cylinder cylinder_;
  int qpos_adr_, dof_adr_, ctrl_adr_, out_adr_;
  std::optional<Loop> loop_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_HYDRAULICS_CYLINDER_H_
