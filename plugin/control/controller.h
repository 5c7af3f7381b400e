// ahc.controller: the controller's parameter block and discrete state. The ahc.cylinder actuator
// that names this instance in its `controller` attribute runs the law (src/core/controller.h) at
// every control tick; this plugin only validates the block and owns the state.
//
// Contract
//   <extension><plugin plugin="ahc.controller"><instance name=...>: the controller table of
//     plugin/README.md (kind, control period, the controller's own nominal plant, gains, bounds,
//     friction observer) and the measured-signal mapping (`heave_joint`, `tension_sensor`).
//   No capabilities: compute is never called.
//   plugin_state (14): observer z_f, phi3, phi3', mode (law), primed, filtered tension, primed,
//     last phi2, held valve command u,
//     reported mode, friction estimate [N], position reference [m], phi2 [m/s], heave input [m];
//     reset to "off" with u = 0.
#ifndef AHC_PLUGIN_CONTROL_CONTROLLER_H_
#define AHC_PLUGIN_CONTROL_CONTROLLER_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "src/core/controller.h"
#include "src/core/predictor.h"

namespace ahc::plugin {

class ControllerBlock {
 public:
  static constexpr int kStateSize = 14;  // without the MRU + predictor part
  // With heave_source = mru, after the first kStateSize: sample count, time of the last MRU
  // sample, measured heave, predicted w, w', w'', the delay line, then the predictor's state.
  enum MruSlot { kMruCount = 0, kMruTime = 1, kMruMeasured = 2, kMruPred = 3, kMruPredRate = 4,
                 kMruPredAccel = 5, kMruLine = 6 };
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
  enum Slot { kU = 8, kMode = 9, kFrictionEst = 10, kPositionRef = 11, kPhi2 = 12, kHeave = 13 };
  static void RegisterPlugin();
  static std::unique_ptr<ControllerBlock> Create(const mjModel* m, int instance);  // throws
  // Parses the block of `instance` (also used by ahc.cylinder). Throws ConfigError.
  static ControllerParams Parse(const mjModel* m, int instance);
  static void Reset(mjtNum* state, int size);

  void Compute(const mjModel*, mjData*, int, int) const {}

 private:
  ControllerBlock() = default;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CONTROL_CONTROLLER_H_
