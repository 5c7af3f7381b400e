// Sea water and its linear (Airy) wave kinematics, finite depth included (DNV-RP-C205 3.2).
//   dispersion:  omega^2 = g k tanh(k h)
//   potential:   phi = -sum_i (g a_i / omega_i) cosh(k_i (z + h)) / cosh(k_i h) sin(theta_i),
//                theta_i = omega_i t - k_i x + phase_i  (waves travelling toward +x)
//   elevation:   eta = sum_i a_i cos(theta_i)
//   velocity:    u = sum_i omega_i a_i cosh(k_i (z + h)) / sinh(k_i h) cos(theta_i)
//                w = -sum_i omega_i a_i sinh(k_i (z + h)) / sinh(k_i h) sin(theta_i)
//   and their time derivatives. z is up, 0 at the mean surface; above the surface (z > 0) the
//   water is taken at z = 0 (no stretching); deep water (h = 0 here: unbounded) uses exp(k z).
#ifndef AHC_CORE_WATER_H_
#define AHC_CORE_WATER_H_

#include <span>

#include "core/params.h"
#include "core/sea_state.h"

namespace ahc {

struct WaterParams {
  double density = 0;  // rho [kg/m^3]
  double depth = 0;    // h [m]; 0: deep water
  static std::span<const ParamSpec> Specs();
  static WaterParams From(const ParamSet& set);
};

// The wave number k [1/m] of angular frequency omega [rad/s] in water of depth h [m] (0: deep).
double WaveNumber(double omega, double depth, double g);

struct WaterKinematics {
  double eta = 0;     // surface elevation [m]
  double u = 0, w = 0;        // horizontal (along +x) and vertical particle velocity [m/s]
  double u_dot = 0, w_dot = 0;  // their local time derivatives [m/s^2]
};

// Kinematics of the wave components (their amplitude, omega and phase) at horizontal position
// x [m] along the travel, height z [m] and time t [s]. Allocates nothing.
WaterKinematics AiryKinematics(std::span<const WaveComponent> components, double depth, double g,
                               double x, double z, double t);

}  // namespace ahc

#endif  // AHC_CORE_WATER_H_
