#include "core/hydraulics/friction.h"

#include <cmath>

namespace ahc {
namespace {

constexpr ParamSpec kLuGreSpecs[] = {
    Real("friction_sigma0", "N/m", 4.0e7, 0.0, 1.0e10, "LuGre bristle stiffness sigma0"),
    Real("friction_sigma1", "N s/m", 5.0e4, 0.0, 1.0e7, "LuGre bristle damping sigma1"),
    Real("friction_sigma2", "N s/m", 2.0e3, 0.0, 1.0e7, "viscous friction sigma2"),
    Real("friction_coulomb", "N", 1.5e3, 0.0, 1.0e7, "Coulomb friction Fc"),
    Real("friction_static", "N", 2.0e3, 0.0, 1.0e7, "static (breakaway) friction Fs"),
    Real("friction_stribeck_velocity", "m/s", 0.01, 1.0e-5, 10.0, "Stribeck velocity vs"),
};

}  // namespace

std::span<const ParamSpec> LuGreParams::Specs() { return kLuGreSpecs; }

LuGreParams LuGreParams::From(const ParamSet& set) {
  LuGreParams p;
  p.sigma0 = set.Real("friction_sigma0");
  p.sigma1 = set.Real("friction_sigma1");
  p.sigma2 = set.Real("friction_sigma2");
  p.coulomb = set.Real("friction_coulomb");
  p.stiction = set.Real("friction_static");
  p.stribeck = set.Real("friction_stribeck_velocity");
  if (p.enabled() && p.sigma0 <= 0) {
    FailConfig(set.prefix() + "friction_sigma0 = 0: must be > 0 when Coulomb or static "
               "friction is set");
  }
  if (p.enabled() && (p.coulomb <= 0 || p.stiction < p.coulomb)) {
    FailConfig(set.prefix() + "friction_static = " + FormatNumber(p.stiction) +
               ": needs 0 < friction_coulomb = " + FormatNumber(p.coulomb) +
               " <= friction_static");
  }
  return p;
}

double LuGre::StribeckLevel(double v) const {
  const double r = v / p_.stribeck;
  return p_.coulomb + (p_.stiction - p_.coulomb) * std::exp(-r * r);
}

double LuGre::SteadyForce(double v) const {
  const double sign = v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
  return (p_.enabled() ? sign * StribeckLevel(v) : 0.0) + p_.sigma2 * v;
}

double LuGre::BristleRate(double z, double v) const {
  if (!p_.enabled()) return 0.0;
  return v - p_.sigma0 * std::abs(v) * z / StribeckLevel(v);
}

double LuGre::Force(double z, double v) const {
  if (!p_.enabled()) return p_.sigma2 * v;
  return p_.sigma0 * z + p_.sigma1 * BristleRate(z, v) + p_.sigma2 * v;
}

double LuGre::StepBristle(double z, double v, double dt) const {
  if (!p_.enabled()) return 0.0;
  if (v == 0.0) return z;
  const double g = StribeckLevel(v);
  const double z_ss = (v > 0 ? g : -g) / p_.sigma0;
  const double rate = p_.sigma0 * std::abs(v) / g;
  return z_ss + (z - z_ss) * std::exp(-rate * dt);
}

}  // namespace ahc
