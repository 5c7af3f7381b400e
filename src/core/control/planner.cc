#include "core/control/planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <api.h>
#include <utils.h>  // DAQP: daqp_update_ldp

#include "core/base/params.h"

namespace ahc {

struct ReferencePlanner::Solver {
  DAQPProblem qp{};
  DAQPWorkspace work{};
  std::vector<double> h, a;
  std::vector<int> sense;
  ~Solver() {
    free_daqp_ldp(&work);
    free_daqp_workspace(&work);
  }
};

ReferencePlanner::ReferencePlanner(const PlannerParams& p) : p_(p), k_(p.steps) {
  const int k = k_;
  const double d = p_.step;
  if (k < 1 || !(d > 0)) FailConfig("planner: steps and step must be positive");
  sx_.assign(k * k, 0.0);
  sv_.assign(k * k, 0.0);
  q_.resize(k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j <= i; ++j) {
      sx_[i * k + j] = d * d * (i + 1 - j - 0.5);
      sv_[i * k + j] = d;
    }
    q_[i] = std::exp(-(i + 1) * d / p_.forecast_time);
  }
  solver_ = std::make_unique<Solver>();
  Solver& s = *solver_;
  // H = 8 Sx' Q Sx + 2 r I (the cost's Hessian; DAQP minimizes 1/2 a' H a + f' a).
  s.h.assign(k * k, 0.0);
  for (int r = 0; r < k; ++r) {
    for (int c = 0; c < k; ++c) {
      double sum = 0;
      for (int i = 0; i < k; ++i) sum += sx_[i * k + r] * q_[i] * sx_[i * k + c];
      s.h[r * k + c] = 8 * sum + (r == c ? 2 * p_.effort + 8 * p_.payload_acceleration * q_[r] : 0.0);
    }
  }
  // r_j sum (a_k - a_{k-1})^2: 2 r_j D'D, D the first difference (a_{-1} given).
  for (int i = 0; i < k; ++i) {
    s.h[i * k + i] += 2 * p_.smoothness * (i + 1 < k ? 2.0 : 1.0);
    if (i + 1 < k) {
      s.h[i * k + i + 1] -= 2 * p_.smoothness;
      s.h[(i + 1) * k + i] -= 2 * p_.smoothness;
    }
  }
  s.a.resize(3 * k * k);
  std::copy(sx_.begin(), sx_.end(), s.a.begin());
  std::copy(sv_.begin(), sv_.end(), s.a.begin() + k * k);
  for (int i = 0; i < k * k; ++i) s.a[2 * k * k + i] = sv_[i] + p_.approach_slope * sx_[i];
  const int m = 4 * k;
  f_.assign(k, 0.0);
  upper_.assign(m, 0.0);
  lower_.assign(m, 0.0);
  for (int i = 0; i < m; ++i) {  // placeholders; every Plan() sets them
    upper_[i] = 1.0;
    lower_[i] = -1.0;
  }
  x_.assign(k, 0.0);
  lam_.assign(m, 0.0);
  rhs_.assign(k, 0.0);
  positions_.assign(k, 0.0);
  s.sense.assign(m, 0);
  s.qp.n = k;
  s.qp.m = m;
  s.qp.ms = k;
  s.qp.H = s.h.data();
  s.qp.f = f_.data();
  s.qp.A = s.a.data();
  s.qp.bupper = upper_.data();
  s.qp.blower = lower_.data();
  s.qp.sense = s.sense.data();
  s.work.settings = nullptr;
  if (setup_daqp(&s.qp, &s.work, nullptr) < 0) {
    throw std::runtime_error("planner: DAQP setup failed (the Hessian is not positive definite)");
  }
}

ReferencePlanner::~ReferencePlanner() = default;

PlanResult ReferencePlanner::Plan(double x0, double v0, double a_prev,
                                  std::span<const double> target,
                                  std::span<const double> target_accel) {
  const int k = k_;
  const double d = p_.step, keep = 1.0 - p_.margin;
  const double a_max = p_.acceleration_share * p_.acceleration_max;
  const double x_lo = keep * p_.position_min, x_hi = keep * p_.position_max;
  const double v_lo = keep * p_.velocity_min, v_hi = keep * p_.velocity_max;
  // |v_K| <= eps: a tenth of one step's speed change, so the shifted plan can always stop.
  const double eps = 0.1 * a_max * d;
  const double slope = p_.approach_slope;
  for (int i = 0; i < k; ++i) {
    const double fx = x0 + (i + 1) * d * v0, fv = v0;  // the rod with a = 0
    rhs_[i] = 2 * (fx - target[i]);
    positions_[i] = fx;
    lower_[i] = -a_max;
    upper_[i] = a_max;
    lower_[k + i] = x_lo - fx;
    upper_[k + i] = x_hi - fx;
    lower_[2 * k + i] = (i + 1 == k ? -eps : v_lo) - fv;
    upper_[2 * k + i] = (i + 1 == k ? eps : v_hi) - fv;
    lower_[3 * k + i] = slope * x_lo - (fv + slope * fx);
    upper_[3 * k + i] = slope * x_hi - (fv + slope * fx);
  }
  for (int c = 0; c < k; ++c) {
    double sum = 0;
    for (int i = c; i < k; ++i) sum += sx_[i * k + c] * q_[i] * rhs_[i];
    f_[c] = 4 * sum;
  }
  f_[0] -= 2 * p_.smoothness * a_prev;
  for (int c = 0; c < k; ++c) f_[c] -= 8 * p_.payload_acceleration * q_[c] * target_accel[c];
  Solver& s = *solver_;
  PlanResult out;
  DAQPResult res{};
  res.x = x_.data();
  res.lam = lam_.data();
  if (daqp_update_ldp(DAQP_UPDATE_v + DAQP_UPDATE_d, &s.work, &s.qp) >= 0) {
    daqp_deactivate_constraints(&s.work);  // cold start: the result depends on the inputs only
    daqp_solve(&res, &s.work);
  } else {
    res.exitflag = DAQP_EXIT_INFEASIBLE;
  }
  if (res.exitflag > 0 && std::isfinite(x_[0])) {
    out.a = x_[0];
    out.ok = true;
    // Free: no position or velocity bound binds over the horizon (the terminal stop always
    // does; the acceleration share may: whether the direct reference's own acceleration fits
    // the bound is the caller's test of the sea).
    out.free = true;
    for (int i = k; i < 4 * k; ++i) out.free = out.free && (lam_[i] == 0.0 || i == 3 * k - 1);
    for (int i = 0; i < k; ++i) {
      double sum = 0;
      for (int j = 0; j <= i; ++j) sum += sx_[i * k + j] * x_[j];
      positions_[i] += sum;
    }
    return out;
  }
  // No plan keeps the bounds from here: brake the reference toward rest. Outside the tightened
  // position bounds (a hand-over from the direct reference can start it there), rest is not
  // enough: no plan would ever start inside again and the rod would stay on its bound. There
  // it comes back in at sqrt(a' (distance)), 1/sqrt(2) of the speed it could still stop from
  // by the bound, and the plan takes over once inside.
  double v_want = 0;
  if (x0 < x_lo) v_want = std::sqrt(a_max * (x_lo - x0));
  if (x0 > x_hi) v_want = -std::sqrt(a_max * (x0 - x_hi));
  out.a = std::clamp((v_want - v0) / d, -p_.acceleration_max, p_.acceleration_max);
  return out;
}

}  // namespace ahc
