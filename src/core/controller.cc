#include "core/controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ahc {
namespace {

constexpr double kGravity = 9.81;

constexpr ParamSpec kControllerSpecs[] = {
    Choice("kind", "vs", "vs|backstepping|off",
           "vs: state-constrained VS law; backstepping: tracking only, no bounds; off: open loop"),
    Real("control_period", "s", 0.001, 1.0e-4, 0.1,
         "control tick (a multiple of the model timestep)"),
    Real("nominal_rod_mass", "kg", 400.0, 1.0, 1.0e6,
         "rod + pulley mass (its weight and the deck's acceleration act on it)"),
    Real("nominal_mass", "kg", 16400.0, 1.0, 1.0e7,
         "m_eq: inertia reflected to the piston, rod + 4 x payload (the payload moves 2x)"),
    Real("tension_filter_time", "s", 0.0, 0.0, 100.0,
         "low-pass time constant on the measured tension fed to f2 (0: raw)"),
    Real("nominal_bulk_modulus", "Pa", 1.2e9, 1.0e7, 3.0e9, "nominal effective bulk modulus"),
    Real("nominal_bore_diameter", "m", 0.09, 0.01, 1.0, "nominal bore"),
    Real("nominal_rod_diameter", "m", 0.063, 0.005, 1.0, "nominal rod diameter"),
    Real("nominal_dead_volume_cap", "m^3", 5.0e-4, 1.0e-7, 1.0, "nominal cap dead volume"),
    Real("nominal_dead_volume_rod", "m^3", 5.0e-4, 1.0e-7, 1.0, "nominal rod dead volume"),
    Real("nominal_supply_pressure", "Pa", 21.0e6, 1.0e5, 1.0e8, "nominal supply pressure"),
    Real("nominal_tank_pressure", "Pa", 0.3e6, 0.0, 1.0e7, "nominal tank pressure"),
    Real("nominal_internal_leakage", "m^3/(s Pa)", 0.0, 0.0, 1.0e-8, "nominal C_int"),
    Real("nominal_valve_rated_flow", "m^3/s", 6.6667e-4, 1.0e-7, 1.0, "nominal Q_N"),
    Real("nominal_valve_rated_pressure_drop", "Pa", 7.0e6, 1.0e5, 5.0e7, "nominal dp_N"),
    Real("k1", "1/s", 4.0, 1.0e-3, 1.0e4, "position-error gain k1, eq. (32)"),
    Real("k2", "1/s", 60.0, 1.0e-3, 1.0e5, "force-error gain k2, eq. (39)"),
    Real("rho", "m/s^2", 0.5, 0.0, 1.0e3, "robust gain rho, eq. (36)"),
    Real("rho_boundary", "m/s", 0.02, 1.0e-5, 10.0, "boundary layer of tanh(alpha2 / .) in nu"),
    Real("derivative_time", "s", 0.02, 0.0, 1.0, "filter time constant of phi3'"),
    Real("k_oa", "1/s", 2.0, 1.0e-3, 1.0e3, "slope k_OA of the linear approach, eq. (23)"),
    Real("position_min", "m", -0.12, -100.0, 100.0, "lower compensation bound x1_Lb"),
    Real("position_max", "m", 0.12, -100.0, 100.0, "upper compensation bound x1_Ub"),
    Real("velocity_min", "m/s", -0.09, -100.0, 100.0, "lower velocity bound"),
    Real("velocity_max", "m/s", 0.09, -100.0, 100.0, "upper velocity bound"),
    Real("acceleration_max", "m/s^2", 0.1, 1.0e-4, 100.0, "acceleration bound |x2'|"),
    Real("velocity_approach_time", "s", 0.1, 0.0, 10.0,
         "phi2 approaches a velocity bound no faster than (bound - phi2) / this (0: at a_max)"),
    Choice("observer", "on", "on|off", "friction observer, eq. (11)-(13)"),
    Real("observer_gain", "1/s", 20.0, 0.0, 1.0e4, "observer gain k"),
    Real("observer_exponent", "1", 1.0, 0.1, 5.0, "observer exponent mu"),
    Real("observer_eps", "m/s", 0.01, 1.0e-6, 1.0, "eps of tanh(v / eps), eq. (11)"),
};

double Sign(double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; }
double Root(double v) { return std::sqrt(std::max(v, 0.0)); }

}  // namespace

std::span<const ParamSpec> ControllerParams::Specs() { return kControllerSpecs; }

ControllerParams ControllerParams::From(const ParamSet& s) {
  ControllerParams p;
  const std::string& kind = s.Text("kind");
  p.kind = kind == "vs" ? ControllerKind::kVs
           : kind == "backstepping" ? ControllerKind::kBackstepping : ControllerKind::kOff;
  p.control_period = s.Real("control_period");
  p.mass = s.Real("nominal_mass");
  p.rod_mass = s.Real("nominal_rod_mass");
  p.tension_filter_time = s.Real("tension_filter_time");
  p.bulk_modulus = s.Real("nominal_bulk_modulus");
  p.bore_diameter = s.Real("nominal_bore_diameter");
  p.rod_diameter = s.Real("nominal_rod_diameter");
  p.dead_volume_cap = s.Real("nominal_dead_volume_cap");
  p.dead_volume_rod = s.Real("nominal_dead_volume_rod");
  p.supply_pressure = s.Real("nominal_supply_pressure");
  p.tank_pressure = s.Real("nominal_tank_pressure");
  p.internal_leakage = s.Real("nominal_internal_leakage");
  p.valve_rated_flow = s.Real("nominal_valve_rated_flow");
  p.valve_rated_pressure_drop = s.Real("nominal_valve_rated_pressure_drop");
  p.k1 = s.Real("k1");
  p.k2 = s.Real("k2");
  p.rho = s.Real("rho");
  p.rho_boundary = s.Real("rho_boundary");
  p.derivative_time = s.Real("derivative_time");
  p.k_oa = s.Real("k_oa");
  p.position_min = s.Real("position_min");
  p.position_max = s.Real("position_max");
  p.velocity_min = s.Real("velocity_min");
  p.velocity_max = s.Real("velocity_max");
  p.acceleration_max = s.Real("acceleration_max");
  p.velocity_approach_time = s.Real("velocity_approach_time");
  p.observer = s.Text("observer") == "on";
  p.observer_gain = s.Real("observer_gain");
  p.observer_exponent = s.Real("observer_exponent");
  p.observer_eps = s.Real("observer_eps");
  auto order = [&](const char* lo, const char* hi, const char* unit) {
    if (!(s.Real(lo) < s.Real(hi))) {
      FailConfig(s.prefix() + lo + " = " + FormatNumber(s.Real(lo)) + " " + unit +
                 ": must be below " + hi + " = " + FormatNumber(s.Real(hi)) + " " + unit);
    }
  };
  order("position_min", "position_max", "m");
  order("velocity_min", "velocity_max", "m/s");
  if (!(p.velocity_min < 0 && p.velocity_max > 0)) {
    FailConfig(s.prefix() + "velocity_min, velocity_max = " + FormatNumber(p.velocity_min) +
               ", " + FormatNumber(p.velocity_max) + " m/s: the range must contain 0");
  }
  if (!(p.rod_diameter < p.bore_diameter)) {
    FailConfig(s.prefix() + "nominal_rod_diameter = " + FormatNumber(p.rod_diameter) +
               " m: must be smaller than nominal_bore_diameter = " +
               FormatNumber(p.bore_diameter) + " m");
  }
  return p;
}

VsController::VsController(const ControllerParams& params, double x_min, double x_max)
    : p_(params), x_min_(x_min), x_max_(x_max) {
  if (p_.position_min < x_min || p_.position_max > x_max) {
    FailConfig("controller position bounds [" + FormatNumber(p_.position_min) + ", " +
               FormatNumber(p_.position_max) + "] m must lie within the mechanical stroke [" +
               FormatNumber(x_min) + ", " + FormatNumber(x_max) + "] m");
  }
  const double pi = std::numbers::pi;
  a_cap_ = pi / 4 * p_.bore_diameter * p_.bore_diameter;
  a_rod_ = pi / 4 * (p_.bore_diameter * p_.bore_diameter - p_.rod_diameter * p_.rod_diameter);
  k_valve_ = p_.valve_rated_flow / std::sqrt(p_.valve_rated_pressure_drop / 2);
}

double VsController::UpperApproach(double x, double* slope) const {
  const double a = p_.acceleration_max, k = p_.k_oa, xb = p_.position_max;
  const double x_a = xb - a / (k * k), x_p = xb - a / (2 * k * k);
  if (x >= x_a) {
    if (slope) *slope = -k;
    return k * (xb - x);
  }
  const double r = std::sqrt(2 * a * (x_p - x));
  if (slope) *slope = -a / r;
  return r;
}

double VsController::LowerApproach(double x, double* slope) const {
  // Mirror image: the allowed downward speed (positive number) near the lower bound.
  const double a = p_.acceleration_max, k = p_.k_oa, xb = p_.position_min;
  const double x_a = xb + a / (k * k), x_p = xb + a / (2 * k * k);
  if (x <= x_a) {
    if (slope) *slope = -k;
    return k * (x - xb);
  }
  const double r = std::sqrt(2 * a * (x - x_p));
  if (slope) *slope = a / r;
  return r;
}

ControlOutput VsController::Update(const ControllerState& s, const ControlInput& in,
                                   ControllerState* next) const {
  *next = s;
  ControlOutput out;
  out.x_ref = -0.5 * in.heave;
  const double m = p_.mass, tc = p_.control_period;
  const double x3 = a_cap_ * in.p_cap - a_rod_ * in.p_rod;
  // Measured tension, optionally low-passed (state), and the rod's own weight and deck accel.
  double tension = in.tension;
  if (p_.tension_filter_time > 0) {
    tension = s.primed_tension > 0
                  ? s.tension + (in.tension - s.tension) * tc / (p_.tension_filter_time + tc)
                  : in.tension;
  }
  next->tension = tension;
  next->primed_tension = 1;
  const double f2 = -2.0 * tension - p_.rod_mass * (kGravity + in.heave_accel);

  // Friction observer, eq. (12)-(13), explicit over the tick. It watches the rod's free body
  // (the measured tension is one of its forces), so its mass is the rod's.
  double friction = 0.0;
  if (p_.observer) {
    const double k = p_.observer_gain, mu = p_.observer_exponent, mo = p_.rod_mass;
    const double av = std::abs(in.v), th = std::tanh(in.v / p_.observer_eps);
    const double a_hat = s.z_f - k * std::pow(av, mu);
    friction = mo * a_hat * th;
    const double w_f = (x3 + f2) / mo;
    const double rate = av > 0 ? k * mu * std::pow(av, mu - 1) * (w_f - a_hat * th) * Sign(in.v)
                               : 0.0;
    next->z_f = s.z_f + tc * rate;
  }
  out.friction_est = friction;

  if (p_.kind == ControllerKind::kOff || !in.enabled) {
    out.mode = kOffMode;
    next->mode = kOffMode;
    next->primed = 0;
    return out;
  }

  // Virtual control of x2: tracking, eq. (32), then the VS law.
  const double xd = out.x_ref, xd_dot = -0.5 * in.heave_rate, xd_ddot = -0.5 * in.heave_accel;
  const double e1 = in.x - xd;
  double phi2 = xd_dot - p_.k1 * e1;
  double phi2_dot = xd_ddot - p_.k1 * (in.v - xd_dot);
  double e1_term = e1;
  int mode = kTracking;
  if (p_.kind == ControllerKind::kVs) {
    double up_slope, lo_slope;
    const double up = UpperApproach(in.x, &up_slope), lo = LowerApproach(in.x, &lo_slope);
    const double hi = std::min(p_.velocity_max, up), low = std::max(p_.velocity_min, -lo);
    if (phi2 > hi) {
      mode = up < p_.velocity_max ? kPositionUpper : kVelocityUpper;
    } else if (phi2 < low) {
      mode = -lo > p_.velocity_min ? kPositionLower : kVelocityLower;
    }
    switch (mode) {
      case kPositionUpper: phi2 = up; phi2_dot = up_slope * in.v; break;
      case kVelocityUpper: phi2 = p_.velocity_max; phi2_dot = 0; break;
      case kPositionLower: phi2 = -lo; phi2_dot = -lo_slope * in.v; break;
      case kVelocityLower: phi2 = p_.velocity_min; phi2_dot = 0; break;
      default: break;
    }
    if (mode != kTracking) e1_term = 0.0;  // the bound, not x_d, is the target now
    // The acceleration bound |x2'| <= a_max: phi2 may not move faster than a_max between ticks
    // (a switch of law would otherwise ask for a velocity step).
    phi2_dot = std::clamp(phi2_dot, -p_.acceleration_max, p_.acceleration_max);
    if (s.primed > 0) {
      // Near a velocity bound the ramp eases in (first order, time constant
      // velocity_approach_time): the velocity loop lags an a_max ramp, and a ramp that stops
      // dead at the bound would carry the piston past it.
      double up = p_.acceleration_max * tc, down = up;
      if (p_.velocity_approach_time > 0) {
        const double ease = tc / (p_.velocity_approach_time + tc);
        up = std::min(up, std::max(0.0, p_.velocity_max - s.phi2) * ease);
        down = std::min(down, std::max(0.0, s.phi2 - p_.velocity_min) * ease);
      }
      const double limited = std::clamp(phi2, s.phi2 - down, s.phi2 + up);
      if (limited != phi2) {
        phi2_dot = (limited - s.phi2) / tc;
        phi2 = limited;
      }
    }
  }
  next->phi2 = phi2;
  out.mode = mode;
  out.phi2 = phi2;

  // Force level, eq. (36).
  const double alpha2 = in.v - phi2;
  const double nu = -p_.rho * std::tanh(alpha2 / p_.rho_boundary);
  const double phi3 = friction - f2 - m * e1_term + m * (phi2_dot + nu);
  double phi3_rate = 0.0;
  if (s.primed > 0 && s.mode == mode) {
    const double raw = (phi3 - s.phi3) / tc;
    phi3_rate = s.phi3_rate + (raw - s.phi3_rate) * tc / (p_.derivative_time + tc);
  }
  next->phi3 = phi3;
  next->phi3_rate = phi3_rate;
  next->mode = mode;
  next->primed = 1;

  // Valve, eq. (39): the chamber stiffnesses at the measured position.
  const double vc = p_.dead_volume_cap + a_cap_ * (in.x - x_min_);
  const double vr = p_.dead_volume_rod + a_rod_ * (x_max_ - in.x);
  const double hc = p_.bulk_modulus / std::max(vc, 1e-9);
  const double hr = p_.bulk_modulus / std::max(vr, 1e-9);
  const double f3 = (a_cap_ * a_cap_ * hc + a_rod_ * a_rod_ * hr) * in.v;
  const double f5 = (a_cap_ * hc + a_rod_ * hr) * p_.internal_leakage * (in.p_cap - in.p_rod);
  const double alpha3 = x3 - phi3;
  const double numerator = f3 + f5 + phi3_rate - alpha2 / m - p_.k2 * alpha3;
  const double ps = p_.supply_pressure, pt = p_.tank_pressure;
  const double f4 = numerator >= 0
      ? k_valve_ * (a_cap_ * hc * Root(ps - in.p_cap) + a_rod_ * hr * Root(in.p_rod - pt))
      : k_valve_ * (a_cap_ * hc * Root(in.p_cap - pt) + a_rod_ * hr * Root(ps - in.p_rod));
  const double f4_floor = 1e-3 * k_valve_ * (a_cap_ * hc + a_rod_ * hr) * std::sqrt(ps);
  out.u = std::clamp(numerator / std::max(f4, f4_floor), -1.0, 1.0);
  return out;
}

}  // namespace ahc
