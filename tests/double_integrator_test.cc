// The paper's section III study: controller B (VS) against the constraints, properties i-iii,
// and the ideal constrained trajectory, compared with controller A (refinement by Ipopt).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/studies/double_integrator.h"

namespace ahc::di {
namespace {

TEST(DoubleIntegrator, VsHoldsTheConstraintsWithinTwoPercent) {
  Problem p;
  p.t_end = 1.0;
  const Trajectory b = SimulateVs(p, VsGains(), 1e-5);
  const double x1 = *std::min_element(b.x1.begin(), b.x1.end());
  const double x2 = *std::min_element(b.x2.begin(), b.x2.end());
  const double u = *std::max_element(b.u.begin(), b.u.end());
  std::printf("B: min x1 %.5f (>= -0.95), min x2 %.5f (>= -6), max u %.3f (<= 38)\n", x1, x2, u);
  EXPECT_GE(x1, -0.95 * 1.02);
  EXPECT_GE(x2, -6.0 * 1.02);
  EXPECT_LE(u, 38.0 * 1.02);
}

TEST(DoubleIntegrator, PaperPropertiesHold) {
  Problem p;
  p.t_end = 1.0;
  const VsGains g;
  const Trajectory b = SimulateVs(p, g, 1e-5);
  double below_surface = 0, off_bound = 0, late_error = 0, arrived = -1;
  for (size_t i = 0; i < b.t.size(); ++i) {
    const double t = b.t[i], xd = TargetAt(t).x;
    // i. the phase trajectory never goes below Gamma_2 (in x2)
    below_surface = std::max(below_surface, LowerSurface(p, g, b.x1[i]) - b.x2[i]);
    // ii. once on x1_lb, x1 rests there while x_d is below it
    if (xd < p.x1_lb) {
      if (arrived < 0 && std::abs(b.x1[i] - p.x1_lb) <= 0.004) arrived = t;
      if (arrived >= 0) off_bound = std::max(off_bound, std::abs(b.x1[i] - p.x1_lb));
    }
    // iii. tracking is fulfilled again once x_d is back above x1_lb
    if (t >= 0.85) late_error = std::max(late_error, std::abs(b.x1[i] - xd));
  }
  std::printf("i: max below Gamma_2 %.4f m/s; ii: on the bound from t = %.3f s (x_d below it "
              "from 0.450 to 0.550 s), max off it %.4f m; iii: error after 0.85 s %.5f m\n",
              below_surface, arrived, off_bound, late_error);
  EXPECT_GE(arrived, 0.0);
  EXPECT_LT(arrived, 0.5);
  EXPECT_LE(below_surface, 0.02 * 6.0);
  EXPECT_LE(off_bound, 0.005);
  EXPECT_LE(late_error, 0.002);  // docs/double_integrator.md and the study report it
}

TEST(DoubleIntegrator, VsTracksWhereTheTargetIsFeasibleAndBeatsRefinement) {
  const Problem p;  // the paper's window, t in [0, 0.5]
  const VsGains g;
  const Trajectory b = SimulateVs(p, g, 1e-5);
  const Trajectory ideal = IdealTrajectory(p, 1e-6);
  const Trajectory a = SimulateRefined(p, RefineTrajectory(p, 16, 401), g, 1e-5);
  // The ideal itself is admissible.
  EXPECT_GE(*std::min_element(ideal.x1.begin(), ideal.x1.end()), p.x1_lb - 1e-9);
  EXPECT_GE(*std::min_element(ideal.x2.begin(), ideal.x2.end()), p.x2_lb - 1e-9);
  double feasible_error = 0, ea = 0, eb = 0;
  int feasible = 0, n = 0;
  for (int i = 0; i <= 5000; ++i) {
    const double t = p.t_end * i / 5000, xd = TargetAt(t).x, xi = Sample(ideal, ideal.x1, t);
    const double xb = Sample(b, b.x1, t), xa = Sample(a, a.x1, t);
    if (std::abs(xi - xd) < 1e-3) {
      feasible_error = std::max(feasible_error, std::abs(xb - xd));
      ++feasible;
    }
    ea += (xa - xi) * (xa - xi);
    eb += (xb - xi) * (xb - xi);
    ++n;
  }
  const double rms_a = std::sqrt(ea / n), rms_b = std::sqrt(eb / n);
  std::printf("B tracking error where x_d is feasible (%d of %d samples): %.4f m; RMS to the "
              "ideal: A %.4f m, B %.4f m\n", feasible, n, feasible_error, rms_a, rms_b);
  EXPECT_GT(feasible, n / 4);
  EXPECT_LE(feasible_error, 0.02);
  EXPECT_LT(rms_b, rms_a);
}

TEST(DoubleIntegrator, RefinementSatisfiesItsConstraints) {
  const Problem p;
  const Refinement r = RefineTrajectory(p, 16, 401);
  double x1 = INFINITY, x2 = INFINITY, u = -INFINITY;
  for (int i = 0; i <= 1000; ++i) {
    const double t = p.t_end * i / 1000;
    x1 = std::min(x1, r.Eval(t, 0));
    x2 = std::min(x2, r.Eval(t, 1));
    u = std::max(u, r.Eval(t, 2));
  }
  EXPECT_GE(x1, p.x1_lb - 1e-3);
  EXPECT_GE(x2, p.x2_lb - 1e-2);
  EXPECT_LE(u, p.u_ub + 0.5);
}

}  // namespace
}  // namespace ahc::di
