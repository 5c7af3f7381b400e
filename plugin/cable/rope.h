// ahc.rope: a hoisting wire rope with mass (src/core/rope/wire_rope.h). The paid-out part below the
// sheave is a chain of lumped nodes that this plugin integrates; the wrapped, in-air part is a
// MuJoCo spatial tendon, in series with the chain's top segment.
//
// Contract
//   <extension><plugin plugin="ahc.rope"><instance name=...>: the rope table of plugin/README.md
//     (diameter, EA, mass per length, MBL, damping ratio, segments) and the mapping: `tendon`
//     (the in-air part, stiffness and damping 0, ending at a site: the exit point where the rope
//     leaves the last sheave) and `hook` (a site on the payload body).
//   Derived at load (reference pose qpos0): the paid-out unstretched length L, from the exit
//     point's distance to the hook and the static tension profile (payload and rope weight), and
//     the in-air part's unstretched length; the chain starts straight and at rest, in
//     equilibrium. Refused by name: a hook not below the exit point (more than 1 % off the
//     vertical), a static top tension above the MBL.
//   compute (passive, at the velocity stage): the tension at the sheave (the top segment's,
//     plus the weight of its upper half) acts along the tendon (-T J); the top segment and its
//     upper half's weight and inertia act on the exit point's body; the bottom segment and its
//     lower half's weight and inertia (its mass times the hook's acceleration over the last
//     step) on the payload at the hook. (The in-air part stretches with the top segment's
//     strain: the half segment's weight is left out of its stretch, < 1 mm.)
//   advance: the nodes take one linearly implicit Euler step with the ends moving at their new
//     velocities (qvel after MuJoCo's step, through the sites' Jacobians), so the end segments
//     act where the ends arrive.
//   Sensor (one per instance, 3 values): cable_tension (at the sheave: what the in-air part,
//     the sheaves and the pulley carry) and payload_tension (at the hook) [N], paid_out (the
//     unstretched paid-out length) [m].
//   plugin_state: the S - 1 nodes' positions, then their velocities [m], [m/s] (world frame),
//     then the exit point's and the hook's velocities at the last step's start [m/s] and 1
//     once they are set (their accelerations); reset to the static chain, the ends unset.
//   visualize: the chain drawn as the rope, from the exit point to the hook.
//   Winch: an ahc.winch naming this instance sets the paid-out length at every step (read from
//     the winch's state); every segment takes its share of the change.
//   Water: with an ahc.water in the model the rope hangs in it (src/core/rope/wire_rope.h): its
//     weight in water and Morison drag on every node, in the water's waves; the payload's weight
//     in its statics is its weight in water. The internal damping stays the rope's own: its time
//     constant comes from the dry payload's fundamental (water adds its drag, not material
//     damping).
#ifndef AHC_PLUGIN_CABLE_ROPE_H_
#define AHC_PLUGIN_CABLE_ROPE_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/rope/wire_rope.h"
#include "src/core/sea/water.h"

namespace ahc::plugin {

// What ahc.rope derives at load from the reference pose.
struct WireRopeStatics {
  WireRopeParams params;
  int tendon = -1, exit_site = -1, hook_site = -1;
  Vec3 top = Vec3::Zero(), hook = Vec3::Zero();  // exit point and hook [m]
  double air_length = 0;    // the in-air part's length [m]
  double length = 0;        // paid-out unstretched length [m]
  double payload_mass = 0;  // [kg]
  // The payload's static weight at the hook (in water: less its buoyancy at the reference pose)
  // and the heave added mass it has there [N], [kg].
  double payload_weight = 0, added_mass = 0;
  double g = 0, mass_per_length = 0, mbl = 0;
  RopeWater water;            // the ahc.water the rope hangs in (buoyancy 0: in air)
  double sheave_tension = 0;  // static, at the sheave: the payload and the rope in water [N]
};

class Rope {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Rope> Create(const mjModel* m, int instance);  // throws ConfigError
  // The statics of `instance` at the reference pose, checked (throws ConfigError).
  static WireRopeStatics Statics(const mjModel* m, int instance);
  // The attributes given as 0 and derived from the diameter (ea, mass_per_length, mbl).
  static std::vector<std::pair<std::string, double>> Derived(const mjModel* m, int instance);

  void Reset(mjtNum* state) const;
  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;
  void Advance(const mjModel* m, mjData* d, int instance) const;
  void Visualize(const mjModel* m, const mjData* d, mjvScene* scn, int instance) const;

  const WireRope& rope() const { return rope_; }
  double air_unstretched() const { return air_l0_; }

 private:
  struct Wiring {
    int tendon = -1, exit_site = -1, exit_body = -1, hook_site = -1, hook_body = -1;
    int winch = -1;  // the ahc.winch instance that feeds it (-1: fixed length)
  };
  Rope(WireRope rope, Wiring w, double air_l0, std::vector<double> initial, WaveField waves)
      : rope_(std::move(rope)), w_(w), air_l0_(air_l0), initial_(std::move(initial)),
        waves_(std::move(waves)), ws_(rope_.MakeWorkspace()),
        external_(rope_.water().buoyancy > 0 ? rope_.nodes() : 0, Vec3::Zero()),
        damping_(external_.size(), Eigen::Matrix3d::Zero()),
        added_mass_(external_.size(), Eigen::Matrix3d::Zero()) {}
  RopeEnds Ends(const mjModel* m, const mjData* d, double t) const;
  // Wet fraction of an end's half segment whose centre is at height z, position x.
  double EndWet(const Vec3& piece_centre, const WaveField::Phases& phases) const;

  WireRope rope_;
  Wiring w_;
  double air_l0_;
  std::vector<double> initial_;  // the static chain (reset)
  WaveField waves_;              // the water's surface (in water)
  mutable WireRope::Workspace ws_;  // scratch owned by this mjData
  mutable std::vector<Vec3> external_;  // the water's loads on the nodes (scratch)
  mutable std::vector<Eigen::Matrix3d> damping_, added_mass_;
  mutable std::vector<mjtNum> jac_;  // a site's Jacobian (scratch, sized once)
  mutable WaveField::Phases phases_;  // the waves at the exit point, this step's time
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CABLE_ROPE_H_
