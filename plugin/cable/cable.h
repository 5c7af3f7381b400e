// ahc.cable: the hoisting rope as a tension-only elastic force along a spatial tendon.
//
// Contract
//   Instance: <extension><plugin plugin="ahc.cable"><instance name=...> with the rope attributes
//     of plugin/README.md and `tendon`, the spatial tendon that carries the rope's path.
//   Capabilities: passive (adds -T J^T to qfrc_passive), sensor (rope tension T [N]).
//   Force law: src/core/cable.h, T = max(0, EA/L0 (L - L0) + c dL/dt) while L > L0, else 0.
//     The tendon itself must have no stiffness or damping of its own (init refuses it), so that
//     the rope force is counted once and is zero when slack.
//   State: none. plugin_data holds the parsed parameters only.
#ifndef AHC_PLUGIN_CABLE_CABLE_H_
#define AHC_PLUGIN_CABLE_CABLE_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "src/core/cable.h"

namespace ahc::plugin {

class Cable {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Cable> Create(const mjModel* m, int instance);  // throws ConfigError

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;

 private:
  Cable(RopeParams rope, int tendon) : rope_(rope), tendon_(tendon) {}

  RopeParams rope_;
  int tendon_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CABLE_CABLE_H_
