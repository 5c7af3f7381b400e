#include "core/sensing/predictor.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>
#include <unsupported/Eigen/MatrixFunctions>

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr ParamSpec kMruSpecs[] = {
    Real("mru_delay", "s", 0.0, 0.0, 5.0, "MRU output delay (0.5 s in the paper's sea trial)"),
    Real("mru_noise", "m", 0.0, 0.0, 1.0, "white measurement noise (standard deviation)"),
    Real("mru_bias", "m", 0.0, -1.0, 1.0, "constant measurement bias"),
    Real("mru_sample_rate", "Hz", 20.0, 1.0, 1000.0, "MRU output rate"),
    Integer("mru_seed", 1, 0, 4294967295.0, "noise seed"),
    Choice("mru_fault", "none", "none|dropout|spike|freeze",
           "fault injection: no output (dropout: NaN, the status bit), one sample offset (spike), "
           "or the last output repeated (freeze)"),
    Real("mru_fault_time", "s", 0.0, 0.0, 1.0e6, "when the fault starts"),
    Real("mru_fault_duration", "s", 2.0, 0.0, 1.0e6, "dropout and freeze length"),
    Real("mru_fault_size", "m", 0.5, -10.0, 10.0, "spike offset"),
    Choice("mru_kind", "position", "position|accelerometer",
           "heave as measured (position) or integrated from acceleration through a high-pass"),
    Real("mru_highpass_period", "s", 100.0, 1.0, 1000.0,
         "accelerometer MRU: corner period of its 2nd-order Butterworth high-pass"),
};

constexpr ParamSpec kPredictorSpecs[] = {
    Integer("predictor_modes", 4, 1, kMaxModes,
            "N: most sinusoidal modes of the heave model, eq. (4)"),
    Real("predictor_window", "s", 180.0, 20.0, 3600.0, "frequency identification window"),
    Real("predictor_update_interval", "s", 10.0, 0.5, 600.0, "identification period"),
    Real("predictor_start_time", "s", 5.0, 0.0, 3600.0,
         "start-up: the prediction is used this long after the first sample, on the observer's "
         "starting model, before the first identification (at min(window, 30 s)) locks it"),
    Real("predictor_band_low", "Hz", 0.04, 0.005, 1.0, "lowest mode frequency searched"),
    Real("predictor_band_high", "Hz", 0.4, 0.01, 5.0, "highest mode frequency searched"),
    Real("predictor_observer_pole", "1/s", 1.0, 0.05, 10.0,
         "lambda: observer poles -lambda (1 + 0.25 k), k = 0 .. 2N-1; pem starts from it"),
    Choice("predictor_identification", "pem", "pem|peaks",
           "modes: FFT peaks (peaks), or the peaks refined with their observer poles by "
           "prediction-error minimization over the window (pem)"),
    Real("predictor_smo_gain", "m/s", 20.0, 1.0e-4, 1000.0,
         "M: sliding-mode gain; the boundary layer is M / k"),
};

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::span<const ParamSpec> MruParams::Specs() { return kMruSpecs; }
MruParams MruParams::From(const ParamSet& s) {
  MruParams p{s.Real("mru_delay"), s.Real("mru_noise"), s.Real("mru_bias"),
              s.Real("mru_sample_rate"), static_cast<uint64_t>(s.Integer("mru_seed"))};
  const std::string& f = s.Text("mru_fault");
  p.fault = f == "none" ? 0 : f == "dropout" ? 1 : f == "spike" ? 2 : 3;
  p.fault_time = s.Real("mru_fault_time");
  p.fault_duration = s.Real("mru_fault_duration");
  p.fault_size = s.Real("mru_fault_size");
  p.accelerometer = s.Text("mru_kind") == "accelerometer";
  p.highpass_period = s.Real("mru_highpass_period");
  if (p.accelerometer && !(p.highpass_period * p.sample_rate > 4)) {
    FailConfig(s.prefix() + "mru_highpass_period = " + FormatNumber(p.highpass_period) +
               " s: must exceed 4 MRU sample periods (" + FormatNumber(4 / p.sample_rate) + " s)");
  }
  return p;
}

double MruParams::Output(double delayed_heave, uint64_t index, double t, double previous) const {
  const bool during = t >= fault_time && t < fault_time + fault_duration;
  if (fault == 1 && during) return std::numeric_limits<double>::quiet_NaN();
  if (fault == 3 && during) return previous;
  double y = delayed_heave + bias + noise * GaussianNoise(seed, index);
  if (fault == 2 && t >= fault_time && t < fault_time + 1.0 / sample_rate) y += fault_size;
  return y;
}

double GaussianNoise(uint64_t seed, uint64_t index) {
  // Box-Muller on two counter-based uniforms in (0, 1).
  const uint64_t a = SplitMix(seed * 0x100000001b3ULL ^ (2 * index));
  const uint64_t b = SplitMix(seed * 0x100000001b3ULL ^ (2 * index + 1));
  const double u1 = ((a >> 11) + 0.5) * 0x1.0p-53, u2 = (b >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

double MruParams::Filter(double heave, double* state) const {
  if (!accelerometer) return heave;
  // Butterworth high-pass biquad (bilinear transform pre-warped at the corner), transposed
  // direct form II: state = (s1, s2).
  const double w0 = 2 * kPi / (highpass_period * sample_rate);
  const double c = std::cos(w0), alpha = std::sin(w0) / std::sqrt(2.0), a0 = 1 + alpha;
  const double b0 = 0.5 * (1 + c) / a0, b1 = -(1 + c) / a0, b2 = b0;
  const double a1 = -2 * c / a0, a2 = (1 - alpha) / a0;
  const double y = b0 * heave + state[0];
  state[0] = b1 * heave - a1 * y + state[1];
  state[1] = b2 * heave - a2 * y;
  return y;
}

double MruParams::Sample(double* line, int delay, long k, double heave, double t,
                         double previous) const {
  const int len = delay + 1;
  line[k % len] = Filter(heave, line + len);
  const double old = line[(k >= delay ? k - delay : 0) % len];
  return Output(old, static_cast<uint64_t>(k), t, previous);
}

std::span<const ParamSpec> PredictorParams::Specs() { return kPredictorSpecs; }
PredictorParams PredictorParams::From(const ParamSet& s) {
  PredictorParams p;
  p.modes = static_cast<int>(s.Integer("predictor_modes"));
  p.window = s.Real("predictor_window");
  p.update_interval = s.Real("predictor_update_interval");
  p.start_time = s.Real("predictor_start_time");
  p.band_low = s.Real("predictor_band_low");
  p.band_high = s.Real("predictor_band_high");
  p.observer_pole = s.Real("predictor_observer_pole");
  p.smo_gain = s.Real("predictor_smo_gain");
  p.identification = s.Text("predictor_identification") == "pem" ? PredictorParams::kPem
                                                                   : PredictorParams::kPeaks;
  if (!(p.band_high > p.band_low)) {
    FailConfig(s.prefix() + "predictor_band_high = " + FormatNumber(p.band_high) +
               " Hz: must exceed predictor_band_low = " + FormatNumber(p.band_low) + " Hz");
  }
  return p;
}

struct SmopaPredictor::Fft {
  Eigen::FFT<double> fft;
};

SmopaPredictor::SmopaPredictor(const PredictorParams& p)
    : p_(p), n_(2 * p.modes), fft_(std::make_unique<Fft>()) {
  ts_ = 1.0 / p_.sample_rate;
  const size_t len = static_cast<size_t>(std::lround(p_.window * p_.sample_rate));
  history_.assign(len, 0.0);
  size_t nfft = 1;
  while (nfft < 8 * len) nfft *= 2;
  fft_in_.assign(nfft, 0.0);
  fft_out_.resize(nfft);
  fft_->fft.fwd(fft_out_, fft_in_);  // builds the plan once: identifications reuse it
  peaks_.reserve(nfft / 2);
  freq_.reserve(kMaxModes);
  window_.assign(len, 0.0);
  target_.assign(len, 0.0);
  pem_work_.assign(len * (3 + kMaxPemParams), 0.0);
  Reset();
}

SmopaPredictor::~SmopaPredictor() = default;
SmopaPredictor::SmopaPredictor(SmopaPredictor&&) noexcept = default;

void SmopaPredictor::Reset() {
  count_ = 0;
  n_ = 2 * p_.modes;
  locked_ = false;
  freq_.resize(p_.modes);
  for (int i = 0; i < p_.modes; ++i) {  // before lock-on: spread over the band (geometric)
    freq_[i] = p_.band_low * std::pow(p_.band_high / p_.band_low, (i + 1.0) / (p_.modes + 1));
  }
  poles_ = {p_.observer_pole, kPoleSpread};
  xhat_ = Vec::Zero(n_);
  plausible_mean_ = plausible_span_ = 0;
  Rebuild();
}

SmoModel SmopaPredictor::BuildModel(std::span<const double> freq,
                                   const ObserverPoles& poles) const {
  const int n = 2 * static_cast<int>(freq.size());
  SmoModel m;
  m.n = n;
  // prod (s^2 + w_i^2), ascending coefficients a_0 .. a_n (in place, highest first).
  std::array<double, kMaxOrder + 1> poly{};
  poly[0] = 1.0;
  int degree = 0;
  for (double f : freq) {
    const double w2 = std::pow(2 * kPi * f, 2);
    for (int j = degree + 2; j >= 0; --j) {
      poly[j] = (j >= 2 ? poly[j - 2] : 0.0) + (j <= degree ? w2 * poly[j] : 0.0);
    }
    degree += 2;
  }
  Mat az = Mat::Zero(n, n);  // z' = A_z z, z = (w, w', ...)
  for (int k = 0; k + 1 < n; ++k) az(k, k + 1) = 1.0;
  for (int j = 0; j < n; ++j) az(n - 1, j) = -poly[j];
  Mat perm = Mat::Zero(n, n);  // xbar = reverse(z): T_c
  for (int k = 0; k < n; ++k) perm(k, n - 1 - k) = 1.0;
  const Mat abar = perm * az * perm;
  // Gain by Ackermann on the dual pair (Abar^T, Cbar^T): eig(Abar + K Cbar) as below,
  // then written in Utkin's form K = k [L; -1]: k = -K_n is the output gain inside the boundary
  // layer and L shapes the rest, so that on the sliding surface e1' = (A11 + L A21) e1.
  const Mat at = abar.transpose();
  Vec cbar = Vec::Zero(n);
  cbar(n - 1) = 1.0;
  Mat ctrb(n, n);
  Vec col = cbar;
  for (int k = 0; k < n; ++k) {
    ctrb.col(k) = col;
    col = at * col;
  }
  // Observer poles -lambda (1 + spread k), k = 0 .. 2N-1 (Ackermann's polynomial).
  Mat phi_d = Mat::Identity(n, n);
  for (int k = 0; k < n; ++k) {
    phi_d = phi_d * (at + poles.lambda * (1.0 + poles.spread * k) * Mat::Identity(n, n));
  }
  Vec e_last = Vec::Zero(n);
  e_last(n - 1) = 1.0;
  const Vec gain = -(e_last.transpose() * ctrb.inverse() * phi_d).transpose();  // K
  // Injection K e_n inside the layer |e_n| < phi, K phi sign(e_n) outside it (= M [L; -1] sign).
  const double kout = std::max(std::abs(gain(n - 1)), 1e-9);
  m.boundary = p_.smo_gain / kout;
  // Exact discretizations: open loop with nu held (saturated), and closed loop inside the layer.
  Mat aug = Mat::Zero(n + 1, n + 1);
  aug.topLeftCorner(n, n) = abar * ts_;
  aug.block(0, n, n, 1) = gain * ts_;
  const Mat e1 = aug.exp();
  m.phi = e1.topLeftCorner(n, n);
  m.gamma = e1.block(0, n, n, 1);  // times the clipped error
  Mat acl = abar;
  acl.col(n - 1) += gain;  // Abar + K Cbar
  Mat aug2 = Mat::Zero(n + 1, n + 1);
  aug2.topLeftCorner(n, n) = acl * ts_;
  aug2.block(0, n, n, 1) = -gain * ts_;
  const Mat e2 = aug2.exp();
  m.phi_cl = e2.topLeftCorner(n, n);
  m.gamma_cl = e2.block(0, n, n, 1);
  // After the update xhat is the state at t + ts, reached with y held over the sample: on
  // average the zero-order hold lags by ts / 2, so xhat stands for t + ts / 2. Only the first
  // row of exp(A_z H) is needed for w, the next ones for w' and w''.
  m.predict = (az * (p_.horizon - 0.5 * ts_)).exp();
  if (p_.forecast_step > 0) m.step = (az * p_.forecast_step).exp();
  return m;
}

namespace {

// The observer step at a compile-time order N: fixed-size products the compiler unrolls, where
// the run-time order pays a general matrix-vector call per step (the PEM scoring runs ~10^6 of
// them per identification).
template <int N>
struct FixedObserver {
  Eigen::Matrix<double, N, N> phi, phi_cl;
  Eigen::Matrix<double, N, 1> gamma, gamma_cl;
  double boundary;
  explicit FixedObserver(const SmoModel& m)
      : phi(m.phi), phi_cl(m.phi_cl), gamma(m.gamma), gamma_cl(m.gamma_cl),
        boundary(m.boundary) {}
  // Eq. (7): sliding-mode injection outside the boundary layer, linear inside it. The product
  // as a sum of columns: packet operations down each column (Eigen sends an 8 x 8 product to its
  // general kernel, and a coefficient-wise one walks the rows).
  void Step(Eigen::Matrix<double, N, 1>& x, double y) const {
    const double e = x(N - 1) - y;
    const bool outside = std::abs(e) > boundary;
    const Eigen::Matrix<double, N, N>& a = outside ? phi : phi_cl;
    Eigen::Matrix<double, N, 1> next =
        outside ? (gamma * (e > 0 ? boundary : -boundary)).eval() : (gamma_cl * y).eval();
    for (int j = 0; j < N; ++j) next += a.col(j) * x(j);
    x = next;
  }
};

// Calls fn.template operator()<N>() for the model's order n = 2, 4, .., kMaxOrder.
template <typename Fn>
auto WithOrder(int n, Fn&& fn) {
  static_assert(kMaxOrder == 10, "one case per order");
  switch (n) {
    case 2: return fn.template operator()<2>();
    case 4: return fn.template operator()<4>();
    case 6: return fn.template operator()<6>();
    case 8: return fn.template operator()<8>();
    default: return fn.template operator()<10>();
  }
}

}  // namespace

void SmopaPredictor::Step(const SmoModel& m, Vec& x, double y) {
  WithOrder(m.n, [&]<int N>() {
    Eigen::Matrix<double, N, 1> xf = x;
    FixedObserver<N>(m).Step(xf, y);
    x = xf;
    return 0;
  });
}

double SmopaPredictor::History(long i) const {
  return history_[static_cast<size_t>(i) % history_.size()];
}

long SmopaPredictor::Settle(const ObserverPoles& poles) const {
  const long have = std::min<long>(history_.size(), count_);
  return std::min<long>(have / 2, std::lround(10.0 / poles.lambda * p_.sample_rate));
}

long SmopaPredictor::WindowRows(long settle) const {
  const long have = std::min<long>(history_.size(), count_);
  const long lead_i = static_cast<long>(std::floor(p_.horizon * p_.sample_rate));
  return std::max<long>(0, have - lead_i - 1 - settle);
}

void SmopaPredictor::LinearizeWindow(long have) {
  const long first = count_ - have;
  for (long i = 0; i < have; ++i) window_[i] = History(first + i);
  // The measurement H after sample k, interpolated linearly between samples.
  const double lead = p_.horizon * p_.sample_rate;
  const long lead_i = static_cast<long>(std::floor(lead));
  const double frac = lead - lead_i;
  for (long k = 0; k + lead_i + 1 < have; ++k) {
    target_[k] = (1 - frac) * window_[k + lead_i] + frac * window_[k + lead_i + 1];
  }
}

double SmopaPredictor::WindowError(const SmoModel& m, long settle, double* residuals) const {
  // The identification window (LinearizeWindow): the observer starts on its first sample,
  // settles, then each prediction is compared with the measurement H later; that measurement's
  // noise is independent of the prediction, so it only adds a constant. Returns the mean square.
  return WithOrder(m.n, [&]<int N>() {
    const long have = std::min<long>(history_.size(), count_);
    const long end = have - static_cast<long>(std::floor(p_.horizon * p_.sample_rate)) - 1;
    const FixedObserver<N> obs(m);
    double predict_row[N];  // first row of exp(A_z H), applied to z = reverse(xhat)
    for (int j = 0; j < N; ++j) predict_row[j] = m.predict(0, j);
    const double* y = window_.data();
    const double* target = target_.data();
    Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
    x(N - 1) = y[0];
    for (long k = 0; k < std::min(settle, end); ++k) obs.Step(x, y[k]);
    double sse = 0;
    for (long k = settle; k < end; ++k) {
      obs.Step(x, y[k]);
      double w = 0;
      for (int j = 0; j < N; ++j) w += predict_row[j] * x(N - 1 - j);
      const double e = w - target[k];
      if (residuals) residuals[k - settle] = e;
      sse += e * e;
    }
    return end > settle ? sse / (end - settle) : std::numeric_limits<double>::infinity();
  });
}

PemResult PemMinimize(PemCostFn cost_fn, const void* context, PemVec& x, const PemVec& lo,
                      const PemVec& hi, long rows, double* work, const PemOptions& o) {
  const auto cost = [&](const PemVec& v, double* res) { return cost_fn(context, v, res); };
  using Col = Eigen::Map<Eigen::VectorXd>;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int np = static_cast<int>(x.size());
  double* r = work;              // residuals at x
  double* trial = work + rows;   // at the trial point
  double* u = work + 2 * rows;   // Broyden's correction
  double* jac = work + 3 * rows;  // column j: d r / d x_j
  const auto col = [&](int j) { return Col(jac + j * rows, rows); };
  PemResult out;
  x = x.cwiseMax(lo).cwiseMin(hi);
  double f = cost(x, r);
  out.evals = 1;
  if (!(f < kInf)) return {kInf, out.evals, 0};
  double mu = o.mu0, nu = 2;
  PemMat a(np, np), m(np, np);
  PemVec g(np), d(np), xn(np), diag(np), rhs(np);
  // exact: jac is a finite-difference Jacobian at x; refresh: rebuild it before the next step.
  bool exact = false, refresh = true;
  int refusals = 0;
  while (true) {
    if (refresh) {
      if (out.evals + np >= o.max_evals) break;
      // Forward differences, stepping inward from an upper bound; a column that stays
      // inadmissible both ways is zero (that parameter is held).
      for (int j = 0; j < np; ++j) {
        double h = o.fd_step * std::max(1.0, std::abs(x(j)));
        if (x(j) + h > hi(j)) h = -h;
        PemVec xp = x;
        xp(j) += h;
        double fj = cost(xp, jac + j * rows);
        ++out.evals;
        if (!(fj < kInf)) {
          h = -h;
          xp(j) = x(j) + h;
          fj = cost(xp, jac + j * rows);
          ++out.evals;
        }
        if (fj < kInf) {
          col(j) = (col(j) - Col(r, rows)) / h;
        } else {
          col(j).setZero();
        }
      }
      exact = true;
      refresh = false;
      refusals = 0;
    }
    for (int i = 0; i < np; ++i) {
      g(i) = col(i).dot(Col(r, rows));
      for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = col(i).dot(col(j));
    }
    ++out.iterations;
    const double diag_floor = 1e-12 * std::max(a.diagonal().maxCoeff(), 1e-300);
    for (int i = 0; i < np; ++i) diag(i) = std::max(a(i, i), diag_floor);
    // Held: a parameter on a bound whose descent direction (-g) leaves the box.
    m = a;
    rhs = -g;
    for (int i = 0; i < np; ++i) {
      m(i, i) += mu * diag(i);
      if ((x(i) <= lo(i) && g(i) > 0) || (x(i) >= hi(i) && g(i) < 0) || a(i, i) == 0) {
        m.row(i).setZero();
        m.col(i).setZero();
        m(i, i) = 1;
        rhs(i) = 0;
      }
    }
    d = m.ldlt().solve(rhs);
    xn = (x + d).cwiseMax(lo).cwiseMin(hi);
    d = xn - x;
    if (!d.allFinite() || d.cwiseAbs().maxCoeff() < o.x_tol) {
      if (exact) break;  // converged; a step from an updated Jacobian is checked on a fresh one
      refresh = true;
      continue;
    }
    if (out.evals >= o.max_evals) break;
    const double fn = cost(xn, trial);
    ++out.evals;
    const bool was_exact = exact;
    if (fn < kInf) {
      // Broyden's rank-one update: the Jacobian then maps d onto the change it saw.
      Col(u, rows) = Col(trial, rows) - Col(r, rows);
      for (int j = 0; j < np; ++j) Col(u, rows) -= col(j) * d(j);
      const double dd = d.squaredNorm();
      for (int j = 0; j < np; ++j) col(j) += Col(u, rows) * (d(j) / dd);
      exact = false;
    }
    if (fn < f) {
      // Gain ratio against the linear model's reduction; Nielsen's update.
      const double predicted = -(2 * g.dot(d) + d.dot(a * d));
      const double rho = predicted > 0 ? (f - fn) / predicted : 0.0;
      mu *= std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3));
      nu = 2;
      refusals = 0;
      const bool small = f - fn < o.f_tol * f;
      x = xn;
      f = fn;
      std::swap(r, trial);
      if (small) {
        if (was_exact) break;  // stalled on a fresh Jacobian: converged
        refresh = true;        // a stall on an updated one is checked against a fresh one
      }
      continue;
    }
    mu *= nu;
    nu *= 2;
    // Two refusals in a row on an updated Jacobian: rebuild it rather than shrink the step.
    if (++refusals >= 2 && !was_exact) refresh = true;
  }
  out.cost = f;
  return out;
}

namespace {
void SortModes(ModeSet* m) {  // ascending (insertion sort: at most kMaxModes values)
  for (int i = 1; i < m->count; ++i) {
    for (int j = i; j > 0 && m->f[j] < m->f[j - 1]; --j) std::swap(m->f[j], m->f[j - 1]);
  }
}
}  // namespace

double SmopaPredictor::PemCost(const PemVec& x, int n_modes, long settle, double* r) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ModeSet f;
  f.count = n_modes;
  for (int i = 0; i < n_modes; ++i) f.f[i] = std::exp(x(i));
  SortModes(&f);
  for (int i = 1; i < n_modes; ++i) {
    if (!(f.f[i] > 1.05 * f.f[i - 1])) return kInf;
  }
  const SmoModel m = BuildModel(f.span(), {std::exp(x(n_modes)), std::exp(x(n_modes + 1))});
  if (!(m.predict.allFinite() && m.phi_cl.allFinite() && m.phi.allFinite())) return kInf;
  const double ms = WindowError(m, settle, r);
  return ms < kInf ? ms * WindowRows(settle) : kInf;
}

// Prediction-error refinement (PEM) of the mode frequencies and the observer poles: parameters
// (log f_1 .. log f_N, log lambda, log spread) in the box band_low .. 2 band_high, lambda
// 0.05 .. 10 1/s, spread 0.02 .. 2; residuals the window's H-ahead prediction errors, all over
// the same rows (the settling length fixed at the start).
double SmopaPredictor::Refine(ModeSet* freq, ObserverPoles* poles) {
  constexpr double kLambdaLo = 0.05, kLambdaHi = 10.0, kSpreadLo = 0.02, kSpreadHi = 2.0;
  const long settle = Settle(*poles), rows = WindowRows(settle);
  if (rows < 8 * p_.sample_rate) return std::numeric_limits<double>::infinity();
  const int n_modes = freq->count, np = n_modes + 2;
  PemVec x(np), lo(np), hi(np);
  for (int i = 0; i < n_modes; ++i) {
    x(i) = std::log(freq->f[i]);
    lo(i) = std::log(p_.band_low);
    hi(i) = std::log(2 * p_.band_high);
  }
  x(n_modes) = std::log(poles->lambda);
  lo(n_modes) = std::log(kLambdaLo);
  hi(n_modes) = std::log(kLambdaHi);
  x(n_modes + 1) = std::log(poles->spread);
  lo(n_modes + 1) = std::log(kSpreadLo);
  hi(n_modes + 1) = std::log(kSpreadHi);
  PemOptions o;
  o.max_evals = 12 * (np + 1);
  const PemResult res = PemMinimize(
      [&](const PemVec& v, double* r) { return PemCost(v, n_modes, settle, r); }, x, lo, hi,
      rows, pem_work_.data(), o);
  for (int i = 0; i < n_modes; ++i) freq->f[i] = std::exp(x(i));
  SortModes(freq);
  *poles = {std::exp(x(n_modes)), std::exp(x(n_modes + 1))};
  return res.cost / rows;
}

// Identification candidates: the distinct peaks of the windowed spectrum of the history [Hz].
ModeSet SmopaPredictor::SpectralPeaks(size_t have, double mean) {
  const size_t len = history_.size();
  const size_t nfft = fft_in_.size();
  std::fill(fft_in_.begin(), fft_in_.end(), 0.0);
  for (size_t i = 0; i < have; ++i) {
    const double wnd = 0.5 - 0.5 * std::cos(2 * kPi * i / (have - 1));
    fft_in_[i] = (history_[(count_ - have + i) % len] - mean) * wnd;
  }
  fft_->fft.fwd(fft_out_, fft_in_);
  const double df = p_.sample_rate / nfft;
  const size_t lo = std::max<size_t>(2, static_cast<size_t>(p_.band_low / df));
  const size_t hi = std::min(nfft / 2 - 2, static_cast<size_t>(p_.band_high / df));
  // Distinct modes only: closely spaced ones are barely observable apart and make the observer
  // gain ill-conditioned, and weak side peaks are noise.
  const double cell = p_.sample_rate / have;  // resolution [Hz]
  peaks_.clear();  // (magnitude, refined frequency)
  for (size_t k = lo; k <= hi; ++k) {
    const double m0 = std::abs(fft_out_[k - 1]), m1 = std::abs(fft_out_[k]);
    const double m2 = std::abs(fft_out_[k + 1]);
    if (m1 > m0 && m1 >= m2 && m1 > 0) {
      const double a = std::log(m0 + 1e-300), b = std::log(m1), c = std::log(m2 + 1e-300);
      const double den = a - 2 * b + c;
      const double shift = den != 0 ? 0.5 * (a - c) / den : 0.0;
      peaks_.emplace_back(m1, (k + shift) * df);
    }
  }
  std::sort(peaks_.begin(), peaks_.end(), [](auto& x, auto& y) { return x.first > y.first; });
  ModeSet chosen;
  for (const auto& [mag, f] : peaks_) {
    if (chosen.count == p_.modes) break;
    if (mag < 0.1 * peaks_.front().first) break;
    bool far = true;
    for (int i = 0; i < chosen.count; ++i) {
      const double c = chosen.f[i];
      far &= std::abs(c - f) > std::max(4 * cell, 0.2 * std::min(c, f));
    }
    if (far) chosen.f[chosen.count++] = f;
  }
  SortModes(&chosen);
  return chosen;
}

// Scoring: refine the peaks by prediction-error minimization; a broadband sea also gets a
// candidate with one more mode above the peaks, for the spectral tail that dominates the error of
// a short-horizon prediction. The candidate with the smallest window error wins, among the raw
// peaks, the refined ones and the model in use, refined too (so an identification does not trade
// a good model for a worse start). Each is scored over the window after its observer has settled.
void SmopaPredictor::PickCandidate(ModeSet* chosen, ObserverPoles* poles) {
  const SmoModel raw = BuildModel(chosen->span(), *poles);
  double best = raw.predict.allFinite() && raw.phi.allFinite()
                    ? WindowError(raw, Settle(*poles), nullptr)
                    : std::numeric_limits<double>::infinity();
  ModeSet pick = *chosen;
  ObserverPoles pick_poles = *poles;
  const auto consider = [&](ModeSet f, ObserverPoles pl) {
    const double ms = Refine(&f, &pl);
    if (ms < best) {
      best = ms;
      pick = f;
      pick_poles = pl;
    }
  };
  if (locked_) {  // the model in use, refined on the new window
    ModeSet in_use;
    in_use.count = static_cast<int>(freq_.size());
    std::copy(freq_.begin(), freq_.end(), in_use.f.begin());
    consider(in_use, poles_);
  }
  consider(*chosen, *poles);
  if (chosen->count < p_.modes) {
    ModeSet tail = *chosen;
    tail.f[tail.count] = std::min(2 * chosen->back(), 1.9 * p_.band_high);
    ++tail.count;
    consider(tail, *poles);
  }
  *chosen = pick;
  *poles = pick_poles;
}

// The observer state belongs to the old model: its higher derivatives are estimates under the
// old frequencies (or missing when the order grows), and a slow observer would take many time
// constants to forget them. Re-run the new observer over the recent history instead: 20 time
// constants of its slowest pole (at most the window). False (the model in use kept) when the
// re-run goes astray.
bool SmopaPredictor::Adopt(const ModeSet& freq, const ObserverPoles& poles, size_t have,
                           double mean) {
  const size_t len = history_.size();
  const SmoModel model = BuildModel(freq.span(), poles);
  const int n = 2 * freq.count;
  const size_t rerun = std::min<size_t>(have, Settle(poles) * 2);
  double peak = 0;
  Vec x = Vec::Zero(n);
  x(n - 1) = history_[(count_ - rerun) % len];
  for (size_t i = 0; i < rerun; ++i) {
    const double y = history_[(count_ - rerun + i) % len];
    peak = std::max(peak, std::abs(y - mean));
    Step(model, x, y);
  }
  // A safety net for a model the window scored well but whose re-run went astray (the relay
  // injection of an ill-conditioned gain can chatter): keep the model and state in use; the
  // caller then steps them on this sample.
  const double w = (model.predict.row(0) * x.reverse())(0);
  if (!x.allFinite() || !(std::abs(w - mean) <= 10 * peak + 1e-6)) return false;
  freq_.assign(freq.f.begin(), freq.f.begin() + freq.count);
  poles_ = poles;
  n_ = n;
  model_ = model;
  xhat_ = x;
  locked_ = true;
  return true;
}

bool SmopaPredictor::Identify() {
  const size_t len = history_.size();
  const size_t have = std::min<size_t>(len, count_);
  double mean = 0;
  for (size_t i = 0; i < have; ++i) mean += history_[(count_ - have + i) % len];
  mean /= have;
  ModeSet chosen = SpectralPeaks(have, mean);
  if (chosen.count == 0) return false;
  ObserverPoles poles{p_.observer_pole, kPoleSpread};
  if (p_.identification == PredictorParams::kPem && p_.horizon >= ts_) {
    LinearizeWindow(static_cast<long>(have));
    PickCandidate(&chosen, &poles);
  }
  return Adopt(chosen, poles, have, mean);
}

void SmopaPredictor::Rebuild() { model_ = BuildModel(freq_, poles_); }

void SmopaPredictor::Forecast(double* out, int count) const {
  Vec z(n_), next(n_);
  for (int k = 0; k < n_; ++k) z(k) = xhat_(n_ - 1 - k);
  z = model_.predict * z;
  const double bound = kPlausibleFactor * plausible_span_;
  for (int i = 0; i < count; ++i) {
    next.noalias() = model_.step * z;
    z = next;
    out[i] = std::clamp(z(0), plausible_mean_ - bound, plausible_mean_ + bound);
  }
}

void SmopaPredictor::UpdatePlausible(double y) {
  // What the measurements make plausible: within kPlausibleFactor of the largest excursion from
  // their mean over the kept history (O(history) only once per update_interval).
  const long per_update = std::lround(p_.update_interval * p_.sample_rate);
  const long first = std::lround(std::min(p_.window, 30.0) * p_.sample_rate);
  if (count_ > first && (count_ - first) % per_update != 0) {
    plausible_span_ = std::max(plausible_span_, std::abs(y - plausible_mean_));
    return;
  }
  const long kept = std::min<long>(count_, static_cast<long>(history_.size()));
  double m = 0;
  for (long i = 0; i < kept; ++i) m += history_[i];
  m /= std::max(1L, kept);
  double span = 0;
  for (long i = 0; i < kept; ++i) span = std::max(span, std::abs(history_[i] - m));
  plausible_mean_ = m;
  plausible_span_ = span;
}

Prediction SmopaPredictor::Plausible(Prediction p) const {
  // Within the plausible range, and rates that a motion in the band can have.
  const double bound = kPlausibleFactor * plausible_span_, mean = plausible_mean_;
  const double omega = 2 * kPi * p_.band_high;
  p.w = std::clamp(p.w, mean - bound, mean + bound);
  p.w_rate = std::clamp(p.w_rate, -omega * bound, omega * bound);
  p.w_accel = std::clamp(p.w_accel, -omega * omega * bound, omega * omega * bound);
  return p;
}

Prediction SmopaPredictor::Sample(double y) {
  history_[count_ % history_.size()] = y;
  ++count_;
  UpdatePlausible(y);
  const long per_update = std::lround(p_.update_interval * p_.sample_rate);
  const long first = std::lround(std::min(p_.window, 30.0) * p_.sample_rate);
  if (count_ == 1) xhat_(n_ - 1) = y;  // start on the first measurement
  // An identification ends with the state observed up to and including y.
  const bool identify = count_ >= first && (count_ - first) % per_update == 0;
  if (!(identify && Identify())) Step(model_, xhat_, y);
  Vec z(n_);
  for (int k = 0; k < n_; ++k) z(k) = xhat_(n_ - 1 - k);
  const Vec zp = model_.predict * z;
  Prediction out;
  out.w = zp(0);
  out.w_rate = n_ > 1 ? zp(1) : 0.0;
  out.w_accel = n_ > 2 ? zp(2) : -std::pow(2 * kPi * freq_[0], 2) * zp(0);
  out.locked = locked_;
  out.usable = locked_ || count_ > std::lround(p_.start_time * p_.sample_rate);
  return Plausible(out);
}

Prediction SmopaPredictor::Coast() {
  if (count_ == 0) return {};
  // The a-priori output estimate: no output error, so eq. (7) injects nothing.
  return Sample(xhat_(n_ - 1));
}

ArPredictor::ArPredictor(int order, double rate, double sample_rate, double window, double refit,
                         double horizon)
    : order_(order) {
  decimate_ = std::max(1, static_cast<int>(std::lround(sample_rate / rate)));
  ts_ = decimate_ / sample_rate;
  steps_ = std::max(1, static_cast<int>(std::lround(horizon / ts_)));
  window_samples_ = window / ts_;
  refit_samples_ = refit / ts_;
  coef_ = Eigen::VectorXd::Zero(order);
}

double ArPredictor::Sample(double y) {
  if (count_++ % decimate_ == 0) hist_.push_back(y);
  const long n = hist_.size();
  if (n > 4 * order_ && (fitted_at_ < 0 || n - fitted_at_ >= refit_samples_)) {
    const long rows = std::min<long>(n - order_, static_cast<long>(window_samples_));
    Eigen::MatrixXd a(rows, order_);
    Eigen::VectorXd b(rows);
    for (long r = 0; r < rows; ++r) {
      const long k = n - rows + r;
      b(r) = hist_[k];
      for (int j = 0; j < order_; ++j) a(r, j) = hist_[k - 1 - j];
    }
    coef_ = a.colPivHouseholderQr().solve(b);
    fitted_at_ = n;
  }
  if (fitted_at_ < 0) return y;
  std::vector<double> buf(hist_.end() - order_, hist_.end());
  for (int s = 0; s < steps_; ++s) {
    double next = 0;
    for (int j = 0; j < order_; ++j) next += coef_(j) * buf[buf.size() - 1 - j];
    buf.push_back(next);
  }
  return buf.back();
}

}  // namespace ahc

namespace ahc {

int SmopaPredictor::StateSize() const {
  return static_cast<int>(history_.size()) + 7 + kMaxModes + kMaxOrder;
}

void SmopaPredictor::Save(double* out) const {
  std::copy(history_.begin(), history_.end(), out);
  double* p = out + history_.size();
  p[0] = static_cast<double>(count_);
  p[1] = n_;
  p[2] = locked_ ? 1 : 0;
  for (int i = 0; i < kMaxModes; ++i) p[3 + i] = i < static_cast<int>(freq_.size()) ? freq_[i] : 0;
  for (int i = 0; i < kMaxOrder; ++i) p[3 + kMaxModes + i] = i < n_ ? xhat_(i) : 0;
  p[3 + kMaxModes + kMaxOrder] = poles_.lambda;
  p[4 + kMaxModes + kMaxOrder] = poles_.spread;
  p[5 + kMaxModes + kMaxOrder] = plausible_mean_;
  p[6 + kMaxModes + kMaxOrder] = plausible_span_;
}

void SmopaPredictor::Load(const double* in) {
  std::copy(in, in + history_.size(), history_.begin());
  const double* p = in + history_.size();
  const int n = static_cast<int>(p[1]);
  if (!(p[0] >= 0) || n < 2 || n > kMaxOrder || n % 2 != 0 || n > 2 * p_.modes + 2) {
    throw std::invalid_argument("SmopaPredictor::Load: not a saved state (order " +
                                std::to_string(n) + ", count " + std::to_string(p[0]) + ")");
  }
  count_ = static_cast<long>(p[0]);
  locked_ = p[2] > 0;
  const ObserverPoles poles{p[3 + kMaxModes + kMaxOrder], p[4 + kMaxModes + kMaxOrder]};
  const bool same = n == n_ && std::equal(freq_.begin(), freq_.end(), p + 3) &&
                    poles.lambda == poles_.lambda && poles.spread == poles_.spread;
  n_ = n;
  freq_.assign(p + 3, p + 3 + n / 2);  // within the reserved capacity: no allocation
  poles_ = poles;
  plausible_mean_ = p[5 + kMaxModes + kMaxOrder];
  plausible_span_ = p[6 + kMaxModes + kMaxOrder];
  xhat_.resize(n_);
  for (int i = 0; i < n_; ++i) xhat_(i) = p[3 + kMaxModes + i];
  if (!same) Rebuild();
}

}  // namespace ahc

namespace ahc {

PredictorScores ScorePredictors(const std::function<double(double)>& heave, double duration,
                                double horizon, double rate, double noise, uint64_t seed,
                                double lock_on, std::vector<TraceRow>* trace) {
  ParamSet set(PredictorParams::Specs(), "");
  PredictorParams p = PredictorParams::From(set);
  p.horizon = horizon;
  p.sample_rate = rate;
  SmopaPredictor smopa(p);
  ArPredictor ar(40, rate, rate, 120.0, 10.0, horizon);
  double es = 0, ed = 0, ea = 0, rms = 0;
  const long steps = std::lround(duration * rate);
  for (long i = 0; i < steps; ++i) {
    const double t = i / rate;
    const double y = heave(t) + noise * GaussianNoise(seed, i);
    const double ps = smopa.Sample(y).w, pa = ar.Sample(y);
    if (trace) trace->push_back({t, heave(t), y, ps});
    if (t < lock_on) continue;
    const double future = heave(t + horizon);
    es += (ps - future) * (ps - future);
    ed += (y - future) * (y - future);
    ea += (pa - future) * (pa - future);
    rms += future * future;
  }
  return {std::sqrt(es / rms), std::sqrt(ed / rms), std::sqrt(ea / rms)};
}

}  // namespace ahc
