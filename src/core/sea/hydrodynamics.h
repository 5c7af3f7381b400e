// The payload in water, in the simplified method of DNV-RP-H103 (2011), section 4, and the
// rope's Morison loads (DNV-RP-C205 6.2). z is up, 0 at the mean surface.
//
// Payload (an upright body of height H, horizontal projected area A_p, volume V; its centre at
// the body's frame origin): the wetted depth zeta = eta - z_bottom, clamped to [0, H], gives the
// submerged fraction s = zeta / H. Then, on the vertical:
//   buoyancy     F_b  = rho g V s                                      (RP-H103 4.3.5, varying)
//   inertia      F_M  = (rho V + m_a) s w_dot  - m_a s zdd             (RP-H103 4.2.2, 4.3.6)
//   drag         F_D  = 1/2 rho C_D A_p s |w_r| w_r,  w_r = w - zdot   (RP-H103 4.3.7)
//   slamming     F_s  = 1/2 rho C_s A_p w_r^2 sin(pi zeta / d_s)       (RP-H103 4.3.4)
//                       while the bottom enters (0 < zeta < d_s, w_r > 0); the simplified method
//                       gives the peak, not the duration: d_s = H / 10 here.
// m_a = added_mass, or C_A rho V_R with V_R = (pi / 4) A_p^(3/2), the reference volume of a
// square flat plate of the projected area (RP-H103 Table A-2, C_A = 0.579 for a square plate).
// Horizontally only drag acts, on the side area H sqrt(A_p). The water kinematics are taken at
// the centre of the wetted part.
//
// The added mass is applied exactly, without an explicit loop on the body's acceleration: with
// `other` every other force on the body (gravity, the rope), (m + m_a s) zdd = other_z + F_z is
// what MuJoCo integrates with its own mass m when the force applied is
// (m F_z - m_a s other_z) / (m + m_a s) (AddedMassForce): stable at any m_a / m.
#ifndef AHC_CORE_SEA_HYDRODYNAMICS_H_
#define AHC_CORE_SEA_HYDRODYNAMICS_H_

#include <span>

#include <Eigen/Core>

#include "core/base/params.h"
#include "core/sea/water.h"

namespace ahc {

using Vec3 = Eigen::Vector3d;

struct PayloadHydroParams {
  double volume = 0;                  // V [m^3]
  double height = 0;                  // H [m]
  double area = 0;                    // A_p, horizontal projected area [m^2]
  double added_mass = 0;              // m_a [kg]; 0: from the coefficient
  double added_mass_coefficient = 0;  // C_A [1]
  double drag_coefficient = 0;        // C_D [1]
  double slam_coefficient = 0;        // C_s [1]

  static std::span<const ParamSpec> Specs();
  static PayloadHydroParams From(const ParamSet& set);
  // Heave added mass fully submerged [kg].
  double FullAddedMass(double rho) const;
  double SlamDepth() const { return 0.1 * height; }
  double SideArea() const;
};

struct PayloadLoads {
  double eta = 0;          // surface elevation above the payload's centre [m]
  double submerged = 0;    // s [1]
  double added_mass = 0;   // m_a s [kg]
  double buoyancy = 0;     // up [N]
  double inertia = 0;      // (rho V + m_a) s w_dot [N]
  Vec3 drag = Vec3::Zero();  // [N]
  double slam = 0;         // up [N]
  double relative_velocity = 0;  // w - zdot [m/s]
  // Everything but the added-mass reaction -m_a s zdd.
  Vec3 Force() const { return drag + Vec3(0, 0, buoyancy + inertia + slam); }
};

// `phases`: the waves prepared near the payload at the time of the loads (WaveField::Prepare);
// `current`: the steady current, on the drag with the waves' velocity.
PayloadLoads PayloadHydrodynamics(const PayloadHydroParams& p, double rho, double g,
                                  const WaveField& waves, const WaveField::Phases& phases,
                                  const Vec3& centre, const Vec3& velocity,
                                  const WaterCurrent& current = {});

// The submerged fraction of a payload with its centre at height z in still water [1].
double StillSubmerged(const PayloadHydroParams& p, double centre_z);

// The force to apply to a free body of mass m (centre of mass at its frame origin) so that it
// moves with its added mass (see above); `other` is every other force on it, gravity included.
Vec3 AddedMassForce(double mass, const PayloadLoads& loads, const Vec3& other);

// The rope in water (Morison, per piece of length l): weight in water through the buoyancy of
// its steel (mu / rho_steel per length: the water fills the strands' voids), normal drag on the
// diameter d and tangential (skin) drag on the circumference pi d, on the velocity relative to
// the water. Linearly implicit: `damping` is -dF/dv, for the rope's implicit step.
inline constexpr double kSteelDensity = 7850;  // [kg/m^3]
struct RopePieceLoad {
  Vec3 force = Vec3::Zero();
  Eigen::Matrix3d damping = Eigen::Matrix3d::Zero();
};
// wet: the fraction of the piece under water; tangent: unit, along the rope; relative: water
// velocity minus the rope material's velocity.
RopePieceLoad RopeMorison(double rho, double diameter, double normal_cd, double tangential_cd,
                          double length, double wet, const Vec3& tangent, const Vec3& relative);
// The fraction of a piece of rope of length l centred at height z under a surface at eta.
double WetFraction(double z, double eta, double l);

// The splash-zone hand calculation of DNV-RP-H103 4.3 for one lift through the surface.
struct SplashInputs {
  double mass = 0;                // payload in air [kg]
  double rho = 0, g = 0;
  PayloadHydroParams payload;
  double zeta_a = 0;              // characteristic wave amplitude [m]
  double tz = 0;                  // zero up-crossing period [s]
  double lowering_speed = 0;      // v_c [m/s]
  double crane_tip_velocity = 0;  // v_ct, characteristic [m/s]
  double crane_tip_acceleration = 0;  // a_ct [m/s^2]
};
struct SplashEstimate {
  double static_max = 0, static_min = 0;  // M g in air; (M - rho V) g submerged [N]
  double v_w = 0, a_w = 0;                // water particle velocity and acceleration
  double slam = 0, drag = 0, mass_force = 0, varying_buoyancy = 0;
  double hydro = 0;                       // F_hyd
  double tension_max = 0, tension_min = 0;  // F_static-max + F_hyd, F_static-min - F_hyd
  bool slack = false;                     // F_hyd > 0.9 F_static-min (RP-H103 4.3.2.?: snap)
};
// zeta_a = 0.9 Hs (RP-H103 4.3.3); the kinematics at the depth of the centre when the payload
// is half submerged, decayed as exp(-4 pi^2 d / (T_z^2 g)); v_s = v_r = v_c + sqrt(v_ct^2 +
// v_w^2); F_M = sqrt(((M + A33) a_ct)^2 + ((rho V + A33) a_w)^2); F_rho = rho g A_p zeta_a;
// F_hyd = sqrt((F_D + F_slam)^2 + (F_M - F_rho)^2).
SplashEstimate DnvSplashZone(const SplashInputs& in);
// T_z / T_p of a JONSWAP spectrum (DNV-RP-C205 3.5.5).
double JonswapTzOverTp(double gamma);

}  // namespace ahc

#endif  // AHC_CORE_SEA_HYDRODYNAMICS_H_
