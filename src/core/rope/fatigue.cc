#include "core/rope/fatigue.h"

#include <algorithm>
#include <cmath>

namespace ahc {

RainflowCounter::RainflowCounter(std::vector<double> slopes, bool keep_cycles)
    : slopes_(std::move(slopes)), sums_(slopes_.size(), 0.0), keep_(keep_cycles) {}

void RainflowCounter::Count(double range, double n) {
  for (size_t i = 0; i < slopes_.size(); ++i) sums_[i] += n * std::pow(range, slopes_[i]);
  if (keep_) cycles_.emplace_back(range, n);
}

// E1049-85 5.4.4: X the most recent range, Y the one before it.
void RainflowCounter::Reversal(double x) {
  points_.push_back(x);
  while (points_.size() >= 3) {
    const size_t k = points_.size();
    const double range_x = std::abs(points_[k - 1] - points_[k - 2]);
    const double range_y = std::abs(points_[k - 2] - points_[k - 3]);
    if (range_x < range_y) break;
    if (k == 3) {
      // Y contains the starting point: a half cycle; the start moves to Y's second point.
      Count(range_y, 0.5);
      points_.erase(points_.begin());
    } else {
      // A full cycle: Y's two points go.
      Count(range_y, 1.0);
      points_.erase(points_.end() - 3, points_.end() - 1);
    }
  }
}

void RainflowCounter::Add(double x) {
  if (finished_) return;
  if (!started_) {
    started_ = true;
    last_ = x;
    Reversal(x);
    return;
  }
  if (x == last_) return;
  const double d = x - last_;
  if (dir_ != 0 && d * dir_ < 0) Reversal(last_);
  dir_ = d > 0 ? 1.0 : -1.0;
  last_ = x;
}

void RainflowCounter::Finish() {
  if (finished_ || !started_) return;
  finished_ = true;
  if (dir_ != 0) Reversal(last_);
  for (size_t i = 0; i + 1 < points_.size(); ++i) Count(std::abs(points_[i + 1] - points_[i]), 0.5);
  points_.clear();
}

double RainflowCounter::Equivalent(int slope, double n_eq) const {
  if (!(n_eq > 0)) return 0.0;
  return std::pow(sums_[slope] / n_eq, 1.0 / slopes_[slope]);
}

void SnapCounter::Add(double tension, double static_tension) {
  const bool slack = tension < fraction_ * static_tension;
  switch (phase_) {
    case Phase::kTaut:
      if (slack) {
        ++slack_events_;
        phase_ = Phase::kSlack;
      }
      break;
    case Phase::kSlack:
      if (!slack) {
        phase_ = Phase::kRecovering;
        peak_ = tension;
        above_static_ = tension >= static_tension;
      }
      break;
    case Phase::kRecovering:
      if (slack) {
        peaks_.push_back(peak_);
        ++slack_events_;
        phase_ = Phase::kSlack;
        break;
      }
      peak_ = std::max(peak_, tension);
      if (tension >= static_tension) above_static_ = true;
      if (above_static_ && tension < static_tension) {
        peaks_.push_back(peak_);
        phase_ = Phase::kTaut;
      }
      break;
  }
}

void SnapCounter::Finish() {
  if (phase_ == Phase::kRecovering) peaks_.push_back(peak_);
  phase_ = Phase::kTaut;
}

}  // namespace ahc
