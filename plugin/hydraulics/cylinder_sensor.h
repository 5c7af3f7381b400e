// ahc.cylinder_sensor: one measured quantity of an ahc.cylinder actuator.
//
// Contract
//   <sensor><plugin name=... plugin="ahc.cylinder_sensor"> with config `actuator` (the
//     ahc.cylinder actuator's name) and `quantity`:
//       p_cap, p_rod [Pa]        chamber pressures (state at the step's start)
//       valve_cmd [1]            the valve command u (ctrl, clamped to [-1, 1])
//       spool [1]                the spool position x_v
//       cylinder_force [N]       A_cap p_cap - A_rod p_rod
//       friction_force [N]       the LuGre force (opposes the rod's motion; plant truth)
//     with an ahc.controller (NaN when open loop):
//       ctrl_mode [1]            0 tracking, +-1 position bound, +-2 velocity bound, 3 off
//       friction_est [N]         the observer's friction estimate
//       position_ref [m]         x_d = -w/2
//       velocity_ref [m/s]       phi2, the velocity the VS law asks for
//       heave_input [m]          the heave w the controller was given
//     with heave_source = mru (otherwise both equal heave_input: an ideal MRU):
//       heave_measured [m]       the MRU output (delayed, noisy)
//       heave_pred [m]           SMOPA's prediction one delay ahead
//   Output: one value, computed at the acceleration stage. No state.
#ifndef AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_
#define AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_

#include <memory>

#include <mujoco/mujoco.h>

namespace ahc::plugin {

class CylinderSensor {
 public:
  enum class Quantity { kPCap, kPRod, kValveCmd, kSpool, kCylinderForce, kFrictionForce,
                        kCtrlMode, kFrictionEst, kPositionRef, kVelocityRef, kHeaveInput,
                        kHeaveMeasured, kHeavePred };
  static void RegisterPlugin();
  static std::unique_ptr<CylinderSensor> Create(const mjModel* m, int instance);  // throws

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;

 private:
  CylinderSensor(Quantity q, int cylinder_instance, int sensor_adr)
      : quantity_(q), cylinder_instance_(cylinder_instance), sensor_adr_(sensor_adr) {}
  Quantity quantity_;
  int cylinder_instance_;
  int sensor_adr_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_HYDRAULICS_CYLINDER_SENSOR_H_
