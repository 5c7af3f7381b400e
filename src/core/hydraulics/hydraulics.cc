#include "core/hydraulics/hydraulics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <numbers>

#include <unsupported/Eigen/MatrixFunctions>

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

// Defaults: the rig of design note section 4, sized in docs/hydraulics.md.
constexpr ParamSpec kCylinderSpecs[] = {
    Real("bore_diameter", "m", 0.09, 0.01, 1.0, "piston (bore) diameter"),
    Real("rod_diameter", "m", 0.063, 0.005, 1.0, "rod diameter (< bore)"),
    Real("dead_volume_cap", "m^3", 5.0e-4, 1.0e-7, 1.0, "cap-side dead volume incl. hoses"),
    Real("dead_volume_rod", "m^3", 5.0e-4, 1.0e-7, 1.0, "rod-side dead volume incl. hoses"),
    Real("bulk_modulus", "Pa", 1.2e9, 1.0e7, 3.0e9, "effective bulk modulus (oil + hoses)"),
    Real("supply_pressure", "Pa", 21.0e6, 1.0e5, 1.0e8, "supply pressure p_s"),
    Real("tank_pressure", "Pa", 0.3e6, 0.0, 1.0e7, "tank (return) pressure p_t"),
    Real("cavitation_pressure", "Pa", 1.0e4, 0.0, 1.0e6, "absolute pressure floor (vapour)"),
    Real("internal_leakage", "m^3/(s Pa)", 0.0, 0.0, 1.0e-8,
         "cap-to-rod leakage C_int (0: ideal seals; > 0 makes a centred rod drift)"),
    Real("external_leakage", "m^3/(s Pa)", 0.0, 0.0, 1.0e-8, "leakage of each chamber to drain"),
    Real("valve_rated_flow", "m^3/s", 6.6667e-4, 1.0e-7, 1.0,
         "rated flow Q_N at the rated drop (default 40 L/min)"),
    Real("valve_rated_pressure_drop", "Pa", 7.0e6, 1.0e5, 5.0e7,
         "rated drop over both metering edges (default 70 bar)"),
    Real("valve_bandwidth", "Hz", 50.0, 1.0, 1000.0, "spool natural frequency"),
    Real("valve_damping", "1", 0.7, 0.05, 5.0, "spool damping ratio"),
    Real("laminar_pressure", "Pa", 1.0e5, 1.0, 1.0e6, "orifice laminar-turbulent transition drop"),
    Real("relief_pressure", "Pa", 21.5e6, 1.0e5, 1.0e8,
         "cracking pressure of the port relief (shock) valves"),
    Real("relief_conductance", "m^3/(s Pa)", 5.0e-9, 0.0, 1.0e-6,
         "relief flow per Pa above cracking (default 300 L/min per MPa; 0: no reliefs)"),
    Real("initial_cap_pressure", "Pa", 0.0, 0.0, 1.0e8,
         "cap pressure at reset; 0: derived, so the rod holds its static load"),
    Real("initial_rod_pressure", "Pa", 1.0e6, 0.0, 1.0e8, "rod pressure at reset"),
};

std::string Named(const ParamSet& set, const char* name) {
  return set.prefix() + name + " = " + FormatNumber(set.Real(name));
}

}  // namespace

std::span<const ParamSpec> CylinderParams::Specs() { return kCylinderSpecs; }

CylinderParams CylinderParams::From(const ParamSet& c, const ParamSet& f) {
  CylinderParams p;
  p.bore_diameter = c.Real("bore_diameter");
  p.rod_diameter = c.Real("rod_diameter");
  p.dead_volume_cap = c.Real("dead_volume_cap");
  p.dead_volume_rod = c.Real("dead_volume_rod");
  p.bulk_modulus = c.Real("bulk_modulus");
  p.supply_pressure = c.Real("supply_pressure");
  p.tank_pressure = c.Real("tank_pressure");
  p.cavitation_pressure = c.Real("cavitation_pressure");
  p.internal_leakage = c.Real("internal_leakage");
  p.external_leakage = c.Real("external_leakage");
  p.valve_rated_flow = c.Real("valve_rated_flow");
  p.valve_rated_pressure_drop = c.Real("valve_rated_pressure_drop");
  p.valve_bandwidth = c.Real("valve_bandwidth");
  p.valve_damping = c.Real("valve_damping");
  p.laminar_pressure = c.Real("laminar_pressure");
  p.relief_pressure = c.Real("relief_pressure");
  p.relief_conductance = c.Real("relief_conductance");
  p.initial_cap_pressure = c.Real("initial_cap_pressure");
  p.initial_rod_pressure = c.Real("initial_rod_pressure");
  p.friction = LuGreParams::From(f);
  if (!(p.rod_diameter < p.bore_diameter)) {
    FailConfig(Named(c, "rod_diameter") + " m: must be smaller than bore_diameter = " +
               FormatNumber(p.bore_diameter) + " m");
  }
  if (!(p.tank_pressure < p.supply_pressure)) {
    FailConfig(Named(c, "supply_pressure") + " Pa: must exceed tank_pressure = " +
               FormatNumber(p.tank_pressure) + " Pa");
  }
  if (p.relief_conductance > 0 && p.relief_pressure < p.supply_pressure) {
    FailConfig(Named(c, "relief_pressure") + " Pa: must not be below supply_pressure = " +
               FormatNumber(p.supply_pressure) + " Pa (the reliefs would bleed a stalled rod)");
  }
  if (p.cavitation_pressure > p.tank_pressure) {
    FailConfig(Named(c, "cavitation_pressure") + " Pa: must not exceed tank_pressure = " +
               FormatNumber(p.tank_pressure) + " Pa");
  }
  for (const char* name : {"initial_cap_pressure", "initial_rod_pressure"}) {
    const double v = c.Real(name);
    if (std::string(name) == "initial_cap_pressure" && v == 0) continue;  // derived
    if (v < p.cavitation_pressure || v > p.supply_pressure) {
      FailConfig(Named(c, name) + " Pa: must lie in [cavitation_pressure, supply_pressure] = [" +
                 FormatNumber(p.cavitation_pressure) + ", " + FormatNumber(p.supply_pressure) +
                 "] Pa");
    }
  }
  return p;
}

double CylinderParams::StaticCapPressure(double hold_force) const {
  return (hold_force + rod_area() * initial_rod_pressure) / cap_area();
}

double CylinderParams::MaxHoldForce(double velocity) const {
  // Full-open supply edge: Q = k sqrt(p_s - p_cap) = A_cap v  =>  p_s - p_cap = (A_cap v / k)^2.
  const double drop = std::pow(cap_area() * velocity / valve_coefficient(), 2);
  return cap_area() * (supply_pressure - drop) - rod_area() * initial_rod_pressure;
}

double CylinderParams::MaxLoweringForce() const {
  // Lowering an overrunning load at steady speed with the 4-way valve open to u < 0: the same
  // opening meters the cap out to tank and the supply into the annulus, so
  // A_cap v = k x s(p_cap - p_t) and A_rod v = k x s(p_s - p_rod): p_cap - p_t = b (p_s - p_rod),
  // b = (A_cap / A_rod)^2. With the cap at its relief, the load that is still lowered in control:
  const double b = std::pow(cap_area() / rod_area(), 2);
  const double p_rod = supply_pressure - (relief_pressure - tank_pressure) / b;
  return cap_area() * relief_pressure - rod_area() * std::max(p_rod, 0.0);
}

double CylinderParams::LoweringCapPressure(double force) const {
  // The lowering balance above with the load `force`: A_cap p_cap - A_rod p_rod = force.
  const double b = std::pow(cap_area() / rod_area(), 2);
  const double p_rod = (cap_area() * (tank_pressure + b * supply_pressure) - force) /
                       (cap_area() * b + rod_area());
  return tank_pressure + b * (supply_pressure - p_rod);
}

double CylinderParams::HoldingSupplyPressure(double force, double velocity) const {
  return (force + rod_area() * initial_rod_pressure) / cap_area() +
         std::pow(cap_area() * velocity / valve_coefficient(), 2);
}

double CylinderParams::RequiredBore(double force, double velocity) const {
  // A larger bore holds more until the valve's flow to fill it at `velocity` runs out: the
  // smallest (to 1 mm, rod kept, up to 4x) that holds and lowers the load; -1 if none does.
  CylinderParams q = *this;
  for (double b = bore_diameter; b <= 4 * bore_diameter; b += 0.001) {
    q.bore_diameter = b;
    const double lower = q.relief_conductance > 0 ? q.MaxLoweringForce() : INFINITY;
    if (std::min(q.MaxHoldForce(velocity), lower) >= force) return b;
  }
  return -1;
}

double CylinderParams::cap_area() const { return kPi / 4 * bore_diameter * bore_diameter; }
double CylinderParams::rod_area() const {
  return kPi / 4 * (bore_diameter * bore_diameter - rod_diameter * rod_diameter);
}
double CylinderParams::valve_coefficient() const {
  return valve_rated_flow / std::sqrt(valve_rated_pressure_drop / 2);
}

Cylinder::Cylinder(const CylinderParams& params, double x_min, double x_max, double dt)
    : p_(params), lugre_(params.friction), x_min_(x_min), x_max_(x_max), dt_(dt) {
  if (!(x_max > x_min)) {
    FailConfig("cylinder stroke [" + FormatNumber(x_min) + ", " + FormatNumber(x_max) +
               "] m is empty: the rod joint needs a range (its mechanical stroke)");
  }
  if (!(dt > 0)) FailConfig("cylinder: timestep must be positive");
  a_cap_ = p_.cap_area();
  a_rod_ = p_.rod_area();
  k_ = p_.valve_coefficient();
  // Exact discretization of the spool: [x; x'] grows by exp(A dt), input by A^-1 (e^{A dt} - I) B.
  const double w = 2 * kPi * p_.valve_bandwidth, zeta = p_.valve_damping;
  Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
  aug(0, 1) = 1.0;
  aug(1, 0) = -w * w;
  aug(1, 1) = -2 * zeta * w;
  aug(1, 2) = w * w;
  const Eigen::Matrix3d e = (aug * dt).exp();
  spool_phi_ = e.topLeftCorner<2, 2>();
  spool_gamma_ = e.topRightCorner<2, 1>();
}

namespace {

constexpr StateField<CylinderState> kCylinderStateFields[] = {
    {"p_cap", &CylinderState::p_cap, 0.0, "Pa"},
    {"p_rod", &CylinderState::p_rod, 0.0, "Pa"},
    {"spool", &CylinderState::spool, 0.0, "1"},
    {"spool_rate", &CylinderState::spool_rate, 0.0, "1/s"},
    {"bristle", &CylinderState::bristle, 0.0, "m"},
};
static_assert(std::size(kCylinderStateFields) == CylinderState::kSize);

}  // namespace

std::span<const StateField<CylinderState>> CylinderState::Fields() { return kCylinderStateFields; }

CylinderState Cylinder::InitialState() const {
  CylinderState s;
  s.p_cap = p_.initial_cap_pressure;
  s.p_rod = p_.initial_rod_pressure;
  return s;
}

double Cylinder::OilColumnStiffness(double x) const {
  return p_.bulk_modulus * (a_cap_ * a_cap_ / CapVolume(x) + a_rod_ * a_rod_ / RodVolume(x));
}

double Cylinder::CapVolume(double x) const {
  return std::max(0.1 * p_.dead_volume_cap, p_.dead_volume_cap + a_cap_ * (x - x_min_));
}
double Cylinder::RodVolume(double x) const {
  return std::max(0.1 * p_.dead_volume_rod, p_.dead_volume_rod + a_rod_ * (x_max_ - x));
}

double Cylinder::Orifice(double dp) const {
  return dp / std::pow(dp * dp + p_.laminar_pressure * p_.laminar_pressure, 0.25);
}
double Cylinder::OrificeSlope(double dp) const {
  const double q = dp * dp + p_.laminar_pressure * p_.laminar_pressure;
  return (0.5 * dp * dp + p_.laminar_pressure * p_.laminar_pressure) / std::pow(q, 1.25);
}

ChamberFlows Cylinder::Flows(const CylinderState&, double p_cap, double p_rod, double spool,
                             double supply) const {
  ChamberFlows f;
  const double ps = supply > 0 ? supply : p_.supply_pressure;
  if (spool >= 0) {
    f.valve_cap = k_ * spool * Orifice(ps - p_cap);
    f.valve_rod = -k_ * spool * Orifice(p_rod - p_.tank_pressure);
  } else {
    f.valve_cap = k_ * spool * Orifice(p_cap - p_.tank_pressure);
    f.valve_rod = -k_ * spool * Orifice(ps - p_rod);
  }
  if (supply > 0 && spool >= 0 && p_cap > ps) f.valve_cap = 0.0;  // the check valve
  if (supply > 0 && spool < 0 && p_rod > ps) f.valve_rod = 0.0;
  f.internal = p_.internal_leakage * (p_cap - p_rod);
  f.external_cap = p_.external_leakage * (p_cap - p_.tank_pressure);
  f.external_rod = p_.external_leakage * (p_rod - p_.tank_pressure);
  f.relief_cap = p_.relief_conductance * std::max(0.0, p_cap - p_.relief_pressure);
  f.relief_rod = p_.relief_conductance * std::max(0.0, p_rod - p_.relief_pressure);
  return f;
}

double Cylinder::HydraulicForce(const CylinderState& s) const {
  return a_cap_ * s.p_cap - a_rod_ * s.p_rod;
}
double Cylinder::FrictionForce(const CylinderState& s, double v) const {
  return lugre_.Force(s.bristle, v);
}
double Cylinder::Force(const CylinderState& s, double v) const {
  return HydraulicForce(s) - FrictionForce(s, v);
}

Eigen::Vector2d Cylinder::PressureRates(const CylinderState& s, double x, double v) const {
  const ChamberFlows f = Flows(s, s.p_cap, s.p_rod, s.spool);
  const double beta = p_.bulk_modulus;
  return {beta / CapVolume(x) *
              (f.valve_cap - a_cap_ * v - f.internal - f.external_cap - f.relief_cap),
          beta / RodVolume(x) *
              (f.valve_rod + a_rod_ * v + f.internal - f.external_rod - f.relief_rod)};
}

CylinderState Cylinder::Step(const CylinderState& s, const CylinderInput& in,
                             ChamberFlows* flows) const {
  CylinderState n = s;
  // Spool: exact for a command held over the step; the stops at +-1 absorb its motion.
  const double u = std::clamp(in.u, -1.0, 1.0);
  if (in.spool_stuck) {
    n.spool_rate = 0.0;  // frozen where it is
  } else {
    const Eigen::Vector2d spool =
        spool_phi_ * Eigen::Vector2d(s.spool, s.spool_rate) + spool_gamma_ * u;
    n.spool = spool(0);
    n.spool_rate = spool(1);
    if (std::abs(n.spool) > 1.0) {
      n.spool = std::clamp(n.spool, -1.0, 1.0);
      n.spool_rate = 0.0;
    }
  }
  n.bristle = lugre_.StepBristle(s.bristle, in.v, dt_);

  // Pressures: backward Euler, Newton on the 2x2 system (diagonally dominant: converges fast).
  const double beta = p_.bulk_modulus, pt = p_.tank_pressure;
  const bool tripped = in.supply_pressure > 0;
  const double ps = tripped ? in.supply_pressure : p_.supply_pressure;
  const double hc = dt_ * beta / CapVolume(in.x), hr = dt_ * beta / RodVolume(in.x);
  const double ci = p_.internal_leakage, ce = p_.external_leakage;
  const double xv = n.spool * std::clamp(in.block, 0.0, 1.0);  // the blocking valves in series
  const double prel = p_.relief_pressure, grel = p_.relief_conductance;
  double pc = s.p_cap, pr = s.p_rod;
  for (int it = 0; it < 30; ++it) {
    double qc, qr, dqc, dqr;
    if (xv >= 0) {
      qc = k_ * xv * Orifice(ps - pc);
      dqc = -k_ * xv * OrificeSlope(ps - pc);
      qr = -k_ * xv * Orifice(pr - pt);
      dqr = -k_ * xv * OrificeSlope(pr - pt);
    } else {
      qc = k_ * xv * Orifice(pc - pt);
      dqc = k_ * xv * OrificeSlope(pc - pt);
      qr = -k_ * xv * Orifice(ps - pr);
      dqr = k_ * xv * OrificeSlope(ps - pr);
    }
    // After a pump trip the pressure line's check valve opens only toward the chamber.
    if (tripped && xv >= 0 && pc > ps) qc = dqc = 0.0;
    if (tripped && xv < 0 && pr > ps) qr = dqr = 0.0;
    const double gc = pc > prel ? grel : 0.0, gr = pr > prel ? grel : 0.0;
    const double rc = pc - s.p_cap - hc * (qc - a_cap_ * in.v - ci * (pc - pr) - ce * (pc - pt) -
                                           gc * (pc - prel));
    const double rr = pr - s.p_rod - hr * (qr + a_rod_ * in.v + ci * (pc - pr) - ce * (pr - pt) -
                                           gr * (pr - prel));
    const double j11 = 1 - hc * (dqc - ci - ce - gc), j12 = -hc * ci;
    const double j21 = -hr * ci, j22 = 1 - hr * (dqr - ci - ce - gr);
    const double det = j11 * j22 - j12 * j21;
    const double dpc = (j22 * rc - j12 * rr) / det, dpr = (j11 * rr - j21 * rc) / det;
    pc -= dpc;
    pr -= dpr;
    pc = std::max(pc, p_.cavitation_pressure);
    pr = std::max(pr, p_.cavitation_pressure);
    if (std::abs(dpc) + std::abs(dpr) < 1e-9 * (std::abs(pc) + std::abs(pr) + ps)) break;
  }
  n.p_cap = pc;
  n.p_rod = pr;
  if (flows) *flows = Flows(n, pc, pr, xv, ps);
  return n;
}

}  // namespace ahc
