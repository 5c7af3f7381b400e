#include "core/winch.h"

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
  if (p_.speed == 0 || t < p_.start) return {s.paid_out, 0.0};
  const double dir = p_.speed > 0 ? 1.0 : -1.0;
  const double left = std::max(0.0, dir * (p_.stop_length - s.paid_out));
  const double v_cmd = dir * std::min(std::abs(p_.speed), std::sqrt(2 * p_.acceleration * left));
  const double dv = std::clamp(v_cmd - s.rate, -p_.acceleration * dt, p_.acceleration * dt);
  WinchState next{s.paid_out + (s.rate + 0.5 * dv) * dt, s.rate + dv};
  if (dir * (next.paid_out - p_.stop_length) >= 0) next = {p_.stop_length, 0.0};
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
