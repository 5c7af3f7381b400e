// The storage winch: pays rope out (or hauls it in) at a set speed from a start time, with an
// acceleration limit, and stops at a set paid-out length: speed tracking, then braking at the
// constant deceleration (at most the limit) that arrives at the stop at rest, the speed going
// continuously to 0 (the closed-form trapezoid of ProfileLength, step by step).
#ifndef AHC_CORE_ROPE_WINCH_H_
#define AHC_CORE_ROPE_WINCH_H_

#include <span>

#include "core/base/params.h"
#include "core/base/state_fields.h"

namespace ahc {

struct WinchParams {
  double speed = 0;         // [m/s], + pays out
  double start = 0;         // [s]
  double stop_length = 0;   // paid-out length to stop at [m]
  double acceleration = 0;  // limit [m/s^2]
  static std::span<const ParamSpec> Specs();
  static WinchParams From(const ParamSet& set);
};

struct WinchState {
  double paid_out = 0;  // unstretched paid-out length [m]
  double rate = 0;      // [m/s]
  double acceleration = 0;  // the line's over the last step, (rate - previous rate) / dt [m/s^2]
  static std::span<const StateField<WinchState>> Fields();
  static constexpr int kSize = 3;
  void Save(double* out) const { SaveFields(Fields(), *this, out); }
  static WinchState Load(const double* in) { return LoadFields(Fields(), in); }
};

class Winch {
 public:
  // initial_length: the paid-out length at reset. Throws ConfigError where the stop lies behind
  // the direction of travel, or a speed has no stop.
  Winch(const WinchParams& p, double initial_length);
  WinchState Initial() const { return {initial_, 0.0, 0.0}; }
  // The state at t + dt from the state at t.
  WinchState Step(const WinchState& s, double t, double dt) const;
  // The commanded profile in closed form (trapezoid to the stop), for checks.
  double ProfileLength(double t) const;
  const WinchParams& params() const { return p_; }

 private:
  WinchParams p_;
  double initial_;
};

}  // namespace ahc

#endif  // AHC_CORE_ROPE_WINCH_H_
