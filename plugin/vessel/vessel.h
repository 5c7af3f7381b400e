// ahc.vessel: drives the vessel with the sea state of the core: its heave (src/core/sea/sea_state.h)
// or its six motions from displacement RAOs (src/core/sea/vessel_motion.h).
//
// Contract
//   Instance: <extension><plugin plugin="ahc.vessel"><instance name=...> with the sea-state and
//     motion attributes of plugin/README.md and `joint`: a vertical slide joint (motion heave) or
//     a free joint (heave or six_dof) of a body in the world whose frame is the vessel frame
//     (x forward, y to port, z up: no rotation at qpos0). Its origin is the RAO reference point.
//   Capabilities: passive (feed-forward force on `joint`), sensor (heave reference).
//   Per step: compute(passive) adds the force that gives the vessel's subtree, taken as rigid,
//     the prescribed acceleration against gravity (slide: M_subtree (g + z''); free: the
//     Newton-Euler force and moment of the subtree's mass, centre of mass and inertia about the
//     origin, Coriolis terms included), so that inside the step the deck moves as prescribed;
//     advance() then sets qpos and qvel to the motion at the new time, so the vessel follows it
//     exactly, with no drift.
//   Sensors: every <plugin instance="..."/> sensor of this instance reads the heave z(t) [m].
//   State: none (plugin_state empty); plugin_data holds the SeaState built from config only, so
//     copied or parallel mjData stay bit-identical.
//   Errors: bad config makes init fail with a message naming the attribute, value and range.
#ifndef AHC_PLUGIN_VESSEL_VESSEL_H_
#define AHC_PLUGIN_VESSEL_VESSEL_H_

#include <memory>
#include <array>
#include <optional>

#include <mujoco/mujoco.h>

#include "src/core/sea/sea_state.h"
#include "src/core/sea/vessel_motion.h"
#include "src/core/sea/water.h"

namespace ahc::plugin {

// The free surface around a vessel, from its config alone: the one channel through which
// ahc.water reads this plugin. The sea's surface components (SeaState::SurfaceComponents),
// its start-up ramp, and where they lie in the world: referred to the vessel's origin at qpos0
// (the RAO reference point), travelling toward sea.direction turned by the vessel's heading.
struct VesselSea {
  std::vector<WaveComponent> components;
  double ramp = 0;
  double heading = 0;  // of the vessel's x axis (the bow) from the world's [rad]
  WaveFrame frame;
};

class Vessel {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Vessel> Create(const mjModel* m, int instance);  // throws ConfigError
  static VesselSea SeaOf(const mjModel* m, int instance);                 // throws ConfigError

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Advance(const mjModel* m, mjData* d) const;

  // The vessel's body and whether its joint is free (six motions) rather than a vertical slide.
  int body() const { return body_; }
  bool free_joint() const { return free_; }

 private:
  Vessel(SeaState sea, std::optional<VesselMotion> motion, int joint, const mjModel* m);
  Vessel(const Vessel&) = delete;  // the steppers point at sea_ and motion_
  Vessel& operator=(const Vessel&) = delete;

  // The motion at one time: compute (passive, sensor) and the next step's compute ask for the
  // step advance() just evaluated, so a step costs one evaluation instead of three; an irregular
  // sea's components rotate as phasors from step to step (PhasorBank, src/core/sea/sea_state.h).
  // Per mjData: parallel data and a reset rerun stay bit-identical. A changed model timestep
  // rebuilds it.
  HeaveSample HeaveAt(const mjModel* m, double t) const;
  VesselPose PoseAt(const mjModel* m, double t) const;  // free joint
  mutable std::unique_ptr<HeaveStepper> stepper_;
  mutable std::unique_ptr<VesselMotionStepper> motion_stepper_;

  SeaState sea_;
  std::optional<VesselMotion> motion_;  // six_dof
  bool free_ = false;
  int body_ = -1;
  int qpos_adr_;
  int dof_adr_;
  double subtree_mass_;
  std::array<double, 3> origin_{};  // the body's position at qpos0 [m]
  RigidInertia inertia_;  // the subtree at qpos0, vessel frame (free joint)
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_VESSEL_VESSEL_H_
