#include "core/studies/double_integrator.h"

#include <IpStdCInterface.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

namespace ahc::di {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Chebyshev T_j and its first two derivatives in s.
void Chebyshev(int n, double s, Eigen::VectorXd* t, Eigen::VectorXd* d1, Eigen::VectorXd* d2) {
  t->setZero(n);
  d1->setZero(n);
  d2->setZero(n);
  (*t)(0) = 1;
  if (n > 1) (*t)(1) = s, (*d1)(1) = 1;
  for (int j = 1; j + 1 < n; ++j) {
    (*t)(j + 1) = 2 * s * (*t)(j) - (*t)(j - 1);
    (*d1)(j + 1) = 2 * (*t)(j) + 2 * s * (*d1)(j) - (*d1)(j - 1);
    (*d2)(j + 1) = 4 * (*d1)(j) + 2 * s * (*d2)(j) - (*d2)(j - 1);
  }
}

struct Qp {
  Eigen::MatrixXd h;  // objective 1/2 a'Ha + c'a
  Eigen::VectorXd c;
  Eigen::MatrixXd g;  // constraint rows (dense)
};

Bool EvalF(Index n, Number* x, Bool, Number* f, UserDataPtr data) {
  const Qp& qp = *static_cast<Qp*>(data);
  Eigen::Map<const Eigen::VectorXd> a(x, n);
  *f = 0.5 * a.dot(qp.h * a) + qp.c.dot(a);
  return true;
}
Bool EvalGradF(Index n, Number* x, Bool, Number* grad, UserDataPtr data) {
  const Qp& qp = *static_cast<Qp*>(data);
  Eigen::Map<const Eigen::VectorXd> a(x, n);
  Eigen::Map<Eigen::VectorXd>(grad, n) = qp.h * a + qp.c;
  return true;
}
Bool EvalG(Index n, Number* x, Bool, Index m, Number* g, UserDataPtr data) {
  const Qp& qp = *static_cast<Qp*>(data);
  Eigen::Map<Eigen::VectorXd>(g, m) = qp.g * Eigen::Map<const Eigen::VectorXd>(x, n);
  return true;
}
Bool EvalJacG(Index n, Number* x, Bool, Index m, Index, Index* row, Index* col, Number* values,
              UserDataPtr data) {
  const Qp& qp = *static_cast<Qp*>(data);
  int k = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j, ++k) {
      if (values) {
        values[k] = qp.g(i, j);
      } else {
        row[k] = i;
        col[k] = j;
      }
    }
  }
  return true;
}
Bool EvalH(Index n, Number*, Bool, Number obj_factor, Index, Number*, Bool, Index, Index* row,
           Index* col, Number* values, UserDataPtr data) {
  const Qp& qp = *static_cast<Qp*>(data);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j, ++k) {
      if (values) {
        values[k] = obj_factor * qp.h(i, j);
      } else {
        row[k] = i;
        col[k] = j;
      }
    }
  }
  return true;
}

// x1' = x2, x2' = u(t, x1, x2) from (x1, x2) by semi-implicit Euler, u saturated at u_ub.
template <typename Law>
Trajectory Integrate(const Problem& p, double x1, double x2, double dt, Law law) {
  Trajectory tr;
  const long n = std::lround(p.t_end / dt);
  for (long i = 0; i <= n; ++i) {
    const double t = i * dt;
    const double u = std::min(law(t, x1, x2), p.u_ub);
    tr.t.push_back(t);
    tr.x1.push_back(x1);
    tr.x2.push_back(x2);
    tr.u.push_back(u);
    x2 += u * dt;
    x1 += x2 * dt;
  }
  return tr;
}

}  // namespace

Target TargetAt(double t) {
  const double w = kTwoPi, ph = w * (t + 0.25);
  return {std::sin(ph), w * std::cos(ph), -w * w * std::sin(ph)};
}

double LowerSurface(const Problem& p, const VsGains& g, double x1, double* x_a, double* x_p,
                    double* x_b) {
  // Eq. (22)-(25): line of slope -k_OA through (x_lb, 0), tangent at x_A to the max-deceleration
  // parabola through x_P, which reaches v_lb at x_B.
  const double a = p.u_ub, k = g.k_oa;
  const double xa = p.x1_lb + a / (k * k), xp = p.x1_lb + a / (2 * k * k);
  const double xb = xp + p.x2_lb * p.x2_lb / (2 * a);
  if (x_a) *x_a = xa;
  if (x_p) *x_p = xp;
  if (x_b) *x_b = xb;
  if (x1 <= xa) return -k * (x1 - p.x1_lb);
  if (x1 < xb) return -std::sqrt(2 * a * (x1 - xp));
  return p.x2_lb;
}

Trajectory SimulateVs(const Problem& p, const VsGains& g, double dt) {
  double xa, xp, xb;
  LowerSurface(p, g, 0, &xa, &xp, &xb);
  const Target t0 = TargetAt(0);
  return Integrate(p, t0.x, t0.v, dt, [&](double t, double x1, double x2) {
    const Target d = TargetAt(t);
    const double phi2 = -g.k4 * (x1 - d.x) + d.v;  // eq. (30)
    if (phi2 < LowerSurface(p, g, x1)) {  // VS law, Fig. 4: tracking would cross Gamma_2
      if (x1 >= xb) return -g.k3 * (x2 - p.x2_lb);  // eq. (28)
      const double sigma = LowerSurface(p, g, x1) - x2;  // eq. (26)
      return x1 <= xa ? -g.k_oa * x2 + g.k1 * sigma      // eq. (27)
                      : -p.u_ub * x2 / std::sqrt(2 * p.u_ub * (x1 - xp)) + g.k2 * sigma;
    }
    const double phi2_dot = -g.k4 * (x2 - d.v) + d.a;
    return phi2_dot - (x1 - d.x) - g.k5 * (x2 - phi2);  // eq. (29)
  });
}

Trajectory IdealTrajectory(const Problem& p, double dt) {
  Trajectory tr;
  const double w = 0.2 / dt;  // tracking bandwidth far above the target's (2 pi rad/s)
  const Target t0 = TargetAt(0);
  double x = t0.x, v = t0.v;
  const long n = std::lround(p.t_end / dt);
  for (long i = 0; i <= n; ++i) {
    const double t = i * dt;
    const Target d = TargetAt(t);
    double u = std::min(d.a + 2 * w * (d.v - v) + w * w * (d.x - x), p.u_ub);
    double vn = v + u * dt;
    // Lowest admissible velocity: the velocity bound and the time-optimal braking curve.
    const double v_min = std::max(p.x2_lb, -std::sqrt(2 * p.u_ub * std::max(x - p.x1_lb, 0.0)));
    if (vn < v_min) vn = v_min, u = (vn - v) / dt;
    double xn = x + vn * dt;
    if (xn < p.x1_lb) xn = p.x1_lb, vn = 0, u = -v / dt;
    tr.t.push_back(t);
    tr.x1.push_back(x);
    tr.x2.push_back(v);
    tr.u.push_back(u);
    x = xn;
    v = vn;
  }
  return tr;
}

double Refinement::Eval(double t, int derivative) const {
  Eigen::VectorXd b, b1, b2;
  Chebyshev(alpha.size(), 2 * t / t_end - 1, &b, &b1, &b2);
  const double scale = 2 / t_end;
  const Eigen::Map<const Eigen::VectorXd> a(alpha.data(), alpha.size());
  if (derivative == 0) return b.dot(a);
  if (derivative == 1) return scale * b1.dot(a);
  return scale * scale * b2.dot(a);
}

Refinement RefineTrajectory(const Problem& p, int terms, int collocation) {
  const int n = terms, q = 4001, k = collocation;
  Qp qp;
  qp.h = Eigen::MatrixXd::Zero(n, n);
  qp.c = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd b, b1, b2;
  const double scale = 2 / p.t_end;
  for (int i = 0; i < q; ++i) {  // trapezoid quadrature of eq. (17)
    const double t = p.t_end * i / (q - 1);
    const double wq = p.t_end / (q - 1) * (i == 0 || i == q - 1 ? 0.5 : 1.0);
    Chebyshev(n, 2 * t / p.t_end - 1, &b, &b1, &b2);
    qp.h += 2 * wq * b * b.transpose();
    qp.c += -2 * wq * TargetAt(t).x * b;
  }
  qp.g.resize(3 * k, n);
  std::vector<double> gl(3 * k), gu(3 * k);
  for (int i = 0; i < k; ++i) {  // eq. (18) via eq. (21) at collocation points
    const double t = p.t_end * i / (k - 1);
    Chebyshev(n, 2 * t / p.t_end - 1, &b, &b1, &b2);
    qp.g.row(3 * i) = b.transpose();
    qp.g.row(3 * i + 1) = scale * b1.transpose();
    qp.g.row(3 * i + 2) = scale * scale * b2.transpose();
    gl[3 * i] = p.x1_lb, gu[3 * i] = 2e19;
    gl[3 * i + 1] = p.x2_lb, gu[3 * i + 1] = 2e19;
    gl[3 * i + 2] = -2e19, gu[3 * i + 2] = p.u_ub;
  }
  std::vector<double> xl(n, -2e19), xu(n, 2e19);
  IpoptProblem problem = CreateIpoptProblem(n, xl.data(), xu.data(), 3 * k, gl.data(), gu.data(),
                                            3 * k * n, n * (n + 1) / 2, 0, &EvalF, &EvalG,
                                            &EvalGradF, &EvalJacG, &EvalH);
  if (!problem) throw std::runtime_error("Ipopt: CreateIpoptProblem failed");
  auto str = [&](const char* key, const char* value) {
    AddIpoptStrOption(problem, const_cast<char*>(key), const_cast<char*>(value));
  };
  AddIpoptIntOption(problem, const_cast<char*>("print_level"), 0);
  AddIpoptNumOption(problem, const_cast<char*>("tol"), 1e-10);
  str("sb", "yes");
  str("hessian_constant", "yes");
  str("jac_c_constant", "yes");
  str("jac_d_constant", "yes");
  str("mehrotra_algorithm", "yes");
  std::vector<double> alpha(n, 0.0);
  const enum ApplicationReturnStatus status =
      IpoptSolve(problem, alpha.data(), nullptr, nullptr, nullptr, nullptr, nullptr, &qp);
  FreeIpoptProblem(problem);
  if (status != Solve_Succeeded && status != Solved_To_Acceptable_Level) {
    throw std::runtime_error("Ipopt: the refinement QP did not solve (status " +
                             std::to_string(static_cast<int>(status)) + ")");
  }
  return {alpha, p.t_end};
}

Trajectory SimulateRefined(const Problem& p, const Refinement& r, const VsGains& g, double dt) {
  return Integrate(p, r.Eval(0, 0), r.Eval(0, 1), dt, [&](double t, double x1, double x2) {
    const double xd = r.Eval(t, 0), vd = r.Eval(t, 1), ad = r.Eval(t, 2);
    const double phi2 = -g.k4 * (x1 - xd) + vd;
    const double phi2_dot = -g.k4 * (x2 - vd) + ad;
    return phi2_dot - (x1 - xd) - g.k5 * (x2 - phi2);
  });
}

double Sample(const Trajectory& tr, const std::vector<double>& values, double t) {
  if (t <= tr.t.front()) return values.front();
  if (t >= tr.t.back()) return values.back();
  const size_t i = std::upper_bound(tr.t.begin(), tr.t.end(), t) - tr.t.begin() - 1;
  const double f = (t - tr.t[i]) / (tr.t[i + 1] - tr.t[i]);
  return values[i] + f * (values[i + 1] - values[i]);
}

}  // namespace ahc::di
