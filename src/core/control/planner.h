// Reference planner: a receding-horizon constrained tracking problem that turns the heave forecast
// into a rod trajectory that the bounds allow (the "plan with the predicted heave").
//
// The rod reference is a double integrator x'' = a with a held over steps of length D. Every D
// the planner solves, over K steps ahead, from the reference's own state (x0, v0), with the
// direct reference r = -g w / 2 (the paper's x_d, g the controller's engagement 0..1) forecast
// at t + k D:
//   min  sum_k q_k [(2 (x_k - r_k))^2 + r_p (2 (a_k - r_k''))^2] + r sum_k a_k^2
//        + r_j sum_k (a_k - a_{k-1})^2
//   (2 (x - r) is the payload residual w + 2x of eq. (30); a_{-1} is the acceleration now in
//   force, and r_j keeps a noisy forecast from flipping the plan; 2 (a - r'') is the payload's
//   acceleration, the rope tension's dynamic part: r_p keeps the plan from exciting the rope)
//   s.t. x_min' <= x_k <= x_max',  v_min' <= v_k <= v_max',  |a_k| <= a_max',  |v_K| <= eps,
//        -k_OA (x_k - x_min') <= v_k <= k_OA (x_max' - x_k)   (the VS law's linear approach,
//        eq. (23): a plan inside it never hands the rod to a bound controller)
// with q_k = exp(-k D / T_f) (trust in the forecast fades with the horizon), the position and
// velocity bounds tightened by the margin and the acceleration held to a share of its bound (the
// tracking loop needs room). x_k = x0 + k D v0 + D^2 sum_j (k - j - 1/2) a_j and
// v_k = v0 + D sum_j a_j, so the QP is dense in a (K variables, 3K rows + K simple bounds).
// The terminal condition keeps the problem recursively feasible: the last plan, shifted by one
// step and ended with a stop, satisfies the next one. Where no position or velocity bound binds
// but the terminal stop (PlanResult::free) and the recent sea is calm, the controller blends into
// the direct reference. The controller shapes the plan against the rope's axial mode
// (controller.h) and has it aim the shaper's mean delay ahead.
// Solved by DAQP (Arnstrom, Bemporad, Axehill: "A dual active-set solver for embedded quadratic
// programming using recursive LDL^T updates", IEEE TAC 2022), set up once; every solve starts
// from an empty working set, so the result depends only on the inputs (bit-identical across
// mjData copies and threads).
#ifndef AHC_CORE_CONTROL_PLANNER_H_
#define AHC_CORE_CONTROL_PLANNER_H_

#include <memory>
#include <span>
#include <vector>

namespace ahc {

struct PlannerParams {
  double step = 0.2;           // D [s]
  int steps = 20;              // K
  double forecast_time = 4.0;  // T_f [s]
  double effort = 0.0;         // r [s^4] (a_k in m/s^2 against a residual in m)
  double smoothness = 1.0;     // r_j [s^4]
  double payload_acceleration = 0.0;  // r_p [s^4]
  double margin = 0.02;        // fraction the position and velocity bounds are tightened by [1]
  double acceleration_share = 0.75;  // fraction of a_max the plan may use (the rest: feedback)
  double position_min = -0.12, position_max = 0.12;  // [m]
  double velocity_min = -0.09, velocity_max = 0.09;  // [m/s]
  double acceleration_max = 0.1;                     // [m/s^2]
  double approach_slope = 2.0;                       // k_OA [1/s]
};

struct PlanResult {
  double a = 0;     // acceleration over the next step [m/s^2]
  bool ok = false;  // false: no feasible plan (the state is outside the set it can keep); a is
                    // then the strongest brake toward rest inside the bounds
  bool free = false;  // no position or velocity bound binds over the horizon (but the
                      // terminal stop)
};

class ReferencePlanner {
 public:
  explicit ReferencePlanner(const PlannerParams& p);  // allocates and factorizes once
  ~ReferencePlanner();
  ReferencePlanner(const ReferencePlanner&) = delete;
  ReferencePlanner& operator=(const ReferencePlanner&) = delete;

  // target: r_k, k = 1..K; target_accel: r'' over step k = 0..K-1; a_prev: the acceleration of
  // the step that ends now. Allocation-free.
  PlanResult Plan(double x0, double v0, double a_prev, std::span<const double> target,
                  std::span<const double> target_accel);
  // The planned position x_k of the last successful solve, k = 1..K.
  std::span<const double> positions() const { return positions_; }
  const PlannerParams& params() const { return p_; }

 private:
  struct Solver;
  PlannerParams p_;
  int k_;
  std::vector<double> sx_, sv_;  // K x K, row-major
  std::vector<double> q_;
  std::vector<double> f_, upper_, lower_, x_, lam_, rhs_, positions_;
  std::unique_ptr<Solver> solver_;
};

}  // namespace ahc

#endif  // AHC_CORE_CONTROL_PLANNER_H_
