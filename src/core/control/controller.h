// The state-constrained variable-structure (VS) controller of Yu et al. (2019), section IV, with
// the modified decoupled friction observer of section II-C, eq. (11)-(13).
//
// Sign convention. Our rod position x points up (the paper's x_pt points down). A pulley that
// rises by x shortens the payload's rope by 2x, so the payload stays still in the world when
// x = -w/2 (w: crane-tip heave): the reference is x_d = -w/2 (the paper's "1/2 w").
//
// Model used by the controller (nominal parameters only; x3 is the hydraulic force):
//   x1' = x2,   m x2' = x3 - F_f + f2,   f2 = -2T - m_rod (g + w'')  (T: measured rope tension)
//   m = m_eq, the inertia reflected to the piston (rod + 4 x payload: the payload moves 2x);
//   the rod's own weight uses m_rod.
//   x3' = f4 u - f3 - f5                                              eq. (1)-(3) in force units
//   f3 = (A_cap^2 h_cap + A_rod^2 h_rod) v,  f5 = (A_cap h_cap + A_rod h_rod) C_int (p_cap - p_rod),
//   f4 = k (A_cap h_cap g_cap + A_rod h_rod g_rod),  h = beta / V,  g = the orifice square roots
//   of eq. (3) for the sign of u (the valve is taken as fast: u is the spool opening).
// Backstepping, eq. (31)-(40):
//   e1 = x1 - x_d,  phi2 = x_d' - k1 e1,  alpha2 = x2 - phi2,
//   phi3 = F_f_hat - f2 - m e1 + m (phi2' + nu),  nu = -rho tanh(alpha2 / boundary)     (36)
//   alpha3 = x3 - phi3,  u = (f3 + f5 + phi3' - alpha2 / m - k2 alpha3) / (theta f4)      (39)
//   theta: the online estimate of the valve's flow gain against the nominal (valve_gain.h; 1
//   with valve_gain_adapt off, as published); the supply pressure in f4 the measured one.
//   phi3' is a filtered difference over control ticks (dynamic surface: the analytic one needs
//   jerks of the heave and of the measured tension).
// Boundary controllers, eq. (41)-(45): the same law with phi2 replaced by the bound it rides:
//   position bounds: the sub-time-optimal surface of eq. (22)-(27), mirrored for the upper bound,
//     v_allow(x) = k_OA (x_ub - x)                 for x_A <= x      (linear approach, eq. 23)
//                = sqrt(2 a_max (x_P - x))          for x < x_A       (max deceleration, eq. 22)
//     x_A = x_ub - a_max / k_OA^2, x_P = x_ub - a_max / (2 k_OA^2)   (tangency, eq. 24)
//   velocity bounds: phi2 = v_ub or v_lb.
// VS law (Fig. 4, Fig. 7): when phi2 of tracking leaves [max(v_lb, -v_allow_lb(x)),
// min(v_ub, v_allow_ub(x))], the controller of the bound it crosses takes over; otherwise it
// tracks. phi2' is limited to the acceleration bound.
// Reference (kind vs, the default): x_d is not -w/2 but a planned reference (planner.h): every
// plan step a receding-horizon QP fits the heave forecast into the bounds (the VS law's bound
// controllers stay as the safety net); where neither the plan nor the recent sea needs the
// bounds and the heave is the true one, x_d blends into the direct -w/2 (b' and b'' bounded:
// x_d' continuous); where the plan is needed again it takes over at once from the blended x_d,
// x_d'. kind vs_published is the paper's law on x_d = -w/2.
// Start-up: until the heave estimate is valid (ControlInput::heave_valid) the reference is 0
// (mid-stroke); then the heave fades in over engage_time (g = smoothstep, x_d = -g w / 2).
// Friction observer, eq. (11)-(13), per unit of the rod's mass m_rod (its free body carries the
// measured tension, so that is the mass that the forces accelerate). As published:
//   w_F = (x3 + f2) / m_rod,  a_hat = z_f - k |v|^mu,
//   z_f' = k mu |v|^(mu-1) (w_F - a_hat tanh(v/eps)) sign(v),  F_f_hat = m_rod a_hat tanh(v / eps).
// The default form (kinds vs and backstepping) changes two things where the rod sticks, and
// nothing while it slides (|v| >> eps):
// - |v| is smoothed to s = eps log cosh(v / eps) and sign(v) becomes tanh(v / eps), ds/dv: z_f'
//   is the gradient of the same error and fades as the rod sticks, where as published it
//   integrates the static force without bound and lets it go as a spike at the slip;
// - F_f_hat takes its direction from phi2, the velocity the rod is asked for, not the one it
//   has: stuck, the rod is pushed the way it is to go, not held back by a sign that dithers
//   about 0 (friction compensation on the desired velocity).
#ifndef AHC_CORE_CONTROL_CONTROLLER_H_
#define AHC_CORE_CONTROL_CONTROLLER_H_

#include <cmath>
#include <span>
#include <string>

#include "core/base/params.h"
#include "core/base/state_fields.h"
#include "core/control/faults.h"
#include "core/control/planner.h"
#include "core/control/valve_gain.h"

namespace ahc {

// vs: the VS law tracking the planned reference (planner.h), the default; vs_published: the
// paper's law as published, tracking x_d = -w/2; backstepping: tracking only, no bounds.
enum class ControllerKind { kVs, kVsPublished, kBackstepping, kOff };

// Modes reported as ctrl_mode: 0 tracking, +-1 position bound, +-2 velocity bound, 3 off; after
// a fault (faults.h) 4 stopping, 5 holding, 6 locking (the blocking valves closing or shut).
enum ControllerMode { kTracking = 0, kPositionUpper = 1, kPositionLower = -1,
                      kVelocityUpper = 2, kVelocityLower = -2, kOffMode = 3,
                      kStopping = 4, kHolding = 5, kLocking = 6 };
// The mode in words, for overlays and reports ("tracking", "upper position bound", ..., "off");
// "mode N" for a value that is none of them.
std::string ControllerModeName(double mode);

struct ControllerParams {
  ControllerKind kind = ControllerKind::kVs;
  double control_period = 0;  // [s]
  // The controller's own nominal model of the plant.
  double mass = 0;            // m_eq: inertia reflected to the piston [kg]
  double rod_mass = 0;        // rod + pulley [kg]
  double tension_filter_time = 0;  // [s]
  double bulk_modulus = 0, bore_diameter = 0, rod_diameter = 0;
  double dead_volume_cap = 0, dead_volume_rod = 0;
  double supply_pressure = 0, tank_pressure = 0, internal_leakage = 0;
  double valve_rated_flow = 0, valve_rated_pressure_drop = 0;
  double yield_band = 1.0e6;  // [Pa] below supply: the overload yield (ValveCommand)
  // The online estimate of the valve's flow gain against the nominal one (valve_gain.h).
  ValveGainParams valve_gain;
  // Gains.
  double k1 = 0, k2 = 0, rho = 0, rho_boundary = 0, derivative_time = 0, k_oa = 0;
  // Bounds (the mechanical stroke lies beyond the position bounds).
  double position_min = 0, position_max = 0, velocity_min = 0, velocity_max = 0;
  double acceleration_max = 0;
  double velocity_approach_time = 0.1;  // [s]
  // Friction observer.
  bool observer = true;
  bool observer_published = false;  // eq. (12)-(13) as published, not the stick-aware form
  double observer_gain = 0, observer_exponent = 0, observer_eps = 0;
  // Start-up: compensation fades in over engage_time once the heave estimate is valid.
  double engage_time = 5;  // [s]
  // Reference planner (kind vs) and its forecast.
  PlannerParams planner;
  double frequency_time = 60;  // [s] averaging time of the heave's mean frequency
  double plan_blend_time = 5;  // [s]
  // The payload's axial mode on its rope, and the zero-vibration input shaper on the planned
  // reference that does not ring it.
  double rope_period = 0;         // undamped period [s]; 0: none known (no shaper)
  double rope_damping_ratio = 0;  // [1]
  bool shaper = true;
  // Fault detection and the safe state (faults.h).
  FaultDetectionParams faults;

  bool plans() const { return kind == ControllerKind::kVs; }
  PlannerParams PlannerConfig() const;  // the planner with this controller's bounds
  static std::span<const ParamSpec> Specs();
  static ControllerParams From(const ParamSet& set);  // cross checks (min < max, ...)
};

// What the controller measures at a tick (plus the stroke geometry it knows: x_min, x_max).
struct ControlInput {
  double x = 0, v = 0;             // rod position [m], velocity [m/s]
  double p_cap = 0, p_rod = 0;     // [Pa]
  double tension = 0;              // rope tension [N]
  double heave = 0, heave_rate = 0, heave_accel = 0;  // crane-tip w, w', w'' [m, m/s, m/s^2]
  bool heave_valid = true;         // the heave estimate can be trusted (MRU filled, SMOPA usable)
  bool heave_measured = false;     // it comes from an MRU (noisy w'', delayed), not the truth
  // The heave predictor's forecast w at t + k plan_step, k = 1..plan_steps, when it has a fresh
  // one this tick (empty otherwise); forecast_expected: the source gives one at each sample, so
  // a plan step waits for it (the planner otherwise forecasts one harmonic itself).
  std::span<const double> forecast;
  bool forecast_expected = false;
  bool enabled = true;             // compensation switch
  // Measured for fault detection (faults.h); NaN where not measured.
  double p_supply = NAN;           // supply-line pressure transducer [Pa]
  double spool = NAN;              // the valve's spool position (LVDT) [1]
  bool tension_measured = false;   // `tension` comes from a sensor that can fail
  // A new MRU sample this tick (accepted: not a rejected spike), NaN when the MRU gave none
  // (dropout), and the time since the previous one [s].
  bool heave_raw_new = false;
  double heave_raw = NAN;
  double heave_raw_period = 0;
  // Through a gap in the samples the heave estimate is the predictor's coast, and the predictor
  // is locked (identified): the law may ride a dropout through on it (faults.h).
  bool heave_can_coast = false;
};

// Discrete state, changed only at control ticks. Its layout in a flat array (a host's
// plugin_state) is declared once, in Fields(): name, and the value reset gives.
struct ControllerState {
  double z_f = 0;        // observer internal state [m/s^2]
  double phi3 = 0;       // last phi3 [N]
  double phi3_rate = 0;  // filtered phi3' [N/s]
  double mode = kOffMode;
  double primed = 0;     // 1 once phi3 has a previous value
  double tension = 0;    // filtered tension [N]
  double primed_tension = 0;
  double phi2 = 0;       // last phi2 [m/s] (rate-limited by the acceleration bound)
  double engaged = 0;    // time compensation has been fading in [s]
  double plan_x = 0, plan_v = 0, plan_a = 0;  // planned reference at the plan step's start
  double plan_ticks = 0;  // control ticks since that start (-1: no plan yet)
  double heave_m2 = 0, rate_m2 = 0;  // running mean squares of w and w' (mean frequency)
  double heave_peak = 0, rate_peak = 0, accel_peak = 0;  // decaying peak holds of |w|, |w'|, |w''|
  double plan_target = 0;  // 1: neither the plan nor the sea needs the bounds
  double plan_blend = 0;   // 0: the planned reference .. 1: the direct one
  double plan_blend_rate = 0;  // its rate [1/s] (C1: the blended reference's x' is continuous)
  // Input shaper: the planned reference run on with its accelerations delayed by half the rope
  // mode's period (x, v now, the acceleration in effect), and the accelerations still to come
  // with the ticks until each applies (0: empty slot).
  double shaper_x = 0, shaper_v = 0, shaper_a = 0;
  double shaper_a0 = 0, shaper_a1 = 0, shaper_a2 = 0, shaper_a3 = 0, shaper_a4 = 0, shaper_a5 = 0;
  double shaper_a6 = 0, shaper_a7 = 0, shaper_a8 = 0, shaper_a9 = 0, shaper_a10 = 0;
  double shaper_a11 = 0, shaper_a12 = 0, shaper_a13 = 0, shaper_a14 = 0, shaper_a15 = 0;
  double shaper_due0 = 0, shaper_due1 = 0, shaper_due2 = 0, shaper_due3 = 0, shaper_due4 = 0;
  double shaper_due5 = 0, shaper_due6 = 0, shaper_due7 = 0, shaper_due8 = 0, shaper_due9 = 0;
  double shaper_due10 = 0, shaper_due11 = 0, shaper_due12 = 0, shaper_due13 = 0, shaper_due14 = 0;
  double shaper_due15 = 0;
  // Fault monitor (faults.h) and the safe state's stop: the fault code, persistence timers, the
  // command through the valve's lag, the MRU's last sample and how long it repeated, the time
  // the MRU has been healthy since a fault, the time since its last sample (a dropout's gap) and
  // 1 while a dropout is ridden through, the stop's start (x, v), the time since, the
  // blocking valves' closing time (-1: open), the last friction estimate.
  double fault = 0;
  double supply_timer = 0, spool_timer = 0, tension_timer = 0;
  double u_last = 0, u_lag = 0;
  double mru_last = 0, mru_same = 0, mru_healthy = 0;
  double mru_gap = 0, mru_riding = 0;
  double stop_x = 0, stop_v = 0, stop_time = 0, lock_elapsed = -1;
  double friction_last = 0;
  double v_last = 0;  // the rod velocity of the last tick [m/s]
  // The valve-gain estimate (valve_gain.h, ValveGainState's fields).
  double valve_gain = 1;
  double gain_s_yphi = 0, gain_s_phiphi = 0, gain_y = 0, gain_phi = 0, gain_ticks = 0;
  double gain_x3 = 0, gain_drift = 0, gain_flow = 0, gain_primed = 0;

  using Field = StateField<ControllerState>;
  static std::span<const Field> Fields();
  static constexpr int kSize = 24 + 2 * 16 + 17 + 10;
  static constexpr int kShaperSlots = 16;
  void Save(double* out) const;
  static ControllerState Load(const double* in);
  static ControllerState Initial();
};

struct ControlOutput {
  double u = 0;             // valve command [-1, 1]
  int mode = kOffMode;
  double friction_est = 0;  // F_f_hat [N]
  double x_ref = 0;         // x_d [m]
  double phi2 = 0;          // velocity the law asks for [m/s]
  double engagement = 0;    // fade-in factor g in [0, 1]
  bool plan_failed = false; // the planner found no feasible plan this tick (it braked)
  int fault = kNoFault;     // the detected fault (faults.h)
  double block = 1;         // blocking valves' opening command: 1 open, 0 shut
  double valve_gain = 1;    // the valve's flow gain estimate against the nominal [1]
};

class VsController {
 public:
  // x_min, x_max: the stroke (for the chamber volumes). Throws ConfigError on inconsistent
  // bounds (position bounds outside the stroke, ...).
  VsController(const ControllerParams& params, double x_min, double x_max);

  // One control tick: allocation-free. Writes the next state. planner: scratch owned by the
  // caller (kind vs needs one; its result depends only on its inputs).
  ControlOutput Update(const ControllerState& state, const ControlInput& in,
                       ControllerState* next, ReferencePlanner* planner = nullptr) const;

  // The allowed velocity toward the upper (lower) position bound at x, eq. (22)-(26) [m/s].
  double UpperApproach(double x, double* slope = nullptr) const;
  double LowerApproach(double x, double* slope = nullptr) const;

  const ControllerParams& params() const { return p_; }

 private:
  struct Reference {
    double x = 0, v = 0, a = 0;
  };
  // The reference x_d, x_d', x_d'' of this tick (plans at plan steps); updates next.
  Reference MakeReference(const ControllerState& s, const ControlInput& in, double g, double g_dot,
                          ControllerState* next, ReferencePlanner* planner, bool* failed) const;
  // The law's pieces, at the paper's seams: the friction observer (eq. (12)-(13); updates z_f,
  // returns F_f_hat), the sea's running statistics, the virtual control of x2 (tracking and the
  // bound controllers with the switching law) and the valve command (eq. (39)).
  struct Velocity {
    double phi2 = 0, phi2_dot = 0;  // [m/s], [m/s^2]
    double e1_term = 0;             // the position error the force level feeds back [m]
    int mode = kTracking;
  };
  double ObserveFriction(const ControllerState& s, const ControlInput& in, double x3, double f2,
                         ControllerState* next) const;
  // The fault monitor (faults.h): updates its timers in next, returns the fault in effect.
  int MonitorFaults(const ControllerState& s, const ControlInput& in, double x3,
                    ControllerState* next) const;
  // The rope tension the rod's force balance gives from the pressures [N].
  double BalanceTension(const ControllerState& s, const ControlInput& in, double x3,
                        bool with_friction) const;
  // The safe state's reference: to rest at the acceleration bound from the fault's (x, v), then
  // held; sets the mode and the blocking valves' command in out. entering: its first tick.
  Reference StopReference(const ControllerState& s, int fault, bool entering,
                          ControllerState* next, ControlOutput* out) const;
  void WatchSea(const ControllerState& s, const ControlInput& in, ControllerState* next) const;
  Velocity BoundedVelocity(const ControllerState& s, const ControlInput& in,
                           const Reference& ref) const;
  // The nominal chamber stiffnesses h = beta / V at the measured position [Pa/m^3], f3 + f5
  // [N/s], and f4 for a spool opening of that sign [N/s] (eq. (1)-(3) in force units); the
  // supply pressure the measured one where there is one.
  struct Chambers {
    double hc = 0, hr = 0, drift = 0, ps = 0;
  };
  Chambers ChambersAt(const ControlInput& in) const;
  double FlowGain(const ControlInput& in, const Chambers& c, double sign) const;
  // load: 2T + m_rod (g + deck acceleration), the force the rope and the rod put on the piston;
  // gain: the valve-gain estimate; lost_supply: no overload yield (the supply is no longer
  // what holds the load).
  double ValveCommand(const ControlInput& in, const Chambers& c, double x3, double phi3,
                      double phi3_rate, double alpha2, double load, double gain,
                      bool lost_supply) const;
  // One tick of the valve-gain estimate; active: the law commands the valve, no fault.
  double EstimateValveGain(const ControllerState& s, const ControlInput& in, const Chambers& c,
                           double x3, bool active, ControllerState* next) const;
  // The plan's pieces: its first state (from the rod), the forecast target r_k and r_k'' aimed
  // lead ahead, whether the recent sea is calm, and a new plan at a step's end (returns its
  // acceleration).
  void StartPlan(const ControlInput& in, ControllerState* next) const;
  void ForecastTarget(const ControlInput& in, const Reference& r, double g, double lead,
                      const ControllerState& next, double* target, double* target_accel) const;
  bool Calm(const ControlInput& in, double g, const ControllerState& next) const;
  // The plan (and the shaper's copy) restarted so that the shaped reference is at x, v now; the
  // blend into the direct reference ends.
  void HandOver(double x, double v, ControllerState* next) const;
  double Replan(const ControllerState& s, const ControlInput& in, const Reference& r, double g,
                double lead, ControllerState* next, ReferencePlanner* planner,
                bool* failed) const;
  // Runs the shaper's delayed copy of the plan on by one tick; a_new: a new step's acceleration
  // (NAN: none this tick).
  void AdvanceShaper(ControllerState* next, double a_new) const;
  ControllerParams p_;
  double x_min_, x_max_;
  long plan_period_ = 1;  // control ticks per plan step
  // ZV shaper: a_s(t) = shaper_now_ a(t) + shaper_late_ a(t - delay), delay in control ticks
  // (0: off).
  long shaper_delay_ = 0;
  double shaper_now_ = 1, shaper_late_ = 0;
  double a_cap_, a_rod_, k_valve_;
  ValveGainEstimator gain_estimator_;
};

}  // namespace ahc

#endif  // AHC_CORE_CONTROL_CONTROLLER_H_
