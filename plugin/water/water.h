// ahc.water: sea water around the payload and the ropes. The physics is the core's
// (src/core/sea/hydrodynamics.h: DNV-RP-H103 simplified method; src/core/sea/water.h: Airy waves); this
// plugin maps the MuJoCo state to it and applies the forces.
//
// Contract
//   <extension><plugin plugin="ahc.water"><instance name=...>: the water table (density,
//     water_depth), the payload table (volume, height, area, added_mass, added_mass_coefficient,
//     drag_coefficient, slam_coefficient) of plugin/README.md, and the mapping: `sea` (the
//     ahc.vessel instance whose sea state is the surface; empty: still water) and `payload` (a
//     body on a free joint, centre of mass at its frame origin; empty: none). At most one per
//     model. Mean sea level is z = 0 of the world.
//   The surface: the vessel's wave components (Vessel::SeaOf, the one channel to ahc.vessel:
//     the irregular sea's own; a regular sea's heave as the wave at the vessel, a heave RAO of 1;
//     a heave file gives no elevation: still water), under the vessel's start-up ramp, each
//     travelling toward sea.direction (a swell's plus its offset) turned by the vessel's heading,
//     with its phase at the vessel's origin.
//   compute (passive, velocity stage): the payload's loads at its centre and velocity; the
//     added mass is applied exactly (AddedMassForce) on the sum of every other force on the
//     payload: gravity, qfrc_applied, xfrc_applied and the passive forces so far, so it must be
//     declared after every ahc.rope and ahc.cable (MuJoCo computes plugin forces in declaration
//     order; refused by name otherwise).
//   Ropes: every ahc.rope in a model with ahc.water hangs in it (its weight in water, Morison
//     drag per node, src/core/rope/wire_rope.h), and every rope's statics use the payload's weight in
//     water, so a scene starts at rest in still water.
//   Sensor (one per instance, 8 values, plugin/attributes.h kWaterQuantities): the elevation
//     above the payload, its submerged fraction, the buoyancy, the vertical force the water
//     applies (added-mass reaction included), the slamming force, the payload's static hook
//     tension now ((m - rho V s) g), the waves' vertical particle velocity and acceleration at
//     its centre.
//   visualize: the sea surface as strips across the waves' travel (0.5 m wide within 25 m of
//     the payload, 5 m to 100 m, 20 m out to 400 m), translucent, at the elevation of their centre
//     line: the vessel's waves seen in simulate and in frames, the payload seen through them.
//   State: none.
#ifndef AHC_PLUGIN_WATER_WATER_H_
#define AHC_PLUGIN_WATER_WATER_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/water.h"

namespace ahc::plugin {

// What the model's ahc.water gives the other plugins, from config alone.
struct WaterSetup {
  int instance = -1;  // -1: no water in the model
  WaterParams water;
  PayloadHydroParams payload;
  int payload_body = -1;  // -1: none
  WaveField waves;
  WaterCurrent current;  // in the world (the vessel's heading and ramp applied)
  double g = 0;
  bool present() const { return instance >= 0; }
  RopeWater ForRope(double mass_per_length) const;
  // The payload's submerged fraction with its centre at height z, in still water.
  double StillSubmerged(double centre_z) const;
};

class Water {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Water> Create(const mjModel* m, int instance);  // throws ConfigError
  // The model's water (throws ConfigError on its bad config or more than one).
  static WaterSetup Of(const mjModel* m);

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Visualize(const mjModel* m, const mjData* d, mjvScene* scn) const;

 private:
  explicit Water(WaterSetup setup, int dof, double mass)
      : setup_(std::move(setup)), dof_(dof), mass_(mass) {}
  struct Report {
    double eta = 0, submerged = 0, buoyancy = 0, force = 0, slam = 0, static_tension = 0;
    double w = 0, w_dot = 0;  // the waves' vertical particle velocity and acceleration
  };
  WaterSetup setup_;
  int dof_ = -1;       // the payload's free joint's first dof (-1: no payload)
  double mass_ = 0;    // the payload's mass
  mutable Report last_;  // the passive pass's loads, for the sensor of the same forward pass
  mutable WaveField::Phases phases_, drawn_;  // the waves at the payload (physics, drawing)
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_WATER_WATER_H_
