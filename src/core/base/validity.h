// What a run may not leave: the physical-sanity limits of a simulation (issue #31) and the energy
// audit they are checked with. A state beyond one of them is not a result: the run fails (the
// app's monitor, src/app/monitor.h, ends it with exit 3 and the Failure below). The monitor is
// always on; its limits can be made stricter, never looser than physics allows.
//
// The checks, each at every model step from t = 0:
//   tension   every rope's tension (at the sheave and at the payload) <= tension_fraction x its
//             minimum breaking load: past it the rope has broken, which the model cannot show;
//   reach     the hook no farther from where the rope starts (the winch anchor of a massless
//             rope, the exit point of one with mass) than the rope stretched to its breaking load
//             can reach: L0 (1 + MBL / EA);
//   path      a rope tendon's length continuous: |dL - L' dt| <= path_jump per step (a jump is the
//             tendon's wrapping changing side or leaving a sheave, not motion);
//   end stop  the rod no further past its joint range than endstop_overtravel (the stop's
//             softness lets it in by well under a millimetre under the cylinder's full force);
//   energy    the energy of the bodies that hang off the vessel (the payload: kinetic, gravity's
//             potential, and the massless rope's elastic energy) grows by no more than the work
//             put in (by the vessel and the pulley through the rope, by the water, by contacts),
//             within max(energy_fraction x the largest kinetic plus elastic energy seen so far,
//             the work of lifting their weight by energy_floor_height).
#ifndef AHC_CORE_BASE_VALIDITY_H_
#define AHC_CORE_BASE_VALIDITY_H_

#include <span>
#include <string>

#include "core/base/params.h"

namespace ahc {

struct ValidityParams {
  double tension_fraction = 1.0;     // [1] of the minimum breaking load
  double path_jump = 0.01;           // [m] per step
  double endstop_overtravel = 0.01;  // [m] past the joint range
  double energy_fraction = 0.2;      // [1] of the largest kinetic + elastic energy
  double energy_floor_height = 0.01; // [m] of lifting the hung bodies' weight
  static std::span<const ParamSpec> Specs();
  static ValidityParams From(const ParamSet& set);
};

// A run that left what the scene can do: which quantity, when, its value and the limit it passed
// (SI; unit names it), and a sentence for the user.
struct Failure {
  std::string quantity, unit, message;
  double time = 0, value = 0, limit = 0;
};

// The energy balance of a subsystem over a run of steps: E(t) - E(0) less the work put in up to
// t. Dissipation makes it negative; what is left positive came from nowhere.
class EnergyAudit {
 public:
  // The energy E [J] at a sample, and the work put in over the step that starts there [J]; the
  // first sample sets E(0).
  void Add(double energy, double step_work);
  double excess() const { return excess_; }          // [J], now
  double excess_max() const { return excess_max_; }  // [J], over the run

 private:
  bool started_ = false;
  double energy0_ = 0, work_ = 0, excess_ = 0, excess_max_ = 0;
};

}  // namespace ahc

#endif  // AHC_CORE_BASE_VALIDITY_H_
