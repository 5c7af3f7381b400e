#include "core/studies/ideal.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include <IpStdCInterface.h>

namespace ahc {
namespace {

// Variables: x_0..x_{n-1}, v_0..v_{n-1}, a_0..a_{n-2}. Constraints: 2 (n - 1) dynamics rows.
struct Data {
  const std::vector<double>* w;
  double dt;
  int n;
};

Bool EvalF(Index nv, Number* z, Bool, Number* f, UserDataPtr user) {
  const Data& d = *static_cast<Data*>(user);
  double s = 0;
  for (int i = 0; i < d.n; ++i) s += std::pow((*d.w)[i] + 2 * z[i], 2);
  *f = s;
  return true;
}

Bool EvalGradF(Index nv, Number* z, Bool, Number* g, UserDataPtr user) {
  const Data& d = *static_cast<Data*>(user);
  for (int i = 0; i < nv; ++i) g[i] = 0;
  for (int i = 0; i < d.n; ++i) g[i] = 4 * ((*d.w)[i] + 2 * z[i]);
  return true;
}

Bool EvalG(Index, Number* z, Bool, Index, Number* g, UserDataPtr user) {
  const Data& d = *static_cast<Data*>(user);
  const int n = d.n;
  const double* x = z;
  const double* v = z + n;
  const double* a = z + 2 * n;
  for (int i = 0; i + 1 < n; ++i) {
    g[2 * i] = x[i + 1] - x[i] - d.dt * v[i] - 0.5 * d.dt * d.dt * a[i];
    g[2 * i + 1] = v[i + 1] - v[i] - d.dt * a[i];
  }
  return true;
}

Bool EvalJacG(Index, Number*, Bool, Index, Index, Index* row, Index* col,
              Number* values, UserDataPtr user) {
  const Data& d = *static_cast<Data*>(user);
  const int n = d.n;
  int k = 0;
  for (int i = 0; i + 1 < n; ++i) {
    // x row: x_{i+1} - x_i - dt v_i - dt^2/2 a_i
    const int rx = 2 * i, rv = 2 * i + 1;
    const int cols_x[4] = {i + 1, i, n + i, 2 * n + i};
    const double vals_x[4] = {1, -1, -d.dt, -0.5 * d.dt * d.dt};
    const int cols_v[3] = {n + i + 1, n + i, 2 * n + i};
    const double vals_v[3] = {1, -1, -d.dt};
    for (int j = 0; j < 4; ++j, ++k) {
      if (values) {
        values[k] = vals_x[j];
      } else {
        row[k] = rx;
        col[k] = cols_x[j];
      }
    }
    for (int j = 0; j < 3; ++j, ++k) {
      if (values) {
        values[k] = vals_v[j];
      } else {
        row[k] = rv;
        col[k] = cols_v[j];
      }
    }
  }
  return true;
}

Bool EvalH(Index, Number*, Bool, Number obj_factor, Index, Number*, Bool, Index,
           Index* row, Index* col, Number* values, UserDataPtr user) {
  const Data& d = *static_cast<Data*>(user);
  for (int i = 0; i < d.n; ++i) {
    if (values) {
      values[i] = 8 * obj_factor;
    } else {
      row[i] = i;
      col[i] = i;
    }
  }
  return true;
}

}  // namespace

IdealResult IdealTracking(const std::vector<double>& w, double dt, const IdealBounds& b) {
  const int n = static_cast<int>(w.size());
  if (n < 2) throw std::runtime_error("ideal: need at least two heave samples");
  const int nv = 3 * n - 1, ng = 2 * (n - 1);
  std::vector<double> lo(nv), hi(nv);
  for (int i = 0; i < n; ++i) {
    lo[i] = b.position_min, hi[i] = b.position_max;
    lo[n + i] = b.velocity_min, hi[n + i] = b.velocity_max;
  }
  for (int i = 0; i + 1 < n; ++i) lo[2 * n + i] = -b.acceleration_max, hi[2 * n + i] = b.acceleration_max;
  lo[0] = hi[0] = 0;          // the rod starts at mid-stroke
  lo[n] = hi[n] = 0;          // at rest
  std::vector<double> gl(ng, 0.0), gu(ng, 0.0);
  Data data{&w, dt, n};
  // Ipopt's linear solver in Debian's build, MUMPS, keeps Fortran SAVE state: not reentrant. A
  // campaign's threads solve one at a time (a lock on the library, no state of ours).
  static std::mutex mumps;
  const std::lock_guard<std::mutex> lock(mumps);
  IpoptProblem problem = CreateIpoptProblem(nv, lo.data(), hi.data(), ng, gl.data(), gu.data(),
                                            7 * (n - 1), n, 0, &EvalF, &EvalG, &EvalGradF,
                                            &EvalJacG, &EvalH);
  if (!problem) throw std::runtime_error("ideal: CreateIpoptProblem failed");
  AddIpoptIntOption(problem, const_cast<char*>("print_level"), 0);
  AddIpoptStrOption(problem, const_cast<char*>("sb"), const_cast<char*>("yes"));
  AddIpoptNumOption(problem, const_cast<char*>("tol"), 1e-9);
  AddIpoptStrOption(problem, const_cast<char*>("hessian_constant"), const_cast<char*>("yes"));
  AddIpoptStrOption(problem, const_cast<char*>("jac_c_constant"), const_cast<char*>("yes"));
  AddIpoptStrOption(problem, const_cast<char*>("jac_d_constant"), const_cast<char*>("yes"));
  AddIpoptIntOption(problem, const_cast<char*>("max_iter"), 500);
  std::vector<double> z(nv, 0.0);
  double objective = 0;
  const enum ApplicationReturnStatus status =
      IpoptSolve(problem, z.data(), nullptr, &objective, nullptr, nullptr, nullptr, &data);
  FreeIpoptProblem(problem);
  if (status != Solve_Succeeded && status != Solved_To_Acceptable_Level) {
    throw std::runtime_error("ideal: Ipopt did not solve the QP (status " +
                             std::to_string(static_cast<int>(status)) + ")");
  }
  IdealResult r;
  r.x.assign(z.begin(), z.begin() + n);
  r.v.assign(z.begin() + n, z.begin() + 2 * n);
  r.a.assign(z.begin() + 2 * n, z.end());
  r.objective = objective;
  return r;
}

double HeaveReduction(const std::vector<double>& w, const std::vector<double>& x, size_t first) {
  double mw = 0, mr = 0;
  const size_t n = w.size() - first;
  for (size_t i = first; i < w.size(); ++i) mw += w[i] / n, mr += (w[i] + 2 * x[i]) / n;
  double sw = 0, sr = 0;
  for (size_t i = first; i < w.size(); ++i) {
    sw += std::pow(w[i] - mw, 2);
    sr += std::pow(w[i] + 2 * x[i] - mr, 2);
  }
  return sw > 0 ? 1 - std::sqrt(sr / sw) : 0.0;
}

}  // namespace ahc
