#include "core/control/faults.h"

#include <cmath>

namespace ahc {
namespace {

constexpr ParamSpec kPlantFaultSpecs[] = {
    Choice("fault", "none", "none|pump_trip|stuck_valve",
           "injected plant fault: the supply pump trips, or the valve spool sticks"),
    Real("fault_time", "s", 0.0, 0.0, 1.0e6, "when the plant fault starts"),
    Real("pump_trip_time_constant", "s", 2.0, 0.01, 600.0,
         "pump trip: the accumulator's discharge time constant (supply pressure to tank)"),
};

constexpr ParamSpec kSensorFaultSpecs[] = {
    Choice("tension_fault", "none", "none|lost",
           "injected tension-sensor fault: the signal is lost (reads 0 N)"),
    Real("tension_fault_time", "s", 0.0, 0.0, 1.0e6, "when the tension signal is lost"),
};

constexpr ParamSpec kDetectionSpecs[] = {
    Choice("fault_detection", "on", "on|off",
           "detect hardware and MRU faults and go to the safe state (faults.h)"),
    Real("fault_supply_fraction", "1", 0.8, 0.1, 0.99,
         "supply lost below this fraction of the nominal supply pressure (above it the law uses "
         "the measured supply)"),
    Real("fault_valve_gain_min", "1", 0.6, 0.05, 1.0,
         "valve gain off: the valve-gain estimate below this (once it rests on data)"),
    Real("fault_valve_gain_max", "1", 1.6, 1.0, 20.0,
         "valve gain off: the valve-gain estimate above this (once it rests on data)"),
    Real("fault_spool_error", "1", 0.03, 0.005, 1.0,
         "valve stuck: measured spool this far from the lagged command"),
    Real("fault_spool_lag", "s", 0.0045, 0.0, 1.0,
         "the nominal valve's lag from command to spool (first order)"),
    Real("fault_confirm_time", "s", 0.05, 0.0, 10.0,
         "a supply, valve or tension fault is declared after persisting this long"),
    Real("fault_freeze_time", "s", 0.5, 0.05, 60.0,
         "MRU frozen after this long of bit-identical samples while the sea moves"),
    Real("fault_mru_max_rate", "m/s", 5.0, 0.1, 100.0,
         "an MRU sample stepping faster than this from the last accepted one is rejected"),
    Real("fault_tension_error", "1", 0.3, 0.01, 10.0,
         "tension sensor lost: off the force balance's tension by this fraction of the static"),
    Real("fault_lock_time", "s", 1.0, 0.0, 60.0, "the blocking valves close over this time"),
    Real("fault_recovery_time", "s", 5.0, 0.0, 600.0,
         "MRU healthy this long after a fault: compensation fades in again"),
    Real("fault_control_margin", "1", 0.1, 0.0, 10.0,
         "kind vs: the rod past a position bound by this fraction of it is control lost (the "
         "law no longer holds the plant): the blocking valves close before the end stop; 0: "
         "off"),
    Real("fault_mru_ride_through", "s", 3.0, 0.0, 60.0,
         "MRU lost: compensate on the locked predictor's coast for up to this long, then stop "
         "and hold (0: stop at once)"),
};

}  // namespace

std::string FaultName(double code) {
  switch (static_cast<int>(code)) {
    case kNoFault: return "none";
    case kSupplyLost: return "supply lost";
    case kValveStuck: return "valve stuck";
    case kMruFrozen: return "MRU frozen";
    case kMruLost: return "MRU lost";
    case kTensionSensorLost: return "tension sensor lost";
    case kControlLost: return "control lost";
    case kValveGainOff: return "valve gain off";
  }
  return "fault " + FormatNumber(code);
}

std::span<const ParamSpec> PlantFaultParams::Specs() { return kPlantFaultSpecs; }
PlantFaultParams PlantFaultParams::From(const ParamSet& s) {
  PlantFaultParams p;
  const std::string& kind = s.Text("fault");
  p.kind = kind == "pump_trip" ? kPumpTrip : kind == "stuck_valve" ? kStuckValve : kNone;
  p.time = s.Real("fault_time");
  p.supply_time_constant = s.Real("pump_trip_time_constant");
  return p;
}

double PlantFaultParams::SupplyPressure(double t, double ps, double pt) const {
  if (!PumpTripped(t)) return ps;
  return pt + (ps - pt) * std::exp(-(t - time) / supply_time_constant);
}

std::span<const ParamSpec> SensorFaultParams::Specs() { return kSensorFaultSpecs; }
SensorFaultParams SensorFaultParams::From(const ParamSet& s) {
  SensorFaultParams p;
  p.tension_lost = s.Text("tension_fault") == "lost";
  p.tension_time = s.Real("tension_fault_time");
  return p;
}

std::span<const ParamSpec> FaultDetectionParams::Specs() { return kDetectionSpecs; }
FaultDetectionParams FaultDetectionParams::From(const ParamSet& s) {
  FaultDetectionParams p;
  p.enabled = s.Text("fault_detection") == "on";
  p.supply_fraction = s.Real("fault_supply_fraction");
  p.valve_gain_min = s.Real("fault_valve_gain_min");
  p.valve_gain_max = s.Real("fault_valve_gain_max");
  p.spool_error = s.Real("fault_spool_error");
  p.spool_lag = s.Real("fault_spool_lag");
  p.confirm_time = s.Real("fault_confirm_time");
  p.freeze_time = s.Real("fault_freeze_time");
  p.mru_max_rate = s.Real("fault_mru_max_rate");
  p.tension_error = s.Real("fault_tension_error");
  p.lock_time = s.Real("fault_lock_time");
  p.recovery_time = s.Real("fault_recovery_time");
  p.mru_ride_through = s.Real("fault_mru_ride_through");
  p.control_margin = s.Real("fault_control_margin");
  return p;
}

}  // namespace ahc
