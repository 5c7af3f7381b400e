#include "core/rope/cable.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/rope/wire_rope.h"

namespace ahc {
namespace {

constexpr ParamSpec kRopeSpecs[] = {
    Real("ea", "N", 4.0e7, 1.0e5, 1.0e10,
         "axial stiffness EA (25 mm 6x36 IWRC steel wire rope: about 40 MN)"),
    Real("unstretched_length", "m", 0.0, 0.0, 1.0e4,
         "unstretched rope length from winch to hook; 0: derived, so that the rope holds the "
         "hung body's weight at the model's reference pose"),
    Real("damping", "N s/m", 6.0e3, 0.0, 1.0e8,
         "axial damping (default: about 5% of critical for 4 t on 40 m of rope)"),
    Real("mbl", "N", 0.0, 0.0, 1.0e9,
         "minimum breaking load: a run whose tension passes it fails (exit 3); 0: derived from EA "
         "for a 6x36 IWRC grade 1960 steel wire rope, 0.01094 EA (437 kN at 40 MN)"),
};

}  // namespace

std::span<const ParamSpec> RopeParams::Specs() { return kRopeSpecs; }

RopeParams RopeParams::From(const ParamSet& set) {
  const double ea = set.Real("ea");
  const double mbl = set.Real("mbl") > 0 ? set.Real("mbl") : SteelRopeBreakingLoad(ea);
  return {ea, set.Real("unstretched_length"), set.Real("damping"), mbl};
}

double StaticUnstretchedLength(double ea, double length, double weight) {
  // EA (L - L0) / L0 = W  =>  L0 = L EA / (EA + W).
  return length * ea / (ea + weight);
}

AxialMode RopeAxialMode(double stiffness, double damping, double mass) {
  return {2 * std::numbers::pi * std::sqrt(mass / stiffness),
          std::min(0.9, damping / (2 * std::sqrt(stiffness * mass)))};
}

double RopeTension(const RopeParams& p, double length, double rate) {
  const double stretch = length - p.unstretched_length;
  if (stretch <= 0.0) return 0.0;
  return std::max(0.0, p.stiffness() * stretch + p.damping * rate);
}

double ExplicitStableTimestep(double stiffness, double damping, double inverse_mass) {
  const double omega = std::sqrt(std::max(0.0, stiffness * inverse_mass));
  if (omega == 0) return std::numeric_limits<double>::infinity();
  const double zeta = damping * inverse_mass / (2 * omega);
  return 2 * (std::sqrt(zeta * zeta + 1) - zeta) / omega;
}

}  // namespace ahc
