// ahc.cable: the hoisting rope as a tension-only elastic force along a spatial tendon.
//
// Contract
//   Instance: <extension><plugin plugin="ahc.cable"><instance name=...> with the rope attributes
//     of plugin/README.md and `tendon`, the spatial tendon that carries the rope's path.
//   Capabilities: passive (adds -T J^T to qfrc_passive), sensor (rope tension T [N]).
//   Force law: src/core/rope/cable.h, T = max(0, EA/L0 (L - L0) + c dL/dt) while L > L0, else 0.
//     The tendon itself must have no stiffness or damping of its own (init refuses it), so that
//     the rope force is counted once and is zero when slack.
//   unstretched_length left out (0): derived at load, L0 = L EA / (EA + W), L the tendon's length
//     at the reference pose (qpos0) and W the weight of the body its last site hangs, so the
//     payload hangs in equilibrium; given, it must give a static tension within 50 % of W.
//   mbl left out (0): derived from EA for the steel wire rope class of src/core/rope/wire_rope.h; a
//     static tension above it is refused, and the app's monitor fails a run whose tension passes
//     it (exit 3).
//   Derived figures (ahc params): unstretched_length, mbl, and the hung body's swing_period and
//     rocking_period under the path's point before the hook (src/core/rope/pendulum.h).
//   State: none. plugin_data holds the parsed parameters only.
#ifndef AHC_PLUGIN_CABLE_CABLE_H_
#define AHC_PLUGIN_CABLE_CABLE_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/rope/cable.h"

namespace ahc::plugin {

// The rope at the model's reference pose (qpos0).
struct RopeStatics {
  RopeParams rope;        // with L0 resolved
  int tendon = -1;
  int hung_body = -1;     // the body the tendon's last site belongs to
  double length = 0;      // tendon length [m]
  double weight = 0;      // weight of the hung body's subtree [N]
  double tension = 0;     // static tension EA (L - L0) / L0 [N]
};

// A scratch mjData at the reference pose (qpos0, position stage done), for what plugins derive
// at load. Making it initializes every plugin again; those inits see InReferenceScratch() and
// skip their own derivations (a thread-local depth, set only while the scratch is made).
class ReferencePose {
 public:
  explicit ReferencePose(const mjModel* m);
  ~ReferencePose();
  ReferencePose(const ReferencePose&) = delete;
  ReferencePose& operator=(const ReferencePose&) = delete;
  const mjData* data() const { return d_; }
  // J M^-1 J^T at the reference pose for one dense row J (nv): the inverse mass of the motion J
  // measures [1/kg].
  double InverseMass(const mjModel* m, const mjtNum* row) const;

 private:
  mjData* d_;
};
bool InReferenceScratch();
// Refuses a model timestep above kTimestepMargin x the explicit stability limit of a spring k
// [N/m] and damper c [N s/m] this plugin applies on a mode of inverse mass w [1/kg]: `what` names
// the plugin and the spring for the message, `fix` says what to change.
void CheckExplicitTimestep(const mjModel* m, const std::string& what, double k, double c, double w,
                           const std::string& fix);

class Cable {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<Cable> Create(const mjModel* m, int instance);  // throws ConfigError
  // The statics of ahc.cable instance `instance` at the reference pose `ref`.
  static RopeStatics Statics(const mjModel* m, const mjData* ref, int instance);
  // The attributes given as 0 and derived at load (unstretched_length), as Create derives them.
  static std::vector<std::pair<std::string, double>> Derived(const mjModel* m, int instance);

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;

 private:
  Cable(RopeParams rope, int tendon) : rope_(rope), tendon_(tendon) {}

  RopeParams rope_;
  int tendon_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CABLE_CABLE_H_
