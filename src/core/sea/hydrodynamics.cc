#include "core/sea/hydrodynamics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

// A 4 t subsea module, 2 x 2 x 1.2 m, of steel framing: its steel displaces 0.51 m^3, the
// equipment on it some more.
constexpr ParamSpec kPayloadHydroSpecs[] = {
    Real("volume", "m^3", 0.6, 0.0, 1.0e4,
         "displaced volume V (buoyancy rho g V when submerged; 0: no buoyancy)"),
    Real("height", "m", 1.2, 0.01, 100.0,
         "height H: the buoyancy and added mass grow over it as the payload crosses the surface"),
    Real("area", "m^2", 4.0, 0.0, 1.0e4,
         "horizontal projected area A_p (drag, slamming; the added mass's reference volume)"),
    Real("added_mass", "kg", 0.0, 0.0, 1.0e7,
         "heave added mass m_a fully submerged; 0: C_A rho (pi / 4) A_p^1.5 (RP-H103 Table A-2, "
         "square plate)"),
    Real("added_mass_coefficient", "1", 0.579, 0.0, 10.0,
         "C_A of the square flat plate of area A_p (RP-H103 Table A-2: 0.579), when added_mass "
         "is 0"),
    Real("drag_coefficient", "1", 2.5, 0.0, 20.0,
         "heave drag coefficient C_D on A_p (RP-H103 4.6.2: not below 2.5 for a subsea module)"),
    Real("slam_coefficient", "1", 5.0, 0.0, 50.0,
         "slamming coefficient C_s on A_p (RP-H103 4.3.4: not below 5 but for smooth cylinders)"),
};

}  // namespace

std::span<const ParamSpec> PayloadHydroParams::Specs() { return kPayloadHydroSpecs; }

PayloadHydroParams PayloadHydroParams::From(const ParamSet& s) {
  PayloadHydroParams p;
  p.volume = s.Real("volume");
  p.height = s.Real("height");
  p.area = s.Real("area");
  p.added_mass = s.Real("added_mass");
  p.added_mass_coefficient = s.Real("added_mass_coefficient");
  p.drag_coefficient = s.Real("drag_coefficient");
  p.slam_coefficient = s.Real("slam_coefficient");
  return p;
}

double PayloadHydroParams::FullAddedMass(double rho) const {
  if (added_mass > 0) return added_mass;
  return added_mass_coefficient * rho * 0.25 * kPi * std::pow(area, 1.5);
}

double PayloadHydroParams::SideArea() const { return height * std::sqrt(area); }

PayloadLoads PayloadHydrodynamics(const PayloadHydroParams& p, double rho, double g,
                                  const WaveField& waves, const WaveField::Phases& phases,
                                  const Vec3& centre, const Vec3& velocity,
                                  const WaterCurrent& current) {
  PayloadLoads out;
  const double bottom = centre.z() - 0.5 * p.height;
  out.eta = waves.Elevation(phases, centre.x(), centre.y());
  const double zeta = std::clamp(out.eta - bottom, 0.0, p.height);
  out.submerged = zeta / p.height;
  if (zeta <= 0) return out;
  // The kinematics at the centre of the wetted part.
  const WaterKinematics k = waves.At(phases, centre.x(), centre.y(), bottom + 0.5 * zeta);
  const double s = out.submerged;
  const double m_a = p.FullAddedMass(rho);
  out.added_mass = m_a * s;
  out.buoyancy = rho * g * p.volume * s;
  out.inertia = (rho * p.volume + m_a) * s * k.w_dot;
  const double wr = k.w - velocity.z();
  out.relative_velocity = wr;
  out.drag.z() = 0.5 * rho * p.drag_coefficient * p.area * s * std::abs(wr) * wr;
  double cu, cv;
  current.At(bottom + 0.5 * zeta, phases.t, &cu, &cv);
  const double ur = k.u + cu - velocity.x(), vr = k.v + cv - velocity.y();
  const double side = 0.5 * rho * p.drag_coefficient * p.SideArea() * s;
  out.drag.x() = side * std::abs(ur) * ur;
  out.drag.y() = side * std::abs(vr) * vr;
  const double ds = p.SlamDepth();
  if (wr > 0 && zeta < ds) {
    out.slam = 0.5 * rho * p.slam_coefficient * p.area * wr * wr * std::sin(kPi * zeta / ds);
  }
  return out;
}

double StillSubmerged(const PayloadHydroParams& p, double centre_z) {
  return std::clamp((0.5 * p.height - centre_z) / p.height, 0.0, 1.0);
}

Vec3 AddedMassForce(double mass, const PayloadLoads& loads, const Vec3& other) {
  Vec3 f = loads.Force();
  const double ma = loads.added_mass;
  f.z() = (mass * f.z() - ma * other.z()) / (mass + ma);
  return f;
}

double WetFraction(double z, double eta, double l) {
  if (l <= 0) return z < eta ? 1.0 : 0.0;
  return std::clamp((eta - z) / l + 0.5, 0.0, 1.0);
}

RopePieceLoad RopeMorison(double rho, double d, double cdn, double cdt, double l, double wet,
                          const Vec3& tangent, const Vec3& relative) {
  RopePieceLoad out;
  if (wet <= 0) return out;
  const double vt = relative.dot(tangent);
  const Vec3 vn = relative - vt * tangent;
  const double n = vn.norm();
  const double cn = 0.5 * rho * cdn * d * l * wet, ct = 0.5 * rho * cdt * kPi * d * l * wet;
  // F = c |v| v (on the relative velocity; the rope's velocity enters with a minus sign):
  // dF/dv_rope = -c (|v| I + v v^T / |v|) on each part.
  out.force = cn * n * vn + ct * std::abs(vt) * vt * tangent;
  const Eigen::Matrix3d tt = tangent * tangent.transpose();
  const Eigen::Matrix3d pn = Eigen::Matrix3d::Identity() - tt;
  if (n > 0) out.damping += cn * (n * pn + vn * vn.transpose() / n);
  out.damping += 2 * ct * std::abs(vt) * tt;
  return out;
}

double JonswapTzOverTp(double gamma) {
  return 0.6673 + 0.05037 * gamma - 0.006230 * gamma * gamma +
         0.0003341 * gamma * gamma * gamma;
}

SplashEstimate DnvSplashZone(const SplashInputs& in) {
  SplashEstimate e;
  const PayloadHydroParams& p = in.payload;
  const double rho = in.rho, g = in.g;
  e.static_max = in.mass * g;
  e.static_min = (in.mass - rho * p.volume) * g;
  const double w = 2 * kPi / in.tz;
  const double d = 0.25 * p.height;  // the wetted part's centre, half submerged
  const double decay = std::exp(-4 * kPi * kPi * d / (in.tz * in.tz * g));
  e.v_w = in.zeta_a * w * decay;
  e.a_w = in.zeta_a * w * w * decay;
  const double vr = in.lowering_speed + std::hypot(in.crane_tip_velocity, e.v_w);
  e.slam = 0.5 * rho * p.slam_coefficient * p.area * vr * vr;
  e.drag = 0.5 * rho * p.drag_coefficient * p.area * vr * vr;
  const double a33 = p.FullAddedMass(rho);
  e.mass_force = std::hypot((in.mass + a33) * in.crane_tip_acceleration,
                            (rho * p.volume + a33) * e.a_w);
  // The displaced volume changes over the waterplane area V / H, at most by V.
  e.varying_buoyancy = rho * g * std::min(p.volume, in.zeta_a * p.volume / p.height);
  e.hydro = std::hypot(e.drag + e.slam, e.mass_force - e.varying_buoyancy);
  e.tension_max = e.static_max + e.hydro;
  e.tension_min = e.static_min - e.hydro;
  e.slack = e.hydro > 0.9 * e.static_min;
  return e;
}

}  // namespace ahc
