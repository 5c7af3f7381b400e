#include "core/rope/winch.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace ahc {
namespace {

constexpr ParamSpec kWinchSpecs[] = {
    Real("speed", "m/s", 0.0, -5.0, 5.0, "line speed, + pays out, - hauls in (0: holds)"),
    Real("start", "s", 0.0, 0.0, 1.0e6, "when the winch starts"),
    Real("stop_length", "m", 0.0, 0.0, 20000.0,
         "paid-out length at which it stops (at rest); needed with a speed"),
    Real("acceleration", "m/s^2", 0.2, 0.001, 10.0, "acceleration limit of the line"),
};

constexpr StateField<WinchState> kWinchFields[] = {
    {"paid_out", &WinchState::paid_out, 0.0, "m"},
    {"rate", &WinchState::rate, 0.0, "m/s"},
    {"acceleration", &WinchState::acceleration, 0.0, "m/s^2"},
};
static_assert(std::size(kWinchFields) == WinchState::kSize);

}  // namespace

std::span<const ParamSpec> WinchParams::Specs() { return kWinchSpecs; }
std::span<const StateField<WinchState>> WinchState::Fields() { return kWinchFields; }

WinchParams WinchParams::From(const ParamSet& s) {
  return {s.Real("speed"), s.Real("start"), s.Real("stop_length"), s.Real("acceleration")};
}

Winch::Winch(const WinchParams& p, double initial_length) : p_(p), initial_(initial_length) {
  if (p.speed == 0) return;
  if (p.stop_length == 0) {
    FailConfig("speed = " + FormatNumber(p.speed) + " m/s: needs a stop_length (the paid-out "
               "length to stop at, now " + FormatNumber(std::round(initial_length * 1e3) / 1e3) +
               " m)");
  }
  if ((p.stop_length - initial_length) * p.speed <= 0) {
    FailConfig("stop_length = " + FormatNumber(p.stop_length) + " m: must lie " +
               (p.speed > 0 ? "beyond" : "short of") + " the paid-out length at the start, " +
               FormatNumber(std::round(initial_length * 1e3) / 1e3) +
               " m, for speed = " + FormatNumber(p.speed) +
               " m/s");
  }
}

WinchState Winch::Step(const WinchState& s, double t, double dt) const {
  if (p_.speed == 0 || t < p_.start) return {s.paid_out, 0.0, 0.0};
  const double dir = p_.speed > 0 ? 1.0 : -1.0, a = p_.acceleration;
  const double left = dir * (p_.stop_length - s.paid_out);  // to go [m]
  const double v = dir * s.rate;                             // toward the stop [m/s]
  const WinchState stopped{p_.stop_length, 0.0, -s.rate / dt};
  if (left <= 0) return stopped;
  // Braking at the constant deceleration b = v^2 / (2 left) that arrives at the stop at rest,
  // from the step after which b would pass the limit: b then stays constant (the trapezoidal
  // update below integrates a linear ramp exactly), so the line stops on the mark with no jump
  // in its speed (a braking curve sqrt(2 a r) tracked step by step ends in one).
  const double ahead = left - v * dt;
  double v_next;
  if (v > 0 && (ahead <= 0 || v * v >= 2 * a * ahead)) {
    v_next = v - v * v / (2 * left) * dt;
    if (v_next <= 0) return stopped;
  } else {
    v_next = std::clamp(std::abs(p_.speed), v - a * dt, v + a * dt);
  }
  WinchState next{s.paid_out + dir * 0.5 * (v + v_next) * dt, dir * v_next, 0.0};
  if (dir * (next.paid_out - p_.stop_length) >= 0) next = stopped;
  next.acceleration = (next.rate - s.rate) / dt;
  return next;
}

double Winch::ProfileLength(double t) const {
  if (p_.speed == 0 || t <= p_.start) return initial_;
  const double v = std::abs(p_.speed), a = p_.acceleration;
  const double dist = std::abs(p_.stop_length - initial_);
  const double dir = p_.speed > 0 ? 1.0 : -1.0;
  // Accelerate to v (or less, for a short run), cruise, brake at a.
  const double v_top = std::min(v, std::sqrt(a * dist));
  const double ta = v_top / a, da = 0.5 * a * ta * ta;
  const double cruise = (dist - 2 * da) / v_top;
  const double tau = t - p_.start;
  double s;
  if (tau < ta) {
    s = 0.5 * a * tau * tau;
  } else if (tau < ta + cruise) {
    s = da + v_top * (tau - ta);
  } else if (tau < 2 * ta + cruise) {
    const double r = 2 * ta + cruise - tau;
    s = dist - 0.5 * a * r * r;
  } else {
    s = dist;
  }
  return initial_ + dir * s;
}

}  // namespace ahc
