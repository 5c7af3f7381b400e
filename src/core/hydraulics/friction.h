// LuGre friction on the cylinder rod, eq. (8)-(10) of Yu et al. (2019):
//   F = sigma0 z + sigma1 z' + sigma2 v,   z' = v - sigma0 |v| z / g(v),
//   g(v) = Fc + (Fs - Fc) exp(-(v/vs)^2)                       (Stribeck level, > 0)
// (the paper writes z' = v (1 - z / g) with g carrying sign(v); this is the same law.)
// Steady sliding gives the Stribeck curve F_ss(v) = g(v) sign(v) + sigma2 v.
#ifndef AHC_CORE_HYDRAULICS_FRICTION_H_
#define AHC_CORE_HYDRAULICS_FRICTION_H_

#include <span>

#include "core/base/params.h"

namespace ahc {

struct LuGreParams {
  double sigma0 = 0;     // bristle stiffness [N/m]
  double sigma1 = 0;     // bristle damping [N s/m]
  double sigma2 = 0;     // viscous friction [N s/m]
  double coulomb = 0;    // Fc [N]
  double stiction = 0;   // Fs [N]
  double stribeck = 0;   // vs [m/s]

  static std::span<const ParamSpec> Specs();  // names prefixed "friction_"
  static LuGreParams From(const ParamSet& set);
  bool enabled() const { return coulomb > 0 || stiction > 0; }
};

class LuGre {
 public:
  explicit LuGre(const LuGreParams& p) : p_(p) {}

  double StribeckLevel(double v) const;  // g(v) [N]
  double SteadyForce(double v) const;    // F_ss(v) [N]
  double BristleRate(double z, double v) const;  // z' [m/s]
  double Force(double z, double v) const;        // F [N]
  // z after dt at constant v: the bristle ODE is linear in z for fixed v, so this is exact and
  // stable for any dt (z relaxes to sign(v) g(v) / sigma0 at rate sigma0 |v| / g(v)).
  double StepBristle(double z, double v, double dt) const;

  const LuGreParams& params() const { return p_; }

 private:
  LuGreParams p_;
};

}  // namespace ahc

#endif  // AHC_CORE_HYDRAULICS_FRICTION_H_
