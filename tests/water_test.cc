// Airy wave kinematics (src/core/water.h) against the velocity potential they come from,
// differentiated numerically: u = d(phi)/dx, w = d(phi)/dz, the linear free-surface condition
// phi_tt + g phi_z = 0 at z = 0, eta = -phi_t / g, and the dispersion relation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "src/core/water.h"

namespace ahc {
namespace {

constexpr double kG = 9.81, kPi = std::numbers::pi;

// phi of one component, written out independently of AiryKinematics.
double Phi(const WaveComponent& c, double k, double h, double x, double z, double t) {
  const double theta = c.omega * t - k * x + c.phase;
  return -(kG * c.amplitude / c.omega) * std::cosh(k * (z + h)) / std::cosh(k * h) *
         std::sin(theta);
}

TEST(Water, AiryKinematicsFollowFromThePotential) {
  const double h = 60;
  const WaveComponent c{2 * kPi / 8.0, 1.0, 0.3, 0, 0};  // 8 s, 1 m amplitude
  const double k = WaveNumber(c.omega, h, kG);
  std::printf("8 s wave in 60 m: k = %.6f 1/m (deep water %.6f), dispersion residual %.2e\n", k,
              c.omega * c.omega / kG, kG * k * std::tanh(k * h) / (c.omega * c.omega) - 1);
  EXPECT_NEAR(kG * k * std::tanh(k * h), c.omega * c.omega, 1e-12);
  const std::vector<WaveComponent> one = {c};
  const double e = 1e-4;
  double worst = 0;
  for (double z : {0.0, -5.0, -20.0, -59.0}) {
    for (double t : {0.0, 1.3, 4.1}) {
      const double x = 3.0;
      const WaterKinematics w = AiryKinematics(one, h, kG, x, z, t);
      const double u = (Phi(c, k, h, x + e, z, t) - Phi(c, k, h, x - e, z, t)) / (2 * e);
      const double v = (Phi(c, k, h, x, z + e, t) - Phi(c, k, h, x, z - e, t)) / (2 * e);
      const double ut = (AiryKinematics(one, h, kG, x, z, t + e).u -
                         AiryKinematics(one, h, kG, x, z, t - e).u) / (2 * e);
      const double eta = -(Phi(c, k, h, x, 0, t + e) - Phi(c, k, h, x, 0, t - e)) / (2 * e) / kG;
      worst = std::max({worst, std::abs(w.u - u), std::abs(w.w - v), std::abs(w.u_dot - ut)});
      if (z == 0.0) worst = std::max(worst, std::abs(w.eta - eta));
    }
  }
  std::printf("largest difference from the potential's derivatives: %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
  // The velocity amplitude at depth: omega a cosh(k (z + h)) / sinh(k h), within 1 %.
  for (double z : {-10.0, -30.0}) {
    double peak = 0;
    for (double t = 0; t < 8; t += 0.001) {
      peak = std::max(peak, std::abs(AiryKinematics(one, h, kG, 0, z, t).u));
    }
    const double expected = c.omega * c.amplitude * std::cosh(k * (z + h)) / std::sinh(k * h);
    std::printf("z = %5.1f m: peak u %.6f m/s, omega a cosh(k(z+h))/sinh(kh) %.6f (%+.4f %%)\n", z,
                peak, expected, 100 * (peak / expected - 1));
    EXPECT_NEAR(peak, expected, 0.01 * expected);
  }
}

// The free-surface condition phi_tt + g phi_z = 0 at z = 0 holds only with the dispersion
// relation; deep water (h = 0 here) is the limit k = omega^2 / g, exp(k z).
TEST(Water, FreeSurfaceConditionAndDeepWaterLimit) {
  const double h = 25;
  const WaveComponent c{2 * kPi / 6.0, 0.5, 0, 0, 0};
  const double k = WaveNumber(c.omega, h, kG), e = 1e-3;
  const double tt = (Phi(c, k, h, 0, 0, 1 + e) - 2 * Phi(c, k, h, 0, 0, 1) +
                     Phi(c, k, h, 0, 0, 1 - e)) / (e * e);
  const double zz = (Phi(c, k, h, 0, e, 1) - Phi(c, k, h, 0, -e, 1)) / (2 * e);
  std::printf("phi_tt + g phi_z at the surface: %.2e (phi_tt %.3f)\n", tt + kG * zz, tt);
  EXPECT_NEAR(tt + kG * zz, 0, 1e-4 * std::abs(tt));
  const std::vector<WaveComponent> one = {c};
  const WaterKinematics deep = AiryKinematics(one, 0, kG, 0, -10, 0);
  const WaterKinematics far = AiryKinematics(one, 5000, kG, 0, -10, 0);
  const double k_deep = c.omega * c.omega / kG;
  EXPECT_NEAR(deep.u, c.omega * c.amplitude * std::exp(-10 * k_deep), 1e-12);
  EXPECT_NEAR(far.u, deep.u, 1e-9);
}

}  // namespace
}  // namespace ahc
