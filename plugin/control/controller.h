// ahc.controller: the controller's parameter block and discrete state. The ahc.cylinder actuator
// that names this instance in its `controller` attribute runs the law (src/core/controller.h) at
// every control tick; this plugin only validates the block and owns the state.
//
// Contract
//   <extension><plugin plugin="ahc.controller"><instance name=...>: the controller table of
//     plugin/README.md (kind, control period, the controller's own nominal plant, gains, bounds,
//     friction observer) and the measured-signal mapping (`heave_joint`, `tension_sensor`).
//   No capabilities: compute is never called.
//   plugin_state: the law's state (ControllerState::Fields(), 15 values), then the held valve
//     command u, reported mode, friction estimate [N], position reference [m], phi2 [m/s], heave
//     input [m]; with heave_source = mru the MRU and SMOPA part follows (MruSlot). Reset writes
//     ControllerState::Initial() (mode off, no plan yet), u = 0, and the SMOPA predictor's
//     initial state (its pre-lock model), so a reset run repeats the first bit for bit.
#ifndef AHC_PLUGIN_CONTROL_CONTROLLER_H_
#define AHC_PLUGIN_CONTROL_CONTROLLER_H_

#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/controller.h"
#include "src/core/predictor.h"

namespace ahc::plugin {

class ControllerBlock {
 public:
  static constexpr int kLaw = ControllerState::kSize;
  static constexpr int kStateSize = kLaw + 6;  // without the MRU + predictor part
  // With heave_source = mru, after the first kStateSize: sample count, time of the last MRU
  // sample, measured heave, predicted w, w', w'', locked, the delay line, then the predictor's state.
  enum MruSlot { kMruCount = 0, kMruTime = 1, kMruMeasured = 2, kMruPred = 3, kMruPredRate = 4,
                 kMruPredAccel = 5, kMruLocked = 6, kMruLine = 7 };
  struct MruLayout {
    bool enabled = false;
    MruParams mru;
    PredictorParams predictor;
    int line = 0;       // delay-line length
    int delay = 0;      // delay in MRU samples
    int predictor_state = 0;
    int size() const { return enabled ? kMruLine + line + predictor_state : 0; }
  };
  static MruLayout Layout(const mjModel* m, int instance);  // throws ConfigError
  // Offsets into the state of what ahc.cylinder writes at each tick.
  enum Slot { kU = kLaw, kMode = kLaw + 1, kFrictionEst = kLaw + 2, kPositionRef = kLaw + 3,
              kPhi2 = kLaw + 4, kHeave = kLaw + 5 };
  static void RegisterPlugin();
  static std::unique_ptr<ControllerBlock> Create(const mjModel* m, int instance);  // throws
  // Parses the block of `instance` (also used by ahc.cylinder). Throws ConfigError.
  static ControllerParams Parse(const mjModel* m, int instance);
  void Reset(mjtNum* state) const;

  void Compute(const mjModel*, mjData*, int, int) const {}

 private:
  explicit ControllerBlock(MruLayout layout);
  MruLayout layout_;
  std::vector<double> predictor_initial_;  // SMOPA's state after its Reset()
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CONTROL_CONTROLLER_H_
