// The double-integrator comparison of Yu et al. (2019), section III: trajectory refinement
// (controller A, eq. 17-21, a constrained least-squares fit solved by Ipopt) against the
// variable-structure controller (controller B, eq. 22-30), and the ideal constrained trajectory.
//   x1' = x2, x2' = u;  x_d = sin(2 pi (t + 1/4));  x1 >= -0.95, x2 >= -6, u <= 38      (15)-(16)
#ifndef AHC_CORE_STUDIES_DOUBLE_INTEGRATOR_H_
#define AHC_CORE_STUDIES_DOUBLE_INTEGRATOR_H_

#include <vector>

namespace ahc::di {

struct Problem {
  double t_end = 0.5;   // the paper's window; 1.0 adds the half-period that shows property iii
  double x1_lb = -0.95;
  double x2_lb = -6.0;
  double u_ub = 38.0;
};

struct Target {
  double x, v, a;  // x_d, x_d', x_d''
};
Target TargetAt(double t);

struct Trajectory {
  std::vector<double> t, x1, x2, u;
};

// VS controller B: gains of eq. (26)-(30).
struct VsGains {
  double k_oa = 60.0;  // linear approach slope k_OA [1/s]
  double k1 = 60.0, k2 = 60.0;  // surface gains of eq. (27) [1/s]
  double k3 = 60.0;             // velocity-bound gain, eq. (28) [1/s]
  double k4 = 60.0, k5 = 60.0;  // tracking, eq. (29)-(30) [1/s]
};

// The sub-time-optimal lower-bound surface of eq. (22)-(26): the lowest velocity allowed at x1
// (max(v_lb, Gamma_2(x1))). x_A, x_P, x_B of eq. (22)-(25) are returned when asked.
double LowerSurface(const Problem& p, const VsGains& g, double x1, double* x_a = nullptr,
                    double* x_p = nullptr, double* x_b = nullptr);

// Controller B closed loop, integrated with step dt from x(0) = x_d(0), v(0) = x_d'(0).
Trajectory SimulateVs(const Problem& p, const VsGains& g, double dt);

// The ideal constrained trajectory: tracks x_d exactly wherever the constraints allow, rides the
// velocity bound, brakes at the maximum u onto x1_lb and rests there (time-optimal boundary
// x2 >= -sqrt(2 u_ub (x1 - x1_lb))), and rejoins x_d as soon as that is feasible. Integrated with
// a very stiff tracking loop at step dt (1e-6 s gives it to ~1e-5).
Trajectory IdealTrajectory(const Problem& p, double dt);

// Controller A: eq. (17)-(21). x_hat = sum alpha_j T_j(s) (Chebyshev, s in [-1, 1] over the
// horizon) minimizing the integral of (x_hat - x_d)^2 with the constraints of eq. (18) imposed at
// `collocation` points, solved by Ipopt; then a backstepping tracker (eq. 29-30 on x_hat, u
// saturated at u_ub). Throws std::runtime_error when Ipopt fails.
struct Refinement {
  std::vector<double> alpha;
  double t_end = 1.0;
  double Eval(double t, int derivative) const;
};
Refinement RefineTrajectory(const Problem& p, int terms, int collocation);
Trajectory SimulateRefined(const Problem& p, const Refinement& r, const VsGains& g, double dt);

// Samples a trajectory at times t (linear interpolation).
double Sample(const Trajectory& tr, const std::vector<double>& values, double t);

}  // namespace ahc::di

#endif  // AHC_CORE_STUDIES_DOUBLE_INTEGRATOR_H_
