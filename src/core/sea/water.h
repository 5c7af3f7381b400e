// Sea water and its linear (Airy) wave kinematics, finite depth included (DNV-RP-C205 3.2).
//   dispersion:  omega^2 = g k tanh(k h)
//   potential:   phi = -sum_i (g a_i / omega_i) cosh(k_i (z + h)) / cosh(k_i h) sin(theta_i),
//                theta_i = omega_i t - k_i x + phase_i  (waves travelling toward +x)
//   elevation:   eta = sum_i a_i cos(theta_i)
//   velocity:    u = sum_i omega_i a_i cosh(k_i (z + h)) / sinh(k_i h) cos(theta_i)
//                w = -sum_i omega_i a_i sinh(k_i (z + h)) / sinh(k_i h) sin(theta_i)
//   and their time derivatives. z is up, 0 at the mean surface; above the surface (z > 0) the
//   water is taken at z = 0 (no stretching); deep water (h = 0 here: unbounded) uses exp(k z).
// In the plane (WaveField): component i travels toward beta_i in the world (counter-clockwise
// from +x), x above is its distance along that travel from the sea's reference point, and u
// points along beta_i.
#ifndef AHC_CORE_SEA_WATER_H_
#define AHC_CORE_SEA_WATER_H_

#include <span>
#include <vector>

#include "core/base/params.h"
#include "core/sea/sea_state.h"

namespace ahc {

// A steady current (DNV-RP-C205 4.1): speed U0 at the surface toward `direction` [rad, world,
// counter-clockwise from +x], and with depth, to the seabed at z = -depth: uniform; linear,
// U0 (1 + z / depth); or a power law, U0 ((depth + z) / depth)^exponent (4.1.4, 1/7 for a tidal
// current). It starts with the sea: the sea's start-up ramp r(t) scales it.
struct WaterCurrent {
  enum class Profile { kUniform, kLinear, kPower };
  double speed = 0, direction = 0, exponent = 1.0 / 7.0, depth = 0, ramp = 0;
  Profile profile = Profile::kUniform;
  bool present() const { return speed > 0; }
  // Its horizontal velocity (u along world x, v along y) [m/s] at height z [m] and time t [s]
  // (above the surface: the surface's).
  void At(double z, double t, double* u, double* v) const;
};

struct WaterParams {
  double density = 0;  // rho [kg/m^3]
  double depth = 0;    // h [m]; 0: deep water
  double current_speed = 0;      // [m/s] at the surface
  double current_direction = 0;  // [rad] toward, vessel frame
  WaterCurrent::Profile current_profile = WaterCurrent::Profile::kUniform;
  double current_exponent = 1.0 / 7.0;  // [1] power law
  static std::span<const ParamSpec> Specs();
  static WaterParams From(const ParamSet& set);  // a profile to the seabed needs a depth
  // The current in the world: its direction turned by the vessel's heading [rad], under the
  // sea's start-up ramp [s].
  WaterCurrent Current(double heading, double ramp) const;
};

// The wave number k [1/m] of angular frequency omega [rad/s] in water of depth h [m] (0: deep).
double WaveNumber(double omega, double depth, double g);

struct WaterKinematics {
  double eta = 0;     // surface elevation [m]
  // Particle velocity [m/s]: horizontal along world x and y (AiryKinematics: u along the
  // travel, v = 0) and vertical.
  double u = 0, v = 0, w = 0;
  double u_dot = 0, v_dot = 0, w_dot = 0;  // their local time derivatives [m/s^2]
};

// Where the waves are in the world: component i travels toward direction + its
// direction_offset [rad, counter-clockwise from world +x], and its phase is the phase at the
// reference point (x, y) [m] (the vessel's RAO origin: SeaState::SurfaceComponents).
struct WaveFrame {
  double direction = 0;
  double x = 0, y = 0;
};

// Kinematics of the wave components (their amplitude, omega and phase) at horizontal position
// x [m] along the travel, height z [m] and time t [s]. Allocates nothing.
WaterKinematics AiryKinematics(std::span<const WaveComponent> components, double depth, double g,
                               double x, double z, double t);

// The wave field of a sea state's surface components, for many evaluations per step: the wave
// numbers are solved once, the components sorted by them, and components whose depth factor has
// fallen below 1e-3 of its surface value (k |z| > 7.6: both terms of cosh(k(z + h)) / sinh(kh)
// are below e^(-k|z|)) are skipped. The sea's start-up ramp r(t) multiplies the field, so the
// water starts at rest with the vessel (the rates include r'). Long-crested systems in any
// direction (WaveFrame): a swell's own direction included. Immutable: shared by threads.
class WaveField {
 public:
  WaveField() = default;  // still water
  WaveField(std::span<const WaveComponent> components, double depth, double g, double ramp,
            const WaveFrame& frame = {});

  // The components' phases theta_i = omega_i t - k_i . (p0 - reference) + phase_i at one place
  // p0 = (x0, y0) and time (their cosines and sines, and the ramp): evaluations near p0 then
  // need no trigonometry but that of k_i . (p - p0), by its series where small. A pure function
  // of (x0, y0, t): Prepare reuses `out` when it already holds them, so a per-data cache stays
  // deterministic.
  struct Phases {
    double x0 = 0, y0 = 0, t = -1;
    bool ready = false;
    double r = 0, rd = 0;  // the ramp and its rate
    std::vector<double> c, s;
  };
  const Phases& Prepare(double x0, double y0, double t, Phases* out) const;

  // Below every trough and below the reach of every component: water at rest, surely wet (in
  // still water: below the surface).
  bool Deep(double z) const {
    if (waves_.empty()) return z <= 0;
    return z < -amplitude_sum_ && waves_.front().k * -z > 7.6;
  }
  // Elevation at (x, y) and kinematics at (x, y, z), from prepared phases or at time t.
  WaterKinematics At(const Phases& phases, double x, double y, double z) const;
  WaterKinematics At(double x, double y, double z, double t) const;
  double Elevation(const Phases& phases, double x, double y) const;
  double Elevation(double x, double y, double t) const;
  double crest() const { return amplitude_sum_; }  // no elevation exceeds it [m]
  // The first (primary) system's direction of travel [rad, from world +x].
  double direction() const { return direction_; }

 private:
  struct Wave {
    double k, omega, amplitude, phase;
    double cx, cy;  // the unit direction of travel
  };
  double Along(const Wave& c, double dx, double dy) const { return c.cx * dx + c.cy * dy; }
  std::vector<Wave> waves_;  // by k, ascending
  double depth_ = 0, ramp_ = 0, amplitude_sum_ = 0, direction_ = 0;
  double x_ref_ = 0, y_ref_ = 0;
};

}  // namespace ahc

#endif  // AHC_CORE_SEA_WATER_H_
