#include "core/water.h"

#include <algorithm>
#include <cmath>

namespace ahc {
namespace {

constexpr ParamSpec kWaterSpecs[] = {
    Real("density", "kg/m^3", 1025.0, 900.0, 1100.0, "sea water density rho"),
    Real("water_depth", "m", 0.0, 0.0, 12000.0,
         "water depth h for the wave kinematics (0: deep water)"),
};

}  // namespace

std::span<const ParamSpec> WaterParams::Specs() { return kWaterSpecs; }

WaterParams WaterParams::From(const ParamSet& s) {
  return {s.Real("density"), s.Real("water_depth")};
}

double WaveNumber(double omega, double depth, double g) {
  const double deep = omega * omega / g;
  if (depth <= 0) return deep;
  // Newton on f(k) = g k tanh(k h) - omega^2 from the larger of the deep and shallow roots (f is
  // increasing and concave there, so Newton converges monotonically).
  double k = std::max(deep, omega / std::sqrt(g * depth));
  for (int i = 0; i < 50; ++i) {
    const double t = std::tanh(k * depth);
    const double f = g * k * t - omega * omega;
    const double df = g * t + g * k * depth * (1 - t * t);
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

WaterKinematics AiryKinematics(std::span<const WaveComponent> components, double depth, double g,
                               double x, double z, double t) {
  WaterKinematics out;
  const double zc = std::min(z, 0.0);
  for (const WaveComponent& c : components) {
    const double k = WaveNumber(c.omega, depth, g);
    const double theta = c.omega * t - k * x + c.phase;
    const double cs = std::cos(theta), sn = std::sin(theta);
    double horizontal, vertical;  // depth factors of u and w
    if (depth <= 0) {
      horizontal = vertical = std::exp(k * zc);
    } else {
      // cosh(k(z+h))/sinh(kh) and sinh(k(z+h))/sinh(kh), written to stay finite for large kh.
      const double e = std::exp(k * zc), f = std::exp(-k * (zc + 2 * depth));
      const double denom = 1 - std::exp(-2 * k * depth);
      horizontal = (e + f) / denom;
      vertical = (e - f) / denom;
    }
    const double wa = c.omega * c.amplitude;
    out.eta += c.amplitude * cs;
    out.u += wa * horizontal * cs;
    out.w += -wa * vertical * sn;
    out.u_dot += -wa * c.omega * horizontal * sn;
    out.w_dot += -wa * c.omega * vertical * cs;
  }
  return out;
}

}  // namespace ahc
