// Hardware faults: what the plant injects (at a start time), and how the controller detects them
// from its measured signals and what safe state it goes to.
//
// Injected (the plant's truth; scenario keys fault.kind, fault.time, fault.duration, fault.size):
//   pump_trip       the supply pump stops: the supply pressure at the valve falls from p_s to the
//                   tank's as the accumulator discharges,
//                   p(t) = p_t + (p_s - p_t) exp(-(t - t_f) / tau),
//                   and a check valve in the pressure line keeps the chambers from draining
//                   into it;
//   stuck_valve     the servo valve's spool freezes where it is at t_f;
//   mru_freeze      the MRU repeats its last output (looks valid) for fault.duration;
//   mru_dropout     the MRU gives no output (NaN, its status bit) for fault.duration;
//   mru_spike       one MRU sample offset by fault.size;
//   tension_sensor  the rope-tension signal is lost from t_f on: it reads 0 N.
//
// Detected (the controller's own measured signals and nominal parameters only):
//   supply lost     measured supply pressure below fault_supply_fraction x the nominal p_s, for
//                   fault_confirm_time;
//   valve stuck     the measured spool (LVDT) more than fault_spool_error away from the command
//                   seen through the nominal valve lag fault_spool_lag, for fault_confirm_time;
//   MRU frozen      fault_freeze_time of bit-identical MRU samples while the sea moves (the
//                   controller's peak heave above 10 mm): a live MRU never repeats exactly;
//   MRU lost        a NaN sample (at once); with SMOPA locked, compensation first rides through
//                   the gap on its coast (its modes on open loop) for fault_mru_ride_through;
//   MRU spike       a sample whose step from the last accepted one exceeds what
//                   fault_mru_max_rate allows over a sample period: rejected (held), not a fault
//                   state: compensation goes on;
//   tension sensor  the measured tension more than fault_tension_error x its nominal static value
//                   away from the tension the rod's force balance gives from the pressures
//                   ((A_cap p_cap - A_rod p_rod - F_f_hat - m_rod (g + w'' + x'')) / 2, x'' from
//                   the measured velocity), for fault_confirm_time; 2.5 times that at once (a
//                   lost signal reads 0: tripped before the law acts on it); the persistent
//                   one with a margin of 0.75 of the annulus' nominal force (a rod diameter's
//                   error multiplies in the annulus: a plant whose rod is larger than the
//                   nominal one is no lost sensor);
//   valve gain off  the valve-gain estimate (valve_gain.h), once it rests on more data than on
//                   its prior, outside [fault_valve_gain_min, fault_valve_gain_max]: a valve
//                   (or a supply behind it) the law was not tuned for;
//   control lost    (kind vs) the rod past a position bound by fault_control_margin of it: the
//                   law no longer holds the plant (a mismatch beyond its reach): the last resort
//                   before the end stop.
// Safe states (ctrl_mode 4 stopping, 5 holding, 6 locking/locked):
//   (a stop decelerates at 0.7 of the acceleration bound, harder up to the bound where the
//   position bound ahead needs it)
//   supply lost     decelerate within the acceleration bound to rest, then close the blocking
//                   (load-holding) valves over fault_lock_time: the rod is held on trapped oil;
//   valve stuck     close the blocking valves at once (the valve cannot stop the rod), over
//                   fault_lock_time, or sooner where the rod would pass its position bound, but
//                   not so soon that it decelerates beyond the acceleration bound: the rod is
//                   locked where it stops;
//   MRU frozen/lost decelerate within the acceleration bound to rest and hold there (the valve
//                   still works); once the MRU has been healthy for fault_recovery_time,
//                   compensation fades in again as at start-up. A dropout that SMOPA, locked,
//                   can coast through is ridden through first: the law goes on tracking the
//                   coasted heave (a sea's modes hold their phase for seconds) within all its
//                   bounds; it stops only if the gap outlasts fault_mru_ride_through (samples
//                   back in time: it never stops, and the fault clears after recovery_time);
//   tension sensor the force balance's tension replaces the lost signal; decelerate to rest and
//                   hold;
//   valve gain off  as valve stuck: a valve that far from the law's tuning may not stop the rod;
//   control lost    close the blocking valves at once, over fault_lock_time or as fast as the
//                   room to the end stop needs (past the acceleration bound: a hit is worse).
// Hardware faults (supply, valve, tension sensor) latch until mj_resetData; MRU faults recover.
#ifndef AHC_CORE_CONTROL_FAULTS_H_
#define AHC_CORE_CONTROL_FAULTS_H_

#include <cmath>
#include <span>
#include <string>

#include "core/base/params.h"

namespace ahc {

// Codes reported as the `fault` quantity.
enum FaultCode { kNoFault = 0, kSupplyLost = 1, kValveStuck = 2, kMruFrozen = 3, kMruLost = 4,
                 kTensionSensorLost = 5, kControlLost = 6, kValveGainOff = 7 };
std::string FaultName(double code);  // "none", "supply lost", ...
inline bool LatchingFault(int code) {
  return code == kSupplyLost || code == kValveStuck || code == kTensionSensorLost ||
         code == kControlLost || code == kValveGainOff;
}

// The plant's own faults (ahc.cylinder attributes).
struct PlantFaultParams {
  enum Kind { kNone, kPumpTrip, kStuckValve };
  Kind kind = kNone;
  double time = 0;                   // t_f [s]
  double supply_time_constant = 2;   // tau: the accumulator's discharge [s]
  static std::span<const ParamSpec> Specs();
  static PlantFaultParams From(const ParamSet& set);
  // The supply pressure at the valve at time t, nominal ps (and tank pt) before a pump trip.
  double SupplyPressure(double t, double ps, double pt) const;
  bool PumpTripped(double t) const { return kind == kPumpTrip && t >= time; }
  bool SpoolStuck(double t) const { return kind == kStuckValve && t >= time; }
};

// Faults of the measured signals the controller reads (ahc.controller attributes; the MRU's are
// MruParams' mru_fault).
struct SensorFaultParams {
  bool tension_lost = false;
  double tension_time = 0;  // [s]
  static std::span<const ParamSpec> Specs();
  static SensorFaultParams From(const ParamSet& set);
  double Tension(double t, double measured) const {
    return tension_lost && t >= tension_time ? 0.0 : measured;
  }
};

// The controller's detection thresholds and safe-state timing (its own, nominal).
struct FaultDetectionParams {
  bool enabled = true;
  double supply_fraction = 0.8;  // [1] of the nominal supply pressure
  double valve_gain_min = 0.6, valve_gain_max = 1.6;  // [1] the valve-gain estimate's range
  double spool_error = 0.03;     // [1] of the spool stroke
  double spool_lag = 0.0045;     // [s] the nominal valve's lag (2 zeta / omega at 50 Hz, 0.7)
  double confirm_time = 0.05;    // [s]
  double freeze_time = 0.5;      // [s]
  double mru_max_rate = 5.0;     // [m/s]
  double tension_error = 0.3;    // [1] of the nominal static tension
  double lock_time = 1.0;        // [s]
  double recovery_time = 5.0;    // [s]
  double mru_ride_through = 3.0;  // [s]
  double control_margin = 0.1;   // [1] of the position bound; 0: off
  static std::span<const ParamSpec> Specs();  // names prefixed "fault_"
  static FaultDetectionParams From(const ParamSet& set);
  // An MRU sample stepping from the last accepted one (`since` seconds ago; infinite: none yet)
  // faster than mru_max_rate: a spike, rejected before the predictor sees it.
  bool MruSpike(double sample, double last_accepted, double since) const {
    return enabled && std::abs(sample - last_accepted) > mru_max_rate * since;
  }
};

}  // namespace ahc

#endif  // AHC_CORE_CONTROL_FAULTS_H_
