#include "core/control/controller.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

namespace ahc {

std::string ControllerModeName(double mode) {
  switch (static_cast<int>(std::lround(mode))) {
    case kTracking: return "tracking";
    case kPositionUpper: return "upper position bound";
    case kPositionLower: return "lower position bound";
    case kVelocityUpper: return "upper velocity bound";
    case kVelocityLower: return "lower velocity bound";
    case kOffMode: return "off";
    case kStopping: return "fault: stopping";
    case kHolding: return "fault: holding";
    case kLocking: return "fault: locked";
    default: return "mode " + std::to_string(static_cast<int>(std::lround(mode)));
  }
}
namespace {

constexpr double kGravity = 9.81;
// The share of the annulus' force by which the nominal model may miss the plant's before the
// persistent tension check may trip: the annulus is the bore's area less the rod's, so a rod
// diameter's error multiplies there (a 0.08 m rod against a nominal 0.063 m in a 0.09 m bore:
// 59 % less annulus), and the law still holds such a plant.
constexpr double kAnnulusTolerance = 0.75;
// A tension residual this many times fault_tension_error trips the tension fault at once.
constexpr double kGrossTension = 2.5;
// The safe state's stop decelerates at this fraction of the acceleration bound (or harder, up to
// the bound, where the position bound ahead needs it).
constexpr double kStopFraction = 0.7;

constexpr ParamSpec kControllerSpecs[] = {
    Choice("kind", "vs", "vs|vs_published|backstepping|off",
           "vs: VS law on the planned reference; vs_published: the paper's VS law on x_d = -w/2; "
           "backstepping: tracking only, no bounds; off: open loop"),
    Real("control_period", "s", 0.001, 1.0e-4, 0.1,
         "control tick (a multiple of the model timestep)"),
    Real("nominal_rod_mass", "kg", 0.0, 0.0, 1.0e6,
         "rod + pulley mass (its weight and the deck's acceleration act on it); 0: the model's"),
    Real("nominal_mass", "kg", 0.0, 0.0, 1.0e7,
         "m_eq: inertia reflected to the piston, rod + 4 x payload (the payload moves 2x); "
         "0: derived from the model's masses and the rope's path"),
    Real("tension_filter_time", "s", 0.0, 0.0, 100.0,
         "low-pass time constant on the measured tension fed forward in f2 (the friction observer "
         "takes it raw; 0: raw)"),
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
    Real("yield_band", "Pa", 1.0e6, 0.0, 1.0e8,
         "overload: where the cap pressure and the load's pressure (2T + m_rod g) / A_cap both "
         "come within this of the supply, the valve opens the cap to the supply, fully at "
         "supply pressure: the rod yields instead of locking (0: off)"),
    Choice("valve_gain_adapt", "on", "on|off",
           "estimate the valve's flow gain against the nominal valve online (least squares on "
           "the measured pressures, spool and velocity) and divide eq. (39) by it (off: 1)"),
    Real("valve_gain_time", "s", 10.0, 0.5, 3600.0, "forgetting time of the valve-gain estimate"),
    Real("valve_gain_block", "s", 0.05, 1.0e-3, 10.0,
         "the estimate's blocks: the flows are summed over this long before each fit"),
    Real("valve_gain_min", "1", 0.5, 0.05, 1.0, "the valve-gain estimate's lower projection"),
    Real("valve_gain_max", "1", 2.0, 1.0, 20.0, "the valve-gain estimate's upper projection"),
    Real("valve_gain_prior", "1", 0.005, 1.0e-6, 1.0,
         "the estimate's prior toward 1: worth this spool opening held over valve_gain_time"),
    Real("k1", "1/s", 4.0, 1.0e-3, 1.0e4, "position-error gain k1, eq. (32)"),
    Real("k2", "1/s", 60.0, 1.0e-3, 1.0e5, "force-error gain k2, eq. (39)"),
    Real("rho", "m/s^2", 0.5, 0.0, 1.0e3, "robust gain rho, eq. (36)"),
    Real("rho_boundary", "m/s", 0.02, 1.0e-5, 10.0, "boundary layer of tanh(alpha2 / .) in nu"),
    Real("derivative_time", "s", 0.03, 0.0, 1.0, "filter time constant of phi3'"),
    Real("k_oa", "1/s", 2.0, 1.0e-3, 1.0e3, "slope k_OA of the linear approach, eq. (23)"),
    Real("position_min", "m", -0.12, -100.0, 100.0, "lower compensation bound x1_Lb"),
    Real("position_max", "m", 0.12, -100.0, 100.0, "upper compensation bound x1_Ub"),
    Real("velocity_min", "m/s", -0.09, -100.0, 100.0, "lower velocity bound"),
    Real("velocity_max", "m/s", 0.09, -100.0, 100.0, "upper velocity bound"),
    Real("acceleration_max", "m/s^2", 0.1, 1.0e-4, 100.0, "acceleration bound |x2'|"),
    Real("velocity_approach_time", "s", 0.1, 0.0, 10.0,
         "phi2 approaches a velocity bound no faster than (bound - phi2) / this (0: at a_max)"),
    Choice("observer", "on", "on|published|off",
           "friction observer, eq. (11)-(13). on: kind vs_published's as published, the other "
           "kinds' in the stick-aware form (controller.h: it cannot wind up while the rod sticks, "
           "and it pushes the way phi2 asks; the same while the rod slides); published: as "
           "published with any kind; off: none"),
    Real("observer_gain", "1/s", 20.0, 0.0, 1.0e4, "observer gain k"),
    Real("observer_exponent", "1", 1.0, 0.1, 5.0, "observer exponent mu"),
    Real("observer_eps", "m/s", 0.002, 1.0e-6, 1.0,
         "eps of tanh(v / eps), eq. (11): the width of friction's sign change at reversal"),
    Real("engage_time", "s", 5.0, 0.0, 600.0,
         "start-up: compensation fades in over this time once the heave estimate is valid"),
    Real("plan_step", "s", 0.2, 1.0e-3, 1.0, "planner step D (a multiple of control_period)"),
    Integer("plan_steps", 20, 2, 100, "planner horizon K, in steps"),
    Real("plan_forecast_time", "s", 4.0, 0.01, 100.0,
         "weight of the k-th residual: exp(-k D / this) (trust in the forecast)"),
    Real("plan_effort", "s^4", 0.0, 0.0, 100.0, "weight of the planned acceleration squared"),
    Real("plan_smoothness", "s^4", 1.0, 0.0, 1.0e4,
         "weight of the planned acceleration's step-to-step change squared"),
    Real("plan_payload_acceleration", "s^4", 0.0, 0.0, 1.0e4,
         "weight of the payload's acceleration squared (the rope tension's dynamic part)"),
    Real("plan_margin", "1", 0.02, 0.0, 0.5,
         "fraction the planner tightens the position and velocity bounds by"),
    Real("plan_acceleration_share", "1", 0.75, 0.1, 1.0,
         "fraction of acceleration_max the plan may use (the rest is the tracking loop's)"),
    Real("plan_blend_time", "s", 5.0, 0.0, 600.0,
         "where neither the plan nor the sea needs the bounds, the reference blends into the "
         "direct one over this time (true heave only: a measured one never blends)"),
    Real("frequency_time", "s", 60.0, 1.0, 3600.0,
         "averaging time of the heave's mean frequency (the planner's forecast)"),
    Real("rope_period", "s", 0.0, 0.0, 60.0,
         "undamped period of the payload's axial mode on its rope; 0: derived, "
         "2 pi sqrt(m L0 / EA) of the payload on the rope over the rod (none: no rope terms)"),
    Real("rope_damping_ratio", "1", 0.0, 0.0, 0.9,
         "the rope's own damping ratio of that mode, with an explicit rope_period (derived with "
         "it otherwise, c / (2 sqrt(k m)))"),
    Choice("shaper", "on", "on|off",
           "zero-vibration input shaper on the planned reference at the rope's mode: the plan does "
           "not ring the rope (kind vs)"),
};

constexpr ControllerState::Field kStateFields[] = {
    {"observer_z", &ControllerState::z_f, 0.0, "m/s^2"},
    {"phi3", &ControllerState::phi3, 0.0, "N"},
    {"phi3_rate", &ControllerState::phi3_rate, 0.0, "N/s"},
    {"mode", &ControllerState::mode, kOffMode, "1"},
    {"primed", &ControllerState::primed, 0.0, "1"},
    {"tension", &ControllerState::tension, 0.0, "N"},
    {"primed_tension", &ControllerState::primed_tension, 0.0, "1"},
    {"phi2", &ControllerState::phi2, 0.0, "m/s"},
    {"engaged", &ControllerState::engaged, 0.0, "s"},
    {"plan_x", &ControllerState::plan_x, 0.0, "m"},
    {"plan_v", &ControllerState::plan_v, 0.0, "m/s"},
    {"plan_a", &ControllerState::plan_a, 0.0, "m/s^2"},
    {"plan_ticks", &ControllerState::plan_ticks, -1.0, "1"},
    {"heave_m2", &ControllerState::heave_m2, 0.0, "m^2"},
    {"rate_m2", &ControllerState::rate_m2, 0.0, "m^2/s^2"},
    {"heave_peak", &ControllerState::heave_peak, 0.0, "m"},
    {"rate_peak", &ControllerState::rate_peak, 0.0, "m/s"},
    {"accel_peak", &ControllerState::accel_peak, 0.0, "m/s^2"},
    {"plan_target", &ControllerState::plan_target, 0.0, "1"},
    {"plan_blend", &ControllerState::plan_blend, 0.0, "1"},
    {"plan_blend_rate", &ControllerState::plan_blend_rate, 0.0, "1/s"},
    {"shaper_x", &ControllerState::shaper_x, 0.0, "m"},
    {"shaper_v", &ControllerState::shaper_v, 0.0, "m/s"},
    {"shaper_a", &ControllerState::shaper_a, 0.0, "m/s^2"},
    {"shaper_a0", &ControllerState::shaper_a0, 0.0, "m/s^2"},
    {"shaper_a1", &ControllerState::shaper_a1, 0.0, "m/s^2"},
    {"shaper_a2", &ControllerState::shaper_a2, 0.0, "m/s^2"},
    {"shaper_a3", &ControllerState::shaper_a3, 0.0, "m/s^2"},
    {"shaper_a4", &ControllerState::shaper_a4, 0.0, "m/s^2"},
    {"shaper_a5", &ControllerState::shaper_a5, 0.0, "m/s^2"},
    {"shaper_a6", &ControllerState::shaper_a6, 0.0, "m/s^2"},
    {"shaper_a7", &ControllerState::shaper_a7, 0.0, "m/s^2"},
    {"shaper_a8", &ControllerState::shaper_a8, 0.0, "m/s^2"},
    {"shaper_a9", &ControllerState::shaper_a9, 0.0, "m/s^2"},
    {"shaper_a10", &ControllerState::shaper_a10, 0.0, "m/s^2"},
    {"shaper_a11", &ControllerState::shaper_a11, 0.0, "m/s^2"},
    {"shaper_a12", &ControllerState::shaper_a12, 0.0, "m/s^2"},
    {"shaper_a13", &ControllerState::shaper_a13, 0.0, "m/s^2"},
    {"shaper_a14", &ControllerState::shaper_a14, 0.0, "m/s^2"},
    {"shaper_a15", &ControllerState::shaper_a15, 0.0, "m/s^2"},
    {"shaper_due0", &ControllerState::shaper_due0, 0.0, "1"},
    {"shaper_due1", &ControllerState::shaper_due1, 0.0, "1"},
    {"shaper_due2", &ControllerState::shaper_due2, 0.0, "1"},
    {"shaper_due3", &ControllerState::shaper_due3, 0.0, "1"},
    {"shaper_due4", &ControllerState::shaper_due4, 0.0, "1"},
    {"shaper_due5", &ControllerState::shaper_due5, 0.0, "1"},
    {"shaper_due6", &ControllerState::shaper_due6, 0.0, "1"},
    {"shaper_due7", &ControllerState::shaper_due7, 0.0, "1"},
    {"shaper_due8", &ControllerState::shaper_due8, 0.0, "1"},
    {"shaper_due9", &ControllerState::shaper_due9, 0.0, "1"},
    {"shaper_due10", &ControllerState::shaper_due10, 0.0, "1"},
    {"shaper_due11", &ControllerState::shaper_due11, 0.0, "1"},
    {"shaper_due12", &ControllerState::shaper_due12, 0.0, "1"},
    {"shaper_due13", &ControllerState::shaper_due13, 0.0, "1"},
    {"shaper_due14", &ControllerState::shaper_due14, 0.0, "1"},
    {"shaper_due15", &ControllerState::shaper_due15, 0.0, "1"},
    {"fault", &ControllerState::fault, 0.0, "1"},
    {"supply_timer", &ControllerState::supply_timer, 0.0, "s"},
    {"spool_timer", &ControllerState::spool_timer, 0.0, "s"},
    {"tension_timer", &ControllerState::tension_timer, 0.0, "s"},
    {"u_last", &ControllerState::u_last, 0.0, "1"},
    {"u_lag", &ControllerState::u_lag, 0.0, "1"},
    {"mru_last", &ControllerState::mru_last, 0.0, "m"},
    {"mru_same", &ControllerState::mru_same, 0.0, "s"},
    {"mru_healthy", &ControllerState::mru_healthy, 0.0, "s"},
    {"mru_gap", &ControllerState::mru_gap, 0.0, "s"},
    {"mru_riding", &ControllerState::mru_riding, 0.0, "1"},
    {"stop_x", &ControllerState::stop_x, 0.0, "m"},
    {"stop_v", &ControllerState::stop_v, 0.0, "m/s"},
    {"stop_time", &ControllerState::stop_time, 0.0, "s"},
    {"lock_elapsed", &ControllerState::lock_elapsed, -1.0, "s"},
    {"friction_last", &ControllerState::friction_last, 0.0, "N"},
    {"v_last", &ControllerState::v_last, 0.0, "m/s"},
    {"valve_gain", &ControllerState::valve_gain, 1.0, "1"},
    {"gain_s_yphi", &ControllerState::gain_s_yphi, 0.0, "N^2"},
    {"gain_s_phiphi", &ControllerState::gain_s_phiphi, 0.0, "N^2"},
    {"gain_y", &ControllerState::gain_y, 0.0, "N"},
    {"gain_phi", &ControllerState::gain_phi, 0.0, "N"},
    {"gain_ticks", &ControllerState::gain_ticks, 0.0, "1"},
    {"gain_x3", &ControllerState::gain_x3, 0.0, "N"},
    {"gain_drift", &ControllerState::gain_drift, 0.0, "N/s"},
    {"gain_flow", &ControllerState::gain_flow, 0.0, "N/s"},
    {"gain_primed", &ControllerState::gain_primed, 0.0, "1"},
};
static_assert(std::size(kStateFields) == ControllerState::kSize);
// The shaper's queue: the accelerations to come and the ticks until each applies.
constexpr double ControllerState::*kShaperA[] = {
    &ControllerState::shaper_a0, &ControllerState::shaper_a1, &ControllerState::shaper_a2,
    &ControllerState::shaper_a3, &ControllerState::shaper_a4, &ControllerState::shaper_a5,
    &ControllerState::shaper_a6, &ControllerState::shaper_a7, &ControllerState::shaper_a8,
    &ControllerState::shaper_a9, &ControllerState::shaper_a10, &ControllerState::shaper_a11,
    &ControllerState::shaper_a12, &ControllerState::shaper_a13, &ControllerState::shaper_a14,
    &ControllerState::shaper_a15,
};
constexpr double ControllerState::*kShaperDue[] = {
    &ControllerState::shaper_due0, &ControllerState::shaper_due1, &ControllerState::shaper_due2,
    &ControllerState::shaper_due3, &ControllerState::shaper_due4, &ControllerState::shaper_due5,
    &ControllerState::shaper_due6, &ControllerState::shaper_due7, &ControllerState::shaper_due8,
    &ControllerState::shaper_due9, &ControllerState::shaper_due10, &ControllerState::shaper_due11,
    &ControllerState::shaper_due12, &ControllerState::shaper_due13, &ControllerState::shaper_due14,
    &ControllerState::shaper_due15,
};
static_assert(std::size(kShaperA) == ControllerState::kShaperSlots);
static_assert(std::size(kShaperDue) == ControllerState::kShaperSlots);

// C1 fade-in 0 -> 1 over [0, 1] (smoothstep) and its derivative.
double Smooth(double s) { return s <= 0 ? 0 : s >= 1 ? 1 : s * s * (3 - 2 * s); }
double SmoothRate(double s) { return s <= 0 || s >= 1 ? 0 : 6 * s * (1 - s); }

// Forecast over the planner's horizon: one harmonic at the heave's mean frequency through the
// present w, w' (the frequency from the running mean squares: omega^2 = E[w'^2] / E[w^2]).
constexpr double kHeadroom = 1.1;  // on the recent peaks, for a sea that grows
constexpr double kMinOmega = 2 * std::numbers::pi / 30, kMaxOmega = 2 * std::numbers::pi / 2;

double Sign(double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; }
double Root(double v) { return std::sqrt(std::max(v, 0.0)); }

}  // namespace

std::span<const ParamSpec> ControllerParams::Specs() { return kControllerSpecs; }

std::span<const ControllerState::Field> ControllerState::Fields() { return kStateFields; }

void ControllerState::Save(double* out) const { SaveFields(Fields(), *this, out); }
ControllerState ControllerState::Load(const double* in) { return LoadFields(Fields(), in); }
ControllerState ControllerState::Initial() { return InitialFields(Fields()); }

PlannerParams ControllerParams::PlannerConfig() const {
  PlannerParams q = planner;
  q.position_min = position_min;
  q.position_max = position_max;
  q.velocity_min = velocity_min;
  q.velocity_max = velocity_max;
  q.acceleration_max = acceleration_max;
  q.approach_slope = k_oa;
  return q;
}

ControllerParams ControllerParams::From(const ParamSet& s) {
  ControllerParams p;
  const std::string& kind = s.Text("kind");
  p.kind = kind == "vs"             ? ControllerKind::kVs
           : kind == "vs_published" ? ControllerKind::kVsPublished
           : kind == "backstepping" ? ControllerKind::kBackstepping
                                    : ControllerKind::kOff;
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
  p.yield_band = s.Real("yield_band");
  p.valve_gain.adapt = s.Text("valve_gain_adapt") == "on";
  p.valve_gain.time = s.Real("valve_gain_time");
  p.valve_gain.block = s.Real("valve_gain_block");
  p.valve_gain.min = s.Real("valve_gain_min");
  p.valve_gain.max = s.Real("valve_gain_max");
  p.valve_gain.prior = s.Real("valve_gain_prior");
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
  p.observer = s.Text("observer") != "off";
  p.observer_published = s.Text("observer") == "published" ||
                         (s.Text("observer") == "on" && p.kind == ControllerKind::kVsPublished);
  p.observer_gain = s.Real("observer_gain");
  p.observer_exponent = s.Real("observer_exponent");
  p.observer_eps = s.Real("observer_eps");
  p.engage_time = s.Real("engage_time");
  p.planner.step = s.Real("plan_step");
  p.planner.steps = static_cast<int>(s.Integer("plan_steps"));
  p.planner.forecast_time = s.Real("plan_forecast_time");
  p.planner.effort = s.Real("plan_effort");
  p.planner.smoothness = s.Real("plan_smoothness");
  p.planner.payload_acceleration = s.Real("plan_payload_acceleration");
  p.planner.margin = s.Real("plan_margin");
  p.planner.acceleration_share = s.Real("plan_acceleration_share");
  p.frequency_time = s.Real("frequency_time");
  p.plan_blend_time = s.Real("plan_blend_time");
  p.shaper = s.Text("shaper") == "on";
  p.rope_period = s.Real("rope_period");
  p.rope_damping_ratio = s.Real("rope_damping_ratio");
  auto order = [&](const char* lo, const char* hi, const char* unit) {
    // A dimensionless value is written bare ("= 1.2", not "= 1.2 1"), as the range errors do.
    const std::string u = std::string(unit) == "1" ? "" : std::string(" ") + unit;
    if (!(s.Real(lo) < s.Real(hi))) {
      FailConfig(s.prefix() + lo + " = " + FormatNumber(s.Real(lo)) + u + ": must be below " + hi +
                 " = " + FormatNumber(s.Real(hi)) + u);
    }
  };
  order("position_min", "position_max", "m");
  order("valve_gain_min", "valve_gain_max", "1");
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
  if (!(p_.mass > 0) || !(p_.rod_mass > 0)) {
    FailConfig("controller nominal_mass = " + FormatNumber(p_.mass) + " kg, nominal_rod_mass = " +
               FormatNumber(p_.rod_mass) + " kg: both must be positive once derived");
  }
  if (p_.position_min < x_min || p_.position_max > x_max) {
    FailConfig("controller position bounds [" + FormatNumber(p_.position_min) + ", " +
               FormatNumber(p_.position_max) + "] m must lie within the mechanical stroke [" +
               FormatNumber(x_min) + ", " + FormatNumber(x_max) + "] m");
  }
  const double pi = std::numbers::pi;
  a_cap_ = pi / 4 * p_.bore_diameter * p_.bore_diameter;
  a_rod_ = pi / 4 * (p_.bore_diameter * p_.bore_diameter - p_.rod_diameter * p_.rod_diameter);
  k_valve_ = p_.valve_rated_flow / std::sqrt(p_.valve_rated_pressure_drop / 2);
  {
    // f4 of the valve fully open at mid-stroke, half the supply across each land.
    const double half = 0.5 * (x_max - x_min);
    const double hc = p_.bulk_modulus / (p_.dead_volume_cap + a_cap_ * half);
    const double hr = p_.bulk_modulus / (p_.dead_volume_rod + a_rod_ * half);
    const double root = std::sqrt(0.5 * std::max(p_.supply_pressure - p_.tank_pressure, 0.0));
    gain_estimator_ = ValveGainEstimator(p_.valve_gain, p_.control_period,
                                         k_valve_ * (a_cap_ * hc + a_rod_ * hr) * root);
  }
  const double ticks = p_.planner.step / p_.control_period;
  if (p_.plans() && (std::abs(ticks - std::round(ticks)) > 1e-6 * ticks || std::round(ticks) < 1)) {
    FailConfig("controller plan_step = " + FormatNumber(p_.planner.step) +
               " s: must be a multiple of control_period = " + FormatNumber(p_.control_period) +
               " s");
  }
  plan_period_ = std::max(1L, std::lround(ticks));
  if (p_.plans() && p_.shaper && p_.rope_period > 0) {
    // Zero-vibration shaper: two impulses half a damped period apart, weighted 1 : K with
    // K = exp(-zeta pi / sqrt(1 - zeta^2)); the second cancels the ringing the first starts.
    const double z = p_.rope_damping_ratio, root = std::sqrt(1 - z * z);
    const double delay = 0.5 * p_.rope_period / root;
    const double k = std::exp(-z * pi / root);
    shaper_now_ = 1 / (1 + k);
    shaper_late_ = k / (1 + k);
    shaper_delay_ = std::max(1L, std::lround(delay / p_.control_period));
    // The plan changes its acceleration once a step: the delay may span kShaperSlots of them.
    if (shaper_delay_ >= ControllerState::kShaperSlots * plan_period_) {
      FailConfig("controller rope_period = " + FormatNumber(p_.rope_period) + " s: half of "
                 "it (" + FormatNumber(delay) + " s) must be under " +
                 std::to_string(ControllerState::kShaperSlots) + " plan steps (plan_step = " +
                 FormatNumber(p_.planner.step) + " s); raise plan_step or set shaper = off");
    }
  }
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
    if (slope) *slope = k;  // d/dx of k (x - xb)
    return k * (x - xb);
  }
  const double r = std::sqrt(2 * a * (x - x_p));
  if (slope) *slope = a / r;
  return r;
}

void VsController::AdvanceShaper(ControllerState* n, double a_new) const {

  if (!std::isnan(a_new)) {  // queue it: it applies shaper_delay_ ticks from now
    for (int i = 0; i < ControllerState::kShaperSlots; ++i) {
      if (n->*kShaperDue[i] > 0) continue;
      n->*kShaperA[i] = a_new;
      n->*kShaperDue[i] = static_cast<double>(shaper_delay_ + 1);
      break;
    }
  }
  // Each queued acceleration counts down and takes over when it is due (in the order queued).
  for (int i = 0; i < ControllerState::kShaperSlots; ++i) {
    if (n->*kShaperDue[i] <= 0) continue;
    if (n->*kShaperDue[i] == 1) n->shaper_a = n->*kShaperA[i];
    n->*kShaperDue[i] -= 1;
  }
}

void VsController::StartPlan(const ControlInput& in, ControllerState* next) const {
  next->plan_x = in.x;
  next->plan_v = in.v;
  next->plan_a = 0;
  next->plan_target = 0;
  next->plan_blend = 0;
  next->plan_ticks = plan_period_;
  next->shaper_x = in.x - in.v * shaper_delay_ * p_.control_period;  // the plan's start, d earlier
  next->shaper_v = in.v;
  next->shaper_a = 0;
  for (double ControllerState::*due : kShaperDue) next->*due = 0;
}

void VsController::ForecastTarget(const ControlInput& in, const Reference& r, double g,
                                  double lead, const ControllerState& next, double* target,
                                  double* target_accel) const {
  const int k = p_.planner.steps;
  const double step = p_.planner.step;
  const bool fresh = static_cast<int>(in.forecast.size()) >= k;
  // The forecast: the predictor's, or one harmonic at the heave's mean frequency through the
  // present w, w' (omega^2 = E[w'^2] / E[w^2] from the running mean squares).
  const double omega = std::clamp(
      next.heave_m2 > 1e-12 ? std::sqrt(next.rate_m2 / next.heave_m2) : 2 * std::numbers::pi / 8,
      kMinOmega, kMaxOmega);
  const double frac = lead / step;
  for (int i = 0; i < k; ++i) {
    const double tau = (i + 1) * step + lead;
    if (fresh) {
      const int j = std::min(i, k - 2);
      target[i] = in.forecast[i] + (in.forecast[j + 1] - in.forecast[j]) * frac;
    } else {
      target[i] = in.heave * std::cos(omega * tau) + in.heave_rate / omega * std::sin(omega * tau);
    }
    target[i] *= -0.5 * g;
  }
  // r'' over each step, by second differences of the forecast (the measured one now).
  for (int i = 0; i < k; ++i) {
    const double prev = i == 0 ? r.x : target[i - 1];
    const double next_r = i + 1 < k ? target[i + 1] : target[i];
    target_accel[i] = i == 0 ? r.a : (next_r - 2 * target[i] + prev) / (step * step);
  }
}

bool VsController::Calm(const ControlInput& in, double g, const ControllerState& next) const {
  // A sea whose reference, with kHeadroom on the largest w, w', w'' showed over about
  // frequency_time (decaying peak holds), stays inside the bounds.
  // A measured heave never is: the direct reference would hand the MRU's noisy w'' (and
  // SMOPA's lock-on) to the rod unbounded, past the acceleration bound (1.9x in mru.yaml), where
  // the plan on the same forecast keeps within it (0.88x) for a 0.5 mm larger residual.
  if (in.heave_measured) return false;
  const double keep = 1 - p_.planner.margin;
  const double px = kHeadroom * 0.5 * g * next.heave_peak;
  const double pv = kHeadroom * 0.5 * g * next.rate_peak;
  const double pa = kHeadroom * 0.5 * g * next.accel_peak;
  return next.engaged >= 0.25 * p_.frequency_time &&
         px <= keep * std::min(-p_.position_min, p_.position_max) &&
         pv <= keep * std::min(-p_.velocity_min, p_.velocity_max) &&
         pa <= p_.planner.acceleration_share * p_.acceleration_max;
}

void VsController::HandOver(double x, double v, ControllerState* next) const {
  // The shaped plan (now X + late C, C the copy D behind) starts at (x, v): X = x + late v D,
  // C = x - now v D; the copy's queued accelerations were the old plan's.
  const double d = shaper_delay_ * p_.control_period;
  next->plan_x = x + shaper_late_ * v * d;
  next->plan_v = v;
  next->shaper_x = x - shaper_now_ * v * d;
  next->shaper_v = v;
  next->shaper_a = 0;
  for (double ControllerState::*due : kShaperDue) next->*due = 0;
  next->plan_blend = 0;
  next->plan_blend_rate = 0;
}

double VsController::Replan(const ControllerState& s, const ControlInput& in, const Reference& r,
                            double g, double lead, ControllerState* next,
                            ReferencePlanner* planner, bool* failed) const {
  const double tc = p_.control_period;
  constexpr int kMax = 100;  // plan_steps' upper limit
  double target[kMax], target_accel[kMax];
  ForecastTarget(in, r, g, lead, *next, target, target_accel);
  const size_t k = static_cast<size_t>(p_.planner.steps);
  // The reference of this tick as blended so far (b, b' of the blend before this tick's move).
  const double b = next->plan_blend, b_dot = next->plan_blend_rate;
  if (s.plan_ticks >= 0) {  // the step is over: where the reference is now starts the next
    const double elapsed = next->plan_ticks * tc;  // D, or a little more waiting for a forecast
    next->plan_x += next->plan_v * elapsed + 0.5 * next->plan_a * elapsed * elapsed;
    next->plan_v += next->plan_a * elapsed;
    if (b >= 1) {  // the reference is the direct one: the plan starts there
      // (where the plan aims lead ahead of the reference: at the direct one there). Only at a
      // full blend: in a partial one, moving the plan would step the blended reference by
      // (1 - b) dx at each plan step, a jerk the rod follows (0.19 m/s^2 over 100 ms in a slow
      // sea); the plan runs on there, and the direct reference only blends in.
      const double dx = r.x + (r.v + 0.5 * r.a * lead) * lead - next->plan_x;
      const double dv = r.v + r.a * lead - next->plan_v;
      next->plan_x += dx;
      next->plan_v += dv;
      next->shaper_x += dx - dv * shaper_delay_ * tc;  // its copy: the same jump, d later
      next->shaper_v += dv;
    }
  }
  PlanResult plan =
      planner->Plan(next->plan_x, next->plan_v, next->plan_a, {target, k}, {target_accel, k});
  const bool calm = Calm(in, g, *next);
  if (b > 0 && !plan.free) {
    // The sea needs the bounds now: the plan takes over at once from where the blended
    // reference is (x and x' continuous, x'' the plan's own, within the bound).
    const double x = shaper_now_ * next->plan_x + shaper_late_ * next->shaper_x;
    const double v = shaper_now_ * next->plan_v + shaper_late_ * next->shaper_v;
    HandOver(x + b * (r.x - x), v + b * (r.v - v) + b_dot * (r.x - x), next);
    plan = planner->Plan(next->plan_x, next->plan_v, next->plan_a, {target, k}, {target_accel, k});
  }
  next->plan_a = plan.a;
  next->plan_target = plan.free && calm ? 1 : 0;
  next->plan_ticks = 0;
  *failed = !plan.ok;
  return plan.a;
}

VsController::Reference VsController::MakeReference(const ControllerState& s,
                                                   const ControlInput& in, double g, double g_dot,
                                                   ControllerState* next,
                                                   ReferencePlanner* planner,
                                                   bool* failed) const {
  // The direct reference x_d = -g w / 2 and its derivatives (g'' neglected: g is C1 and slow).
  Reference r;
  r.x = -0.5 * g * in.heave;
  r.v = -0.5 * (g * in.heave_rate + g_dot * in.heave);
  r.a = -0.5 * (g * in.heave_accel + 2 * g_dot * in.heave_rate);
  if (!p_.plans() || !planner) return r;
  // The planned reference (planner.h), held as x_p, x_p' at the plan step's start and x_p''.
  const double tc = p_.control_period;
  if (s.plan_ticks < 0) {  // first plan: from where the rod is
    StartPlan(in, next);
  } else if (shaper_delay_ > 0) {  // the delayed copy, on over the last tick
    next->shaper_x += next->shaper_v * tc + 0.5 * next->shaper_a * tc * tc;
    next->shaper_v += next->shaper_a * tc;
  }
  // The shaped plan follows the raw one by the shaper's mean delay: the raw plan aims that far
  // ahead (the predictor's forecast interpolated between its steps).
  const double lead = shaper_late_ * shaper_delay_ * tc;
  const bool fresh = static_cast<int>(in.forecast.size()) >= p_.planner.steps;
  double a_new = NAN;
  if (next->plan_ticks >= plan_period_ && (fresh || !in.forecast_expected)) {
    a_new = Replan(s, in, r, g, lead, next, planner, failed);
  }
  // Where neither the plan nor the sea needs the bounds, the reference blends into the direct
  // one: there the rod tracks the measured heave itself, with no forecast error; the VS law's
  // bound controllers stay the safety net. The blend b moves with |b'| <= 1 / plan_blend_time
  // and |b''| <= 5 / plan_blend_time^2, so that blending adds at most b'' |x_d - x_p| +
  // 2 |b'| |x_d' - x_p'| to the reference's acceleration (and b' is continuous: x' is); where
  // the plan is needed it takes over at once (Replan).
  const double b_rate = p_.plan_blend_time > 0 ? 1 / p_.plan_blend_time : 1 / tc;
  const double b_accel = 5 * b_rate * b_rate;
  const double rate0 = next->plan_blend_rate;
  {
    const double e = next->plan_target - next->plan_blend;
    const double want = std::copysign(std::min(b_rate, std::sqrt(2 * b_accel * std::abs(e))), e);
    double rate = std::clamp(want, next->plan_blend_rate - b_accel * tc,
                             next->plan_blend_rate + b_accel * tc);
    double blend = next->plan_blend + rate * tc;
    if (blend <= 0 || blend >= 1 || std::abs(e) <= b_accel * tc * tc) {
      blend = std::clamp(std::abs(e) <= b_accel * tc * tc ? next->plan_target : blend, 0.0, 1.0);
      if (blend == 0 || blend == 1) rate = 0;
    }
    next->plan_blend = blend;
    next->plan_blend_rate = rate;
  }
  const double b = next->plan_blend, b_dot = next->plan_blend_rate;
  const double b_ddot = (next->plan_blend_rate - rate0) / tc;
  const double tau = next->plan_ticks * tc;
  double px = next->plan_x + next->plan_v * tau + 0.5 * next->plan_a * tau * tau;
  double pv = next->plan_v + next->plan_a * tau, pa = next->plan_a;
  if (shaper_delay_ > 0) {  // the shaped plan: the ZV blend of the plan and its delayed copy
    AdvanceShaper(next, a_new);
    px = shaper_now_ * px + shaper_late_ * next->shaper_x;
    pv = shaper_now_ * pv + shaper_late_ * next->shaper_v;
    pa = shaper_now_ * pa + shaper_late_ * next->shaper_a;
  }
  r = {px + b * (r.x - px), pv + b * (r.v - pv) + b_dot * (r.x - px),
       pa + b * (r.a - pa) + 2 * b_dot * (r.v - pv) + b_ddot * (r.x - px)};
  next->plan_ticks += 1;
  return r;
}

namespace {
double LogCosh(double z) {  // log(cosh z), without overflow
  const double a = std::abs(z);
  return a + std::log1p(std::exp(-2 * a)) - std::log(2.0);
}
}  // namespace

double VsController::ObserveFriction(const ControllerState& s, const ControlInput& in, double x3,
                                     double f2, ControllerState* next) const {
  // Friction observer, eq. (12)-(13), explicit over the tick. It watches the rod's free body
  // (the measured tension is one of its forces), so its mass is the rod's.
  if (!p_.observer) return 0.0;
  const double k = p_.observer_gain, mu = p_.observer_exponent, mo = p_.rod_mass;
  const bool stick_aware = !p_.observer_published;  // the forms: controller.h
  const double th = std::tanh(in.v / p_.observer_eps);
  const double av = stick_aware ? p_.observer_eps * LogCosh(in.v / p_.observer_eps)
                                : std::abs(in.v);
  const double a_hat = s.z_f - k * std::pow(av, mu);
  const double w_f = (x3 + f2) / mo;
  const double rate = av > 0 ? k * mu * std::pow(av, mu - 1) * (w_f - a_hat * th) *
                                   (stick_aware ? th : Sign(in.v))
                             : 0.0;
  next->z_f = s.z_f + p_.control_period * rate;
  // The direction: phi2 as last commanded (the measured velocity before the law has run).
  const bool commanded = stick_aware && s.primed > 0;
  return mo * a_hat * (commanded ? std::tanh(s.phi2 / p_.observer_eps) : th);
}

void VsController::WatchSea(const ControllerState& s, const ControlInput& in,
                            ControllerState* next) const {
  // Running mean squares of the heave estimate (its mean frequency, for the forecast) and
  // decaying peak holds (the calm test).
  const double tc = p_.control_period, blend = tc / (p_.frequency_time + tc);
  if (!in.heave_valid) return;
  next->heave_m2 = s.heave_m2 + (in.heave * in.heave - s.heave_m2) * blend;
  next->rate_m2 = s.rate_m2 + (in.heave_rate * in.heave_rate - s.rate_m2) * blend;
  const double decay = 1 - blend;
  next->heave_peak = std::max(std::abs(in.heave), s.heave_peak * decay);
  next->rate_peak = std::max(std::abs(in.heave_rate), s.rate_peak * decay);
  next->accel_peak = std::max(std::abs(in.heave_accel), s.accel_peak * decay);
}

VsController::Velocity VsController::BoundedVelocity(const ControllerState& s,
                                                     const ControlInput& in,
                                                     const Reference& ref) const {
  // Virtual control of x2: tracking, eq. (32), then the VS law's switch to the bound
  // controllers, eq. (41), on the approach surfaces of eq. (22)-(27).
  const double tc = p_.control_period;
  const double e1 = in.x - ref.x;
  Velocity w{ref.v - p_.k1 * e1, ref.a - p_.k1 * (in.v - ref.v), e1, kTracking};
  if (p_.kind != ControllerKind::kVs && p_.kind != ControllerKind::kVsPublished) return w;
  double up_slope, lo_slope;
  const double up = UpperApproach(in.x, &up_slope), lo = LowerApproach(in.x, &lo_slope);
  const double hi = std::min(p_.velocity_max, up), low = std::max(p_.velocity_min, -lo);
  if (w.phi2 > hi) {
    w.mode = up < p_.velocity_max ? kPositionUpper : kVelocityUpper;
  } else if (w.phi2 < low) {
    w.mode = -lo > p_.velocity_min ? kPositionLower : kVelocityLower;
  }
  switch (w.mode) {
    case kPositionUpper: w.phi2 = up; w.phi2_dot = up_slope * in.v; break;
    case kVelocityUpper: w.phi2 = p_.velocity_max; w.phi2_dot = 0; break;
    case kPositionLower: w.phi2 = -lo; w.phi2_dot = -lo_slope * in.v; break;
    case kVelocityLower: w.phi2 = p_.velocity_min; w.phi2_dot = 0; break;
    default: break;
  }
  if (w.mode != kTracking) w.e1_term = 0.0;  // the bound, not x_d, is the target now
  // The acceleration bound |x2'| <= a_max: phi2 may not move faster than a_max between ticks
  // (a switch of law would otherwise ask for a velocity step).
  w.phi2_dot = std::clamp(w.phi2_dot, -p_.acceleration_max, p_.acceleration_max);
  if (s.primed > 0) {
    // Near a velocity bound the ramp eases in (first order, time constant
    // velocity_approach_time): the velocity loop lags an a_max ramp, and a ramp that stops
    // dead at the bound would carry the piston past it.
    double rise = p_.acceleration_max * tc, fall = rise;
    if (p_.velocity_approach_time > 0) {
      const double ease = tc / (p_.velocity_approach_time + tc);
      rise = std::min(rise, std::max(0.0, p_.velocity_max - s.phi2) * ease);
      fall = std::min(fall, std::max(0.0, s.phi2 - p_.velocity_min) * ease);
    }
    const double limited = std::clamp(w.phi2, s.phi2 - fall, s.phi2 + rise);
    if (limited != w.phi2) {
      w.phi2_dot = (limited - s.phi2) / tc;
      w.phi2 = limited;
    }
  }
  return w;
}

VsController::Chambers VsController::ChambersAt(const ControlInput& in) const {
  Chambers c;
  const double vc = p_.dead_volume_cap + a_cap_ * (in.x - x_min_);
  const double vr = p_.dead_volume_rod + a_rod_ * (x_max_ - in.x);
  c.hc = p_.bulk_modulus / std::max(vc, 1e-9);
  c.hr = p_.bulk_modulus / std::max(vr, 1e-9);
  const double f3 = (a_cap_ * a_cap_ * c.hc + a_rod_ * a_rod_ * c.hr) * in.v;
  const double f5 =
      (a_cap_ * c.hc + a_rod_ * c.hr) * p_.internal_leakage * (in.p_cap - in.p_rod);
  c.drift = f3 + f5;
  // The supply transducer where there is one: a pump running off its nominal pressure changes
  // the flow through the lands, eq. (3).
  c.ps = std::isfinite(in.p_supply) && in.p_supply > p_.tank_pressure ? in.p_supply
                                                                      : p_.supply_pressure;
  return c;
}

double VsController::FlowGain(const ControlInput& in, const Chambers& c, double sign) const {
  const double pt = p_.tank_pressure;
  return sign >= 0
      ? k_valve_ * (a_cap_ * c.hc * Root(c.ps - in.p_cap) + a_rod_ * c.hr * Root(in.p_rod - pt))
      : k_valve_ * (a_cap_ * c.hc * Root(in.p_cap - pt) + a_rod_ * c.hr * Root(c.ps - in.p_rod));
}

double VsController::EstimateValveGain(const ControllerState& s, const ControlInput& in,
                                       const Chambers& c, double x3, bool active,
                                       ControllerState* next) const {
  const ValveGainState last{s.valve_gain, s.gain_s_yphi, s.gain_s_phiphi, s.gain_y, s.gain_phi,
                            s.gain_ticks, s.gain_x3, s.gain_drift, s.gain_flow, s.gain_primed};
  // The spool where it is measured (LVDT), else the command through the nominal valve's lag.
  const double spool = std::isfinite(in.spool) ? in.spool : next->u_lag;
  ValveGainState n;
  const double gain =
      gain_estimator_.Step(last, x3, c.drift, FlowGain(in, c, spool) * spool, active, &n);
  next->valve_gain = n.gain;
  next->gain_s_yphi = n.s_yphi;
  next->gain_s_phiphi = n.s_phiphi;
  next->gain_y = n.y;
  next->gain_phi = n.phi;
  next->gain_ticks = n.ticks;
  next->gain_x3 = n.x3;
  next->gain_drift = n.drift;
  next->gain_flow = n.flow;
  next->gain_primed = n.primed;
  return gain;
}

double VsController::ValveCommand(const ControlInput& in, const Chambers& c, double x3,
                                  double phi3, double phi3_rate, double alpha2, double load,
                                  double gain, bool lost_supply) const {
  // Valve, eq. (39) (and (42)-(45) on a bound: the same law on that mode's phi2): the chamber
  // stiffnesses at the measured position; f4 scaled by the valve-gain estimate.
  const double alpha3 = x3 - phi3;
  const double numerator = c.drift + phi3_rate - alpha2 / p_.mass - p_.k2 * alpha3;
  const double ps = c.ps, pt = p_.tank_pressure;
  const double f4 = gain * FlowGain(in, c, numerator);
  const double f4_floor = 1e-3 * gain * k_valve_ * (a_cap_ * c.hc + a_rod_ * c.hr) * std::sqrt(ps);
  double u = numerator / std::max(f4, f4_floor);
  if (p_.yield_band > 0 && !lost_supply) {
    // An overload (the load beyond what the supply holds): eq. (39) would ask for force the
    // supply cannot give, its floored f4 banging the valve between open (the cap drains into
    // the supply) and shut (the rod locks on its trapped oil, loading the rope more than the
    // uncompensated rod). Across the band the valve opens the cap to the supply instead, fully
    // at supply pressure: the rod yields smoothly, as a passive compensator does.
    const double load_pressure = (load + a_rod_ * pt) / a_cap_;
    const double cap = std::clamp(1.0 - (ps - in.p_cap) / p_.yield_band, 0.0, 1.0);
    const double loaded = std::clamp(1.0 - (ps - load_pressure) / p_.yield_band, 0.0, 1.0);
    const double yield = std::min(cap, loaded);
    if (yield > 0) u = std::max(u, yield);
  }
  return std::clamp(u, -1.0, 1.0);
}

double VsController::BalanceTension(const ControllerState& s, const ControlInput& in,
                                    double x3, bool with_friction) const {
  // m_rod (x'' + w'') = x3 - F_f - 2T - m_rod g; x'' from the measured velocity's last step.
  const double accel = s.primed_tension > 0 ? (in.v - s.v_last) / p_.control_period : 0.0;
  const double friction = with_friction ? s.friction_last : 0.0;
  return 0.5 * (x3 - friction - p_.rod_mass * (kGravity + in.heave_accel + accel));
}

int VsController::MonitorFaults(const ControllerState& s, const ControlInput& in, double x3,
                                ControllerState* next) const {
  const FaultDetectionParams& f = p_.faults;
  const double tc = p_.control_period;
  // The command the spool should follow: the last one through the nominal valve's lag.
  next->u_lag = f.spool_lag > 0 ? s.u_lag + (s.u_last - s.u_lag) * tc / (f.spool_lag + tc)
                                : s.u_last;
  // Watched while the law commands the valve (off, the valve and the rod are someone else's).
  const bool commands = p_.kind != ControllerKind::kOff && in.enabled;
  int fault = static_cast<int>(s.fault);
  if (!f.enabled) return kNoFault;
  if (LatchingFault(fault) || !commands) return LatchingFault(fault) ? fault : kNoFault;
  auto persists = [&](bool bad, double timer, double* next_timer) {
    *next_timer = bad ? timer + tc : 0.0;
    return bad && *next_timer >= f.confirm_time - 1e-9;
  };
  const bool supply_low =
      std::isfinite(in.p_supply) && in.p_supply < f.supply_fraction * p_.supply_pressure;
  if (persists(supply_low, s.supply_timer, &next->supply_timer)) return kSupplyLost;
  const bool spool_off =
      std::isfinite(in.spool) && std::abs(next->u_lag - in.spool) > f.spool_error;
  if (persists(spool_off, s.spool_timer, &next->spool_timer)) return kValveStuck;
  // The valve's gain estimate where it rests on data (its blocks outweigh its prior).
  if (p_.valve_gain.adapt && gain_estimator_.Excited(s.gain_s_phiphi, 1.0) &&
      (s.valve_gain < f.valve_gain_min || s.valve_gain > f.valve_gain_max)) {
    return kValveGainOff;
  }
  // The last resort of the default law: the rod well past its bound (the law cannot hold this
  // plant) locks before it reaches the end stop.
  if (p_.kind == ControllerKind::kVs && f.control_margin > 0 &&
      (in.x > p_.position_max + f.control_margin * std::abs(p_.position_max) ||
       in.x < p_.position_min - f.control_margin * std::abs(p_.position_min))) {
    return kControlLost;
  }
  // The force balance misses an end stop's force: not checked within 5 mm of the stroke's ends.
  if (in.tension_measured && in.x > x_min_ + 0.005 && in.x < x_max_ - 0.005) {
    const double static_tension = 0.25 * (p_.mass - p_.rod_mass) * kGravity;
    // Without the observer's estimate: it lumps what the rigid nominal model leaves out, the
    // payload's bounce and swing with the seal friction (in Hs 5 at full scale it swings by
    // +-330 kN against 25 kN of friction), and would make its own residual. Seal friction is a
    // few percent of the load, far inside the threshold.
    const double residual = std::abs(in.tension - BalanceTension(s, in, x3, false));
    // A gross mismatch (a lost signal reads 0) trips at once, before the law acts on it.
    // (On the first tick the rod is taken at rest: its acceleration is not known yet.) A
    // smaller one that persists trips too, but only past what the nominal annulus can miss:
    // that error grows with the rod-side pressure (a 0.08 m rod against a nominal 0.063 m gives
    // 16 kN in 39 kN at 17 MPa in the annulus).
    const double annulus_error = kAnnulusTolerance * 0.5 * a_rod_ * std::abs(in.p_rod);
    const bool off = residual > f.tension_error * static_tension + annulus_error;
    const bool gross = residual > kGrossTension * f.tension_error * static_tension;
    if (persists(off, s.tension_timer, &next->tension_timer) || gross) return kTensionSensorLost;
  }
  if (!in.heave_raw_new) return fault;
  // The MRU: a sample that is NaN (dropout) or, while the sea moves, repeats exactly for
  // freeze_time (frozen) is a fault; healthy samples for recovery_time clear it.
  const bool lost = !std::isfinite(in.heave_raw);
  const bool same = !lost && in.heave_raw == s.mru_last;
  next->mru_same = same ? s.mru_same + in.heave_raw_period : 0.0;
  if (!lost) next->mru_last = in.heave_raw;
  const bool frozen = next->mru_same >= f.freeze_time - 1e-9 && s.heave_peak > 0.01;
  next->mru_gap = lost ? s.mru_gap + in.heave_raw_period : 0.0;
  if (lost || frozen) {
    next->mru_healthy = 0;
    return lost ? kMruLost : kMruFrozen;
  }
  // Healthy time counts from the first sample after a gap (that sample's period is the gap).
  next->mru_healthy = same || s.mru_gap > 0 ? 0.0 : s.mru_healthy + in.heave_raw_period;
  if (fault != kNoFault && next->mru_healthy >= f.recovery_time - 1e-9) fault = kNoFault;
  return fault;
}

VsController::Reference VsController::StopReference(const ControllerState& s, int fault,
                                                    bool entering, ControllerState* next,
                                                    ControlOutput* out) const {
  // Decelerate at kStopFraction of the bound (tracking adds its overshoot), harder only as the
  // position bound ahead needs, never beyond the bound.
  const double tc = p_.control_period, a_bound = p_.acceleration_max;
  const double v0 = next->stop_v;
  const double room = v0 > 0 ? p_.position_max - next->stop_x : next->stop_x - p_.position_min;
  const double needed = room > 0 ? v0 * v0 / (2 * room) : a_bound;
  const double a_stop = std::clamp(needed, kStopFraction * a_bound, a_bound);
  const double t_stop = std::abs(v0) / a_stop;
  const double a = v0 > 0 ? -a_stop : a_stop;
  if (!entering) next->stop_time = s.stop_time + tc;
  const double tau = std::min(next->stop_time, t_stop);
  Reference r{next->stop_x + v0 * tau + 0.5 * a * tau * tau, v0 + a * tau,
              next->stop_time < t_stop ? a : 0.0};
  // The blocking valves: at once for a stuck valve (it cannot stop the rod), at rest after a
  // lost supply (nothing left to move the rod with).
  if (next->lock_elapsed >= 0) {
    next->lock_elapsed = s.lock_elapsed >= 0 ? s.lock_elapsed + tc : 0.0;
  } else if (fault == kValveStuck || fault == kControlLost || fault == kValveGainOff ||
             (fault == kSupplyLost && next->stop_time >= t_stop)) {
    next->lock_elapsed = 0.0;
  }
  // The valves close over fault_lock_time, sooner where the rod (still moving: a stuck valve)
  // would pass the position bound, but not so soon that it decelerates beyond the bound; with
  // control lost, as fast as the room to the end stop needs (the bound is behind it).
  const double speed = std::abs(v0);
  const double stop_room = v0 > 0 ? x_max_ - next->stop_x : next->stop_x - x_min_;
  const double lock =
      speed <= 0              ? p_.faults.lock_time
      : fault == kControlLost || fault == kValveGainOff
          ? std::min(2 * std::max(stop_room, 0.0) / speed, p_.faults.lock_time)
                              : std::clamp(2 * std::max(room, 0.0) / speed, speed / a_bound,
                                           p_.faults.lock_time);
  out->block = next->lock_elapsed < 0 ? 1.0
               : lock > 0            ? std::max(0.0, 1.0 - next->lock_elapsed / lock)
                                     : 0.0;
  out->mode = next->lock_elapsed >= 0 ? kLocking : next->stop_time < t_stop ? kStopping : kHolding;
  return r;
}

ControlOutput VsController::Update(const ControllerState& s, const ControlInput& measured,
                                   ControllerState* next, ReferencePlanner* planner) const {
  *next = s;
  ControlOutput out;
  const double m = p_.mass, tc = p_.control_period;
  const double x3 = a_cap_ * measured.p_cap - a_rod_ * measured.p_rod;
  const int fault = MonitorFaults(s, measured, x3, next);
  next->fault = fault;
  next->v_last = measured.v;
  out.fault = fault;
  // What a fault leaves trustworthy: a lost tension signal is replaced by the force balance's;
  // a lost or frozen MRU gives no heave (the safe state does not use it) nor deck acceleration.
  ControlInput in = measured;
  if (fault == kTensionSensorLost) in.tension = BalanceTension(s, measured, x3, true);
  // A dropout from healthy compensation, with the predictor locked, is ridden through on its
  // coast for up to fault_mru_ride_through (then, or if it started otherwise, the safe state).
  const bool riding = fault == kMruLost && in.heave_can_coast &&
                      next->mru_gap <= p_.faults.mru_ride_through + 1e-9 &&
                      (static_cast<int>(s.fault) == kNoFault || s.mru_riding > 0);
  next->mru_riding = riding ? 1.0 : 0.0;
  const bool mru_fault = (fault == kMruFrozen || fault == kMruLost) && !riding;
  if (mru_fault) in.heave = in.heave_rate = in.heave_accel = 0.0;
  // Measured tension, optionally low-passed (state), and the rod's own weight and deck accel.
  double tension = in.tension;
  if (p_.tension_filter_time > 0) {
    tension = s.primed_tension > 0
                  ? s.tension + (in.tension - s.tension) * tc / (p_.tension_filter_time + tc)
                  : in.tension;
  }
  next->tension = tension;
  next->primed_tension = 1;
  const double rod_weight = p_.rod_mass * (kGravity + in.heave_accel);  // with the deck's accel
  const double f2 = -2.0 * tension - rod_weight;
  // The observer balances the rod's free body on the tension as measured: on the filtered one
  // it would take the rope's dynamic tension for friction and flip it with the rod's velocity.
  const double f2_raw = -2.0 * in.tension - rod_weight;
  const double friction = ObserveFriction(s, in, x3, f2_raw, next);
  next->friction_last = friction;
  out.friction_est = friction;
  if (!mru_fault) WatchSea(s, in, next);
  if (p_.kind == ControllerKind::kOff || !in.enabled) {
    out.mode = kOffMode;
    next->mode = kOffMode;
    next->primed = 0;
    next->engaged = 0;      // switched on again, it fades in again
    next->plan_ticks = -1;  // and plans from where the rod is then
    next->u_last = 0;
    next->gain_primed = 0;  // the valve was not the law's: the estimate's open block is dropped
    next->gain_y = next->gain_phi = next->gain_ticks = 0;
    return out;
  }

  Reference ref;
  if (fault != kNoFault && !riding) {
    // The safe state (faults.h): from where the fault found the rod (or the ride-through left
    // it), to rest and held.
    const bool entering = s.fault != fault || s.mru_riding > 0;
    if (entering) {
      next->stop_x = in.x;
      next->stop_v = in.v;
      next->stop_time = 0;
      if (!LatchingFault(fault)) next->lock_elapsed = -1;
    }
    ref = StopReference(s, fault, entering, next, &out);
    next->engaged = 0;      // after an MRU fault compensation fades in again
    next->plan_ticks = -1;  // and plans from where the rod is then
  } else {
    // Start-up: hold mid-stroke (x_d = 0) until the heave estimate is valid, then fade in.
    next->engaged = in.heave_valid ? s.engaged + tc : 0.0;
    const double fade = p_.engage_time > 0 ? next->engaged / p_.engage_time : 1.0;
    const double g = Smooth(fade);
    const double g_dot = p_.engage_time > 0 ? SmoothRate(fade) / p_.engage_time : 0.0;
    out.engagement = g;
    ref = MakeReference(s, in, g, g_dot, next, planner, &out.plan_failed);
  }
  out.x_ref = ref.x;
  const Velocity w = BoundedVelocity(s, in, ref);
  next->phi2 = w.phi2;
  if (fault == kNoFault || riding) out.mode = w.mode;
  out.phi2 = w.phi2;

  // Force level, eq. (36).
  const double alpha2 = in.v - w.phi2;
  const double nu = -p_.rho * std::tanh(alpha2 / p_.rho_boundary);
  const double phi3 = friction - f2 - m * w.e1_term + m * (w.phi2_dot + nu);
  double phi3_rate = 0.0;
  if (s.primed > 0 && s.mode == w.mode) {
    const double raw = (phi3 - s.phi3) / tc;
    phi3_rate = s.phi3_rate + (raw - s.phi3_rate) * tc / (p_.derivative_time + tc);
  }
  next->phi3 = phi3;
  next->phi3_rate = phi3_rate;
  next->mode = w.mode;
  next->primed = 1;
  const bool adapting = fault == kNoFault && out.block >= 1;
  const Chambers chambers = ChambersAt(in);  // in differs from measured in tension and heave only
  const double gain = EstimateValveGain(s, in, chambers, x3, adapting, next);
  out.valve_gain = gain;
  out.u = ValveCommand(in, chambers, x3, phi3, phi3_rate, alpha2, -f2, gain,
                       fault == kSupplyLost);
  // Centred: the blocking valves hold the rod; a valve far from the law's tuning is no longer
  // commanded (the trapped oil brakes the rod at once).
  if (fault == kValveStuck || fault == kValveGainOff) out.u = 0.0;
  next->u_last = out.u;
  return out;
}

}  // namespace ahc
