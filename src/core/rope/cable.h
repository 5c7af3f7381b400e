// The hoisting rope: a tension-only elastic wire rope with axial damping.
#ifndef AHC_CORE_ROPE_CABLE_H_
#define AHC_CORE_ROPE_CABLE_H_

#include <span>

#include "core/base/params.h"

namespace ahc {

struct RopeParams {
  double ea = 0;                  // axial stiffness EA [N]
  double unstretched_length = 0;  // L0 [m]
  double damping = 0;             // axial damping c [N s/m]
  double mbl = 0;                 // minimum breaking load [N] (resolved: never 0)

  static std::span<const ParamSpec> Specs();
  static RopeParams From(const ParamSet& set);
  double stiffness() const { return ea / unstretched_length; }  // EA / L0 [N/m]
  bool derived_length() const { return unstretched_length == 0; }
};

// Rope tension [N] at length L [m] and rate dL/dt [m/s]:
//   T = max(0, EA/L0 (L - L0) + c dL/dt) while L > L0, else 0.
// A rope pulls, never pushes, and a slack rope carries no damping force either.
double RopeTension(const RopeParams& p, double length, double rate);

}  // namespace ahc

namespace ahc {
// The unstretched length L0 at which a rope of axial stiffness ea [N], stretched to `length` [m],
// carries `weight` [N].
double StaticUnstretchedLength(double ea, double length, double weight);

// The axial mode of a mass m [kg] hung on a rope of stiffness k [N/m] and damping c [N s/m]
// (the rope's top held still): undamped period 2 pi sqrt(m / k) [s] and damping ratio
// c / (2 sqrt(k m)), at most 0.9.
struct AxialMode {
  double period = 0, damping_ratio = 0;
};
AxialMode RopeAxialMode(double stiffness, double damping, double mass);

// A spring k [N/m] and damper c [N s/m] that the plugin applies as forces on a MuJoCo mode of
// inverse mass w [1/kg] (J M^-1 J^T) are stepped explicitly (semi-implicit Euler): the recurrence
// x+ = (2 - a - b) x + (b - 1) x-, a = (omega dt)^2, b = 2 zeta omega dt, is stable iff
// a + 2 b < 4, i.e. omega dt < 2 (sqrt(zeta^2 + 1) - zeta), omega^2 = k w, zeta = c w / (2 omega).
// Returns that largest stable timestep [s] (infinity for k w = 0).
double ExplicitStableTimestep(double stiffness, double damping, double inverse_mass);
// Models are refused above this fraction of it: other couplings (hydraulics, the controller) and
// the accuracy of the mode (its frequency error grows as (omega dt)^2 / 24) want a margin.
constexpr double kTimestepMargin = 0.5;
}  // namespace ahc

#endif  // AHC_CORE_ROPE_CABLE_H_
