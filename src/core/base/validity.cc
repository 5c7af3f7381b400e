#include "core/base/validity.h"

#include <algorithm>

namespace ahc {
namespace {

constexpr ParamSpec kValiditySpecs[] = {
    Real("tension_fraction", "1", 1.0, 0.01, 1.0,
         "a rope tension above this fraction of the rope's minimum breaking load fails the run "
         "(at 1 the rope would have broken)"),
    Real("path_jump", "m", 0.01, 1e-6, 1.0,
         "a rope tendon's length may change in one step by its rate x dt plus this much (more is "
         "its path jumping: a wrap changing side or leaving a sheave)"),
    Real("endstop_overtravel", "m", 0.01, 1e-6, 0.1,
         "how far past its joint range the rod may go (the end stop's softness lets it in well "
         "under 1 mm under the cylinder's full force)"),
    Real("energy_fraction", "1", 0.2, 1e-4, 1.0,
         "energy of the bodies hung off the vessel beyond the work put in, as a fraction of the "
         "largest kinetic + elastic energy seen so far, that fails the run"),
    Real("energy_floor_height", "m", 0.01, 0.0, 1.0,
         "the least energy excess that fails the run, as the work of lifting those bodies' "
         "weight this high"),
};

}  // namespace

std::span<const ParamSpec> ValidityParams::Specs() { return kValiditySpecs; }

ValidityParams ValidityParams::From(const ParamSet& set) {
  ValidityParams p;
  p.tension_fraction = set.Real("tension_fraction");
  p.path_jump = set.Real("path_jump");
  p.endstop_overtravel = set.Real("endstop_overtravel");
  p.energy_fraction = set.Real("energy_fraction");
  p.energy_floor_height = set.Real("energy_floor_height");
  return p;
}

void EnergyAudit::Add(double energy, double step_work) {
  if (!started_) {
    started_ = true;
    energy0_ = energy;
  }
  excess_ = energy - energy0_ - work_;
  excess_max_ = std::max(excess_max_, excess_);
  work_ += step_work;
}

}  // namespace ahc
