// The offline optimum of constrained heave compensation (the yardstick of `ahc study ideal`):
// with the whole crane-tip heave w known in advance, the rod trajectory x that minimizes the
// payload residual w + 2x (eq. (30)) under the controller's bounds:
//   min  sum_i (w_i + 2 x_i)^2
//   s.t. x_{i+1} = x_i + dt v_i + dt^2/2 a_i,  v_{i+1} = v_i + dt a_i,  x_0 = v_0 = 0,
//        x_min <= x_i <= x_max,  v_min <= v_i <= v_max,  |a_i| <= a_max.
// A sparse QP in (x, v, a), solved by Ipopt (a maintained interior-point solver; an independent
// implementation from the controller's DAQP planner).
#ifndef AHC_CORE_STUDIES_IDEAL_H_
#define AHC_CORE_STUDIES_IDEAL_H_

#include <cstddef>
#include <vector>

namespace ahc {

struct IdealBounds {
  double position_min = -0.12, position_max = 0.12;  // [m]
  double velocity_min = -0.09, velocity_max = 0.09;  // [m/s]
  double acceleration_max = 0.1;                     // [m/s^2]
};

struct IdealResult {
  std::vector<double> x, v, a;  // a has one sample less (held over each interval)
  double objective = 0;         // sum (w + 2x)^2 [m^2]
};

// The largest problem solved: samples of w (10 h at 0.05 s; each sample is three variables and
// a few constraints of the QP).
inline constexpr double kIdealMaxSamples = 720000;

// w sampled every dt from t = 0. Throws std::runtime_error if Ipopt fails.
IdealResult IdealTracking(const std::vector<double>& w, double dt, const IdealBounds& bounds);

// 1 - std(w + 2x) / std(w) over samples i >= first (the heave_reduction of metrics.json).
double HeaveReduction(const std::vector<double>& w, const std::vector<double>& x, size_t first);

}  // namespace ahc

#endif  // AHC_CORE_STUDIES_IDEAL_H_
