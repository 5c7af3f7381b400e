// ahc.controller: the state-constrained VS controller (src/core/control/controller.h) as a plugin that
// runs its own law and owns its own state.
//
// Contract
//   <extension><plugin plugin="ahc.controller"><instance name=...>: the controller table of
//     plugin/README.md (kind, control period, the controller's own nominal plant, gains, bounds,
//     friction observer, MRU, predictor) and the measured-signal mapping (`heave_joint`,
//     `tension_sensor`, `heave_source`, `prediction`).
//   Exactly one ahc.cylinder names the instance in its `controller` attribute; the instance is
//     declared after that cylinder's (MuJoCo advances plugins in declaration order, and the law
//     reads the pressures the cylinder has just advanced). Refused otherwise, by name.
//   No capabilities. advance: at every control tick (the control period is a multiple of the
//     timestep) the law reads what a real controller measures: the rod's position and velocity
//     (its joint), both chamber pressures (the cylinder's state), the `tension_sensor`, the
//     `heave_joint` (true heave, or through the MRU model and SMOPA; a free joint's six motions
//     give the heave of `crane_tip_site` through the nominal lever arm), and the cylinder's ctrl as
//     the compensation switch (<= -0.5 off). For fault detection (src/core/control/faults.h) it also
//     reads the supply-line pressure and the spool position, as a transducer and an LVDT would
//     (the cylinder's own values), and its MRU and tension inputs carry their injected faults
//     (mru_fault, tension_fault). An MRU sample the receiver rejects (NaN, a spike) does not
//     reach SMOPA, which coasts through its slot (SmopaPredictor::Coast). It never reads the
//     plant's parameters.
//   Output channel: the valve command u, held until the next tick, and the blocking valves'
//     opening (1 open, 0 shut; the safe state's lock), in this instance's state
//     (ControllerOutputs). The cylinder reads them there; no plugin writes another's state.
//   plugin_state: ControllerLayout below, declared once; Reset writes every block's declared
//     reset, so a reset run repeats the first bit for bit.
//   Derived at load (reference pose): nominal_mass = 0 is m_rod + sum (dL/dx)^2 m_payload,
//     nominal_rod_mass = 0 the rod body's mass, rope_period = 0 the payload's axial mode on the
//     rope over the rod.
#ifndef AHC_PLUGIN_CONTROL_CONTROLLER_H_
#define AHC_PLUGIN_CONTROL_CONTROLLER_H_

#include <array>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/base/state_fields.h"
#include "src/core/control/controller.h"
#include "src/core/sea/vessel_motion.h"
#include "src/core/sensing/predictor.h"

namespace ahc::plugin {

// What the law reports at each tick (the sensor's controller quantities) and the held command.
struct ControllerOutputs {
  double u = 0;             // valve command [-1, 1], held until the next tick
  double mode = kOffMode;   // reported mode
  double friction_est = 0;  // [N]
  double position_ref = 0;  // x_d [m]
  double phi2 = 0;          // [m/s]
  double heave = 0;         // the heave input w [m]
  double fault = 0;         // the detected fault (src/core/control/faults.h)
  double block = 1;         // blocking valves' opening command (1 open, 0 shut)
  double valve_gain = 1;    // the valve-gain estimate [1]
  static std::span<const StateField<ControllerOutputs>> Fields();
};

// The MRU model's last sample and SMOPA's prediction from it (heave_source = mru).
struct MruSample {
  double count = 0;  // samples taken
  double time = 0;   // of the last sample [s]
  double measured = 0, pred = 0, pred_rate = 0, pred_accel = 0;  // [m], [m], [m/s], [m/s^2]
  double locked = 0;  // SMOPA has locked on
  double usable = 0;  // its prediction is in use (locked, or past predictor_start_time)
  // The last sample the receiver accepted (not NaN, not a rejected spike) and its time [m, s].
  double accepted = 0, accepted_time = -1;
  static std::span<const StateField<MruSample>> Fields();
};

// plugin_state of one instance, in order: the law's state (ControllerState::Fields()), the
// outputs, and with heave_source = mru the MRU sample, the MRU's delay line (zeros at reset) and
// SMOPA's state (its own initial state at reset: history empty, pre-lock model).
struct ControllerLayout {
  bool mru_enabled = false;
  MruParams mru;
  PredictorParams predictor;
  SensorFaultParams sensor_faults;  // the tension signal's injected fault
  int delay = 0;  // MRU delay in samples
  static constexpr int kLaw = 0;
  static constexpr int kOutputs = ControllerState::kSize;
  static constexpr int kMru = kOutputs + 9;
  int line = 0, line_size = 0;            // the delay line
  int smopa = 0, smopa_size = 0;          // SMOPA's state
  int size = kMru;
  static ControllerLayout Of(const mjModel* m, int instance);  // throws ConfigError
};

class ControllerBlock {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<ControllerBlock> Create(const mjModel* m, int instance);  // throws
  // Parses the block of `instance` (also read by ahc.cylinder for its capacity check).
  static ControllerParams Parse(const mjModel* m, int instance);  // throws ConfigError
  // The attributes given as 0 and derived at load, with the values Create derives for them.
  static std::vector<std::pair<std::string, double>> Derived(const mjModel* m, int instance);

  // Reads of an instance's state in d, through the layout (the cylinder and the sensor).
  static ControllerOutputs Outputs(const mjModel* m, const mjData* d, int instance);
  // The MRU sample; without the MRU model the heave is measured ideally (all = heave input).
  static MruSample Mru(const mjModel* m, const mjData* d, int instance);

  void Reset(mjtNum* state) const;
  void Compute(const mjModel*, mjData*, int, int) const {}
  void Advance(const mjModel* m, mjData* d, int instance) const;

 private:
  struct Wiring {
    int rod_qpos = -1, rod_dof = -1;  // the rod's slide joint
    int cylinder = -1;                // the ahc.cylinder instance it commands
    int ctrl = -1;                    // that actuator's ctrl (the compensation switch)
    int heave_joint = -1, heave_qpos = -1, heave_dof = -1;
    bool heave_free = false;  // the vessel's free joint (six DOF): the crane tip's heave from it
    double heave_z0 = 0;      // its qpos0 height [m]
    int tension_adr = -1;
    long period_steps = 1, mru_period_steps = 0;
  };
  // The controller's geometry on a six-DOF vessel (vessel frame): its nominal crane tip and MRU.
  struct Geometry {
    RemoteHeaveParams remote;
    std::array<double, 3> tip{};    // nominal crane tip (the site + lever_arm_error) [m]
    std::array<double, 3> lever{};  // nominal crane tip - MRU [m]
  };
  ControllerBlock(VsController law, Wiring wiring, ControllerLayout layout, Geometry geometry);
  // (The MRU's mounting is checked where the controller measures through it.)
  static Geometry Locate(const mjModel* m, int instance, const Wiring& w, bool mru);
  // What the MRU senses at sample k on a six-DOF vessel: its heave, roll and pitch (with their
  // noise) turned into the crane tip's heave with the nominal lever arm (remote_heave on), or its
  // own heave (off). A slide joint's heave as it is.
  double MruInput(const mjData* d, long k) const;
  // The true crane-tip heave, rate and acceleration from the vessel's free joint (joint source).
  void TipHeave(const mjData* d, ControlInput* in) const;
  static Wiring Wire(const mjModel* m, int instance, const ControllerParams& p,
                     const ControllerLayout& layout);
  // Parse, wired, with what is derived at load filled in (Create's parameters).
  static ControllerParams Resolve(const mjModel* m, int instance, const ControllerLayout& layout,
                                  Wiring* wiring);
  // The MRU sample at this tick (a new one every MRU period) and the heave it gives the law.
  void SampleMru(const mjModel* m, mjData* d, mjtNum* state, long step, ControlInput* in) const;

  VsController law_;
  Wiring wiring_;
  ControllerLayout layout_;
  Geometry geometry_;
  std::vector<double> predictor_initial_;  // SMOPA's state after its Reset()
  // Scratch owned by this mjData (plugin_data): SMOPA's working copy (its state is Loaded and
  // Saved around each sample), the planner's workspace (every solve starts cold) and SMOPA's
  // forecast over the planner's horizon. None carries anything from one tick to the next.
  std::shared_ptr<SmopaPredictor> predictor_;
  std::shared_ptr<ReferencePlanner> planner_;
  std::shared_ptr<std::vector<double>> forecast_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CONTROL_CONTROLLER_H_
