#include "core/control/valve_gain.h"

#include <algorithm>
#include <cmath>

namespace ahc {

ValveGainEstimator::ValveGainEstimator(const ValveGainParams& p, double tc, double flow_scale)
    : p_(p), tc_(tc) {
  block_ticks_ = std::max(1L, std::lround(p_.block / tc_));
  const double block = block_ticks_ * tc_;
  forget_ = std::exp(-block / p_.time);
  // The blocks' weight over the forgetting time is 1 / (1 - l) blocks of Phi^2 each.
  const double phi = p_.prior * flow_scale * block;
  prior_ = phi * phi / (1 - forget_);
}

double ValveGainEstimator::Step(const ValveGainState& s, double x3, double drift, double flow,
                                bool active, ValveGainState* next) const {
  *next = s;
  if (!p_.adapt) {
    next->gain = 1;
    return 1;
  }
  if (!active) {  // the open block is dropped; the next tick starts a new one
    next->primed = 0;
    next->y = next->phi = next->ticks = 0;
    return s.gain;
  }
  if (s.primed > 0) {
    next->y = s.y + (x3 - s.x3) + 0.5 * (drift + s.drift) * tc_;
    next->phi = s.phi + 0.5 * (flow + s.flow) * tc_;
    next->ticks = s.ticks + 1;
  }
  next->x3 = x3;
  next->drift = drift;
  next->flow = flow;
  next->primed = 1;
  if (next->ticks >= block_ticks_) {
    next->s_yphi = forget_ * s.s_yphi + next->y * next->phi;
    next->s_phiphi = forget_ * s.s_phiphi + next->phi * next->phi;
    next->y = next->phi = next->ticks = 0;
    next->gain = std::clamp((next->s_yphi + prior_) / (next->s_phiphi + prior_), p_.min, p_.max);
  }
  return next->gain;
}

}  // namespace ahc
