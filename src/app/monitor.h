// The physical-sanity monitor of the case engine (issue #31): every model step, from t = 0, it
// checks the state against the limits of src/core/base/validity.h (rope tension and reach, the rope
// path's continuity, the rod's end stops, the energy of the bodies hung off the vessel) and ends
// the run with a SimulationError naming the quantity, the time, the value and the limit. What it
// reads it reads from the MuJoCo state and the model's declared parameters (MBL, EA, the derived
// unstretched length), never from a plugin's object.
#ifndef AHC_APP_MONITOR_H_
#define AHC_APP_MONITOR_H_

#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "src/core/base/validity.h"
#include "src/core/rope/cable.h"

namespace ahc::app {

// The simulation left what the scene can physically do (the monitor), or MuJoCo itself found a
// NaN, Inf or huge value: the failure names the quantity, the time, the value and the limit.
// Metrics written up to then would hide it, so none are.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(Failure f) : std::runtime_error(f.message), failure_(std::move(f)) {}
  const Failure& failure() const { return failure_; }

 private:
  Failure failure_;
};

// metrics.json's "failure": {quantity, time, value, limit, unit, message}.
nlohmann::json FailureJson(const Failure& f);

// Throws SimulationError if MuJoCo raised a bad-state warning during the step that ended at t.
void CheckSimulationWarnings(const mjModel* m, const mjData* d, double t);

class Monitor;
// One mj_step of a study's own loop, checked as Case::Simulate checks its steps: MuJoCo's
// warnings and the monitor (throws SimulationError). The sensors then read the state at the
// step's start, as after any mj_step.
void MonitoredStep(const mjModel* m, mjData* d, Monitor* monitor);

class Monitor {
 public:
  // Resolves the ropes, the rod and the hung bodies of model m (throws ConfigError).
  Monitor(const mjModel* m, const ValidityParams& p);

  // Before mj_step: keeps the state at the step's start (qpos, qvel at t).
  void Before(const mjData* d);
  // After mj_step (kinematics, sensors and forces of the state at t): throws SimulationError.
  void After(const mjModel* m, const mjData* d, double t);

  // The run's figures against the limits, as metrics: monitor_energy_excess_max [J], its
  // tolerance at the end [J] and the largest ratio of the excess to it; the largest path jump
  // [m], ratios of tension to MBL and of the hook's distance to the rope's reach, and the rod's
  // largest overtravel [m].
  nlohmann::json Summary() const;

 private:
  struct Rope {
    int tendon = -1;
    bool massless = false;  // ahc.cable: the monitor books its elastic energy
    RopeParams cable;       // ahc.cable, with L0 resolved
    double ea = 0, mbl = 0;
    int start_site = -1;    // where the rope's reach is measured from
    int hook_site = -1;
    double length = 0;      // unstretched, from start_site to the hook (ahc.rope: at load) [m]
    int paid_out_adr = -1;  // ahc.rope's paid-out sensor value (a winch changes it)
    // ahc.rope: the in-air part's unstretched length (from the static state at t = 0): the rod
    // pays rope over the sheave out of it into the hanging part.
    double air_l0 = -1;
    std::vector<int> tension_adr;  // sensordata of its tensions
    double last_length = 0, last_rate = 0;
  };
  void ReadRopes(const mjModel* m);
  void CheckRopes(const mjModel* m, const mjData* d, double t);
  void CheckReach(const mjModel* m, const mjData* d, double t, Rope& r);
  void CheckRod(const mjModel* m, double t);
  void CheckEnergy(const mjModel* m, const mjData* d, double t);
  // The hung bodies' kinetic and gravity's potential energy, and the massless ropes' elastic
  // energy, of the state at t [J].
  struct Energy {
    double kinetic = 0, potential = 0, elastic = 0;
  };
  Energy HungEnergy(const mjModel* m, const mjData* d) const;
  double StepWork(const mjModel* m, const mjData* d);
  double Tolerance() const;  // the energy excess that fails the run now [J]
  [[noreturn]] void Fail(std::string quantity, std::string unit, double t, double value,
                         double limit, const std::string& why) const;

  ValidityParams p_;
  double dt_ = 0;
  std::vector<Rope> ropes_;
  std::vector<int> bodies_;      // bodies hung off the vessel (outside its kinematic tree)
  std::vector<bool> hung_dof_;   // per dof: a hung body's
  double hung_weight_ = 0;       // their weight [N]
  int rod_joint_ = -1;
  std::vector<mjtNum> qpos_, qvel_;  // at the step's start
  long steps_ = 0;
  EnergyAudit audit_;
  double energy_scale_ = 0;  // largest kinetic + elastic energy so far [J]
  double path_jump_max_ = 0, tension_ratio_max_ = 0, reach_ratio_max_ = 0, overtravel_max_ = 0;
  double energy_ratio_max_ = 0;
  // StepWork's, sized at construction: no allocation per step.
  std::vector<double> mean_velocity_, hung_force_, jac_;
};

}  // namespace ahc::app

#endif  // AHC_APP_MONITOR_H_
