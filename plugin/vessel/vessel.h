// ahc.vessel: drives the vessel's heave with the sea state of the core (src/core/sea_state.h).
//
// Contract
//   Instance: <extension><plugin plugin="ahc.vessel"><instance name=...> with the sea-state
//     attributes of plugin/README.md and `joint`, the vessel's vertical slide joint.
//   Capabilities: passive (feed-forward force on `joint`), sensor (heave reference).
//   Per step: compute(passive) adds M_subtree (g + z''(t)) to qfrc_passive[joint], so that inside
//     the step the deck accelerates as prescribed; advance() then sets qpos = z(t), qvel = z'(t)
//     at the new time, so the heave follows the signal exactly, with no drift.
//   Sensors: every <plugin instance="..."/> sensor of this instance reads z(t) [m].
//   State: none (plugin_state empty); plugin_data holds the SeaState built from config only, so
//     copied or parallel mjData stay bit-identical.
//   Errors: bad config makes init fail with a message naming the attribute, value and range.
#ifndef AHC_PLUGIN_VESSEL_VESSEL_H_
#define AHC_PLUGIN_VESSEL_VESSEL_H_

#include <memory>
#include <optional>

#include <mujoco/mujoco.h>

#include "src/core/sea_state.h"

namespace ahc::plugin {

class Vessel {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Vessel> Create(const mjModel* m, int instance);  // throws ConfigError

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Advance(const mjModel* m, mjData* d) const;

 private:
  Vessel(SeaState sea, int qpos_adr, int dof_adr, double subtree_mass)
      : sea_(std::move(sea)), qpos_adr_(qpos_adr), dof_adr_(dof_adr), subtree_mass_(subtree_mass) {}
  Vessel(const Vessel&) = delete;  // stepper_ points at sea_
  Vessel& operator=(const Vessel&) = delete;

  // The heave at one time: compute (passive, sensor) and the next step's compute ask for the
  // step advance() just evaluated, so a step costs one evaluation instead of three; an irregular
  // sea's components rotate as phasors from step to step (HeaveStepper, src/core/sea_state.h).
  // Per mjData: parallel data and a reset rerun stay bit-identical. A changed model timestep
  // rebuilds it.
  HeaveSample HeaveAt(const mjModel* m, double t) const;
  mutable std::unique_ptr<HeaveStepper> stepper_;

  SeaState sea_;
  int qpos_adr_;
  int dof_adr_;
  double subtree_mass_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_VESSEL_VESSEL_H_
