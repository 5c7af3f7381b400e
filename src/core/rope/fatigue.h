// Tension statistics for fatigue and snap loads, streamed sample by sample in constant memory
// (but for the rainflow residue and the list of snap peaks).
//   Rainflow: ASTM E1049-85, 5.4.4 (the three-point rule on the reversals, half cycles where a
//     range contains the starting point and for the residue). The damage-equivalent range over
//     N_eq cycles for an S-N slope m: S_eq = (sum_i n_i S_i^m / N_eq)^(1/m).
//   Slack and snap (DNV-RP-H103's snap criterion): a slack event begins where the tension falls
//     below 0.1 of the static tension; the snap that ends it is the largest tension from the
//     rope's re-tensioning until it falls back below static (or the next slack).
#ifndef AHC_CORE_ROPE_FATIGUE_H_
#define AHC_CORE_ROPE_FATIGUE_H_

#include <utility>
#include <vector>

namespace ahc {

class RainflowCounter {
 public:
  // slopes: the S-N slopes m whose sums of n S^m are kept; keep_cycles: also list the cycles.
  explicit RainflowCounter(std::vector<double> slopes = {3.0, 5.0}, bool keep_cycles = false);
  void Add(double x);
  // Closes the record: the last point is a reversal, the residue counts as half cycles.
  void Finish();
  // sum_i n_i S_i^m for the i-th slope given at construction.
  double DamageSum(int slope) const { return sums_[slope]; }
  // The damage-equivalent range over n_eq cycles for the i-th slope.
  double Equivalent(int slope, double n_eq) const;
  // (range, count) of every counted cycle, in the order counted (count 0.5 or 1), if kept.
  const std::vector<std::pair<double, double>>& cycles() const { return cycles_; }

 private:
  void Reversal(double x);
  void Count(double range, double n);
  std::vector<double> slopes_, sums_;
  std::vector<double> points_;  // reversals not yet closed; the first is the starting point
  std::vector<std::pair<double, double>> cycles_;
  bool keep_;
  bool started_ = false, finished_ = false;
  double last_ = 0;  // the last distinct sample
  double dir_ = 0;   // sign of the last change
};

class SnapCounter {
 public:
  explicit SnapCounter(double slack_fraction = 0.1) : fraction_(slack_fraction) {}
  void Add(double tension, double static_tension);
  void Finish();
  int slack_events() const { return slack_events_; }
  const std::vector<double>& snap_peaks() const { return peaks_; }

 private:
  enum class Phase { kTaut, kSlack, kRecovering };
  double fraction_;
  Phase phase_ = Phase::kTaut;
  int slack_events_ = 0;
  double peak_ = 0;
  bool above_static_ = false;
  std::vector<double> peaks_;
};

}  // namespace ahc

#endif  // AHC_CORE_ROPE_FATIGUE_H_
