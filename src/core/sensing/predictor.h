// The MRU model and heave prediction (Yu et al. 2019, section II-B).
//
// SMOPA: the heave is N sinusoidal modes, eq. (4)-(6): x' = A x, w = C x with
// A = diag([0 1; -w_i^2 0]). In derivative coordinates z = (w, w', ..., w^(2N-1)) this is the
// companion system z' = A_z z whose characteristic polynomial is prod (s^2 + w_i^2). The observable
// canonical coordinates of eq. (7) are xbar = T_c x = reverse(z), so the output is the last state
// (Cbar = [0 ... 0 1]), and Abar = [A11 A12; A21 A22] with A21 = [0 ... 0 1], A22 = 0.
// Utkin's sliding-mode observer, eq. (7): xhat' = Abar xhat + [L; -1] nu, nu = M sat(e_n / phi),
// e_n = xhat_n - y. With M large enough e_n reaches 0 in finite time; on the sliding surface the
// remaining error obeys e1' = (A11 + L A21) e1. Inside the boundary layer (phi = M / k) the
// injection is linear, k e_n: k and L come from placing all 2N poles of Abar + k [L; -1] Cbar at
// -lambda (1 + spread k) (so the layer, which filters the sensor noise, is stable too).
// Before the first identification the observer runs on its starting model, N modes spread
// geometrically over the band: a generic local model of a narrow-band signal whose prediction
// at H = 0.5 s is within 6-8 % of RMS on regular 6-16 s seas once the observer has settled (5 time
// constants of lambda = 1 1/s); after `start_time` it is `usable`, so compensation need not wait
// for the spectrum (the first identification, at min(window, 30 s)).
// Mode frequencies (identification, which the paper leaves open): every `update_interval`, a
// Hann-windowed, zero-padded FFT (Eigen) of the last `window` seconds; the N largest local maxima
// in the band, refined by a parabola through the log-magnitude (the peak search, `peaks`). With
// `pem` (the default) these peaks only start a prediction-error minimization (Ljung's PEM): a
// box-constrained Levenberg-Marquardt (PemMinimize below) adjusts the frequencies and the
// observer poles (lambda, spread) so that the observer, run over the window, predicts the
// measurement H ahead with the least mean square error. A candidate with one more mode above the
// peaks is refined too (a broadband sea's tail is what a short-horizon prediction misses most);
// the best of the raw peaks and the refined candidates is kept. A slowly changing spectrum is
// followed because the window slides; after each identification the new observer re-runs over
// the recent history, so its state is settled for the new model at once.
// Prediction at horizon H: z(t + H) = exp(A_z H) z(t), so w, w', w'' come out together; the
// forecast further on (Forecast(), for the controller's planner) runs the same modes on.
#ifndef AHC_CORE_SENSING_PREDICTOR_H_
#define AHC_CORE_SENSING_PREDICTOR_H_

#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/base/params.h"

namespace ahc {

// --- MRU -----------------------------------------------------------------------------------------

// The MRU: the heave it reports is either the true heave (`position`), or (`accelerometer`)
// what a strapdown MRU gets by integrating its vertical acceleration twice: to keep the
// integrators from drifting it high-passes the result, here a second-order Butterworth with
// corner period T_c, so the output is H(s) z with H(s) = s^2 / (s^2 + sqrt(2) w_c s + w_c^2):
// gain (w/w_c)^2 / sqrt(1 + (w/w_c)^4) and a phase lead that grows at long periods (90 deg at
// T = T_c). Discretized at the sample rate (bilinear, pre-warped at the corner). Then the
// output is delayed, offset by the bias and given white noise.
struct MruParams {
  static constexpr int kFilterState = 2;  // slots after the delay line
  double delay = 0;        // [s]
  double noise = 0;        // white noise std [m]
  double bias = 0;         // [m]
  double sample_rate = 0;  // [Hz]
  uint64_t seed = 0;
  int fault = 0;  // 0 none, 1 dropout (NaN), 2 spike (one sample offset), 3 freeze (repeated)
  double fault_time = 0, fault_duration = 0, fault_size = 0;
  bool accelerometer = false;
  double highpass_period = 100;  // T_c [s]
  static std::span<const ParamSpec> Specs();  // names prefixed "mru_"
  static MruParams From(const ParamSet& set);
  // The MRU output at time t for sample `index`, from the heave measured `delay` ago; previous
  // is the last output (what a frozen MRU repeats); NaN during a dropout.
  double Output(double delayed_heave, uint64_t index, double t, double previous) const;
  // One MRU sample k at time t: stores the (filtered) heave in the delay line (length
  // LineSize(delay), kept by the caller, zero at the start) and returns the output, from the
  // sample `delay` periods old.
  double Sample(double* line, int delay, long k, double heave, double t, double previous) const;
  static int LineSize(int delay) { return delay + 1 + kFilterState; }
  // The accelerometer path's high-pass H on one sample (state: 2 values); identity otherwise.
  double Filter(double heave, double* state) const;
};

// Zero-mean, unit-variance Gaussian from (seed, index): counter-based, so the noise needs no state
// and is the same on every platform.
double GaussianNoise(uint64_t seed, uint64_t index);

// --- SMOPA ---------------------------------------------------------------------------------------

constexpr int kMaxModes = 5;
// Predictions are held within this factor of the largest excursion the measurements show.
constexpr double kPlausibleFactor = 1.5;
constexpr int kMaxOrder = 2 * kMaxModes;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOrder + 1, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOrder + 1, kMaxOrder + 1>;

struct PredictorParams {
  enum Identification { kPeaks, kPem };
  int modes = 4;                // N (at most)
  double horizon = 0.5;         // H [s]
  double forecast_step = 0;     // Forecast(): spacing of the forecast beyond H [s] (0: none)
  double sample_rate = 20.0;    // of the measurement [Hz]
  double window = 180.0;        // identification window [s]
  double update_interval = 10;  // [s]
  double start_time = 5;        // the observer's prediction is used this long after start [s]
  double band_low = 0.04, band_high = 0.4;  // identification band [Hz]
  double observer_pole = 1.0;   // lambda [1/s]
  double smo_gain = 20.0;       // M [m/s]
  Identification identification = kPem;
  static std::span<const ParamSpec> Specs();  // names prefixed "predictor_"
  static PredictorParams From(const ParamSet& set);
};

struct Prediction {
  double w = 0, w_rate = 0, w_accel = 0;  // at t + H [m, m/s, m/s^2]
  bool locked = false;                    // frequencies identified at least once
  bool usable = false;  // locked, or the observer has run start_time on its starting model
  // The same prediction dt later (between samples): second-order Taylor step.
  Prediction Advanced(double dt) const {
    return {w + w_rate * dt + 0.5 * w_accel * dt * dt, w_rate + w_accel * dt, w_accel, locked,
            usable};
  }
};

// Observer poles -lambda (1 + spread k), k = 0 .. 2N-1.
constexpr double kPoleSpread = 0.25;  // with identification = peaks
struct ObserverPoles {
  double lambda = 1.0;  // [1/s]
  double spread = kPoleSpread;
};

// The observer of one model (frequencies, poles), discretized at the sample period.
struct SmoModel {
  int n = 0;       // 2N
  Mat phi, phi_cl;  // exp(Abar ts) with nu held; closed loop inside the boundary layer
  Vec gamma, gamma_cl;
  Mat predict;     // exp(A_z (H - ts / 2)) in z coordinates
  Mat step;        // exp(A_z forecast_step) (when forecast_step > 0)
  double boundary = 1.0;  // phi = M / k [m]
};

// A set of mode frequencies [Hz], ascending, in fixed storage (identification allocates nothing).
struct ModeSet {
  int count = 0;
  std::array<double, kMaxModes> f{};
  std::span<const double> span() const { return {f.data(), static_cast<size_t>(count)}; }
  double back() const { return f[count - 1]; }
};

// The PEM parameters: log f_1 .. log f_N, log lambda, log spread.
constexpr int kMaxPemParams = kMaxModes + 2;
using PemVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPemParams, 1>;
using PemMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPemParams,
                             kMaxPemParams>;

// Box-constrained Levenberg-Marquardt on sum r(x)^2 with a forward-difference Jacobian, in the
// caller's storage: `cost(x, r)` writes the `rows` residuals at x to r and returns their sum of
// squares, or infinity where x is inadmissible (that step is then refused). Marquardt's scaling
// (J'J + mu diag J'J), Nielsen's damping update, and projection onto [lo, hi]: a parameter on a
// bound whose gradient points out of the box is held for that step. Between finite-difference
// Jacobians, Broyden's rank-one update follows each trial (one evaluation per step instead of
// 1 + size(x)); the Jacobian is refreshed after two refusals in a row and before any stop. It
// stops, on a fresh Jacobian, when a step moves no parameter by more than x_tol or an accepted step
// lowers the cost by less than f_tol of it; or after max_evals evaluations. `work` holds
// 3 + size(x) columns of `rows`. Allocates nothing.
struct PemOptions {
  double x_tol = 1e-3, f_tol = 1e-4, fd_step = 1e-4, mu0 = 1e-3;
  int max_evals = 100;
};
struct PemResult {
  double cost = 0;  // sum of squares at x
  int evals = 0, iterations = 0;
};
using PemCostFn = double (*)(const void* context, const PemVec& x, double* r);
PemResult PemMinimize(PemCostFn cost, const void* context, PemVec& x, const PemVec& lo,
                      const PemVec& hi, long rows, double* work, const PemOptions& o);
// The same with any callable `double cost(const PemVec& x, double* r)` (no copy, no allocation).
template <typename Cost>
PemResult PemMinimize(const Cost& cost, PemVec& x, const PemVec& lo, const PemVec& hi, long rows,
                      double* work, const PemOptions& o) {
  const PemCostFn fn = [](const void* c, const PemVec& v, double* r) {
    return (*static_cast<const Cost*>(c))(v, r);
  };
  return PemMinimize(fn, &cost, x, lo, hi, rows, work, o);
}

// One SMOPA instance. Configure allocates (history, FFT plan, the identification's work arrays);
// after that neither Sample() nor an identification tick (every update_interval) allocates.
// The observer steps at a compile-time order (2N = 2 .. kMaxOrder): the window scoring, ~10^6
// steps per identification, is then unrolled products instead of general matrix-vector calls.
class SmopaPredictor {
 public:
  explicit SmopaPredictor(const PredictorParams& p);
  ~SmopaPredictor();
  SmopaPredictor(SmopaPredictor&&) noexcept;
  void Reset();
  // Feeds one measurement (taken every 1 / sample_rate) and returns the prediction.
  Prediction Sample(double y);
  // A sample period without a usable measurement (an MRU dropout, a rejected spike): the modes
  // run on open loop and the history keeps the model's own estimate in that slot, so the time
  // base stays whole (skipping the slot would splice the record: a phase jump that the observer
  // and the next identifications' windows then carry). Nothing before the first sample.
  Prediction Coast();
  // The model's forecast beyond the prediction: w at t + H + k forecast_step, k = 1..count, from
  // the state after the last Sample() (the modes run on; plausibility-clamped like Sample()).
  // Allocation-free; needs forecast_step > 0.
  void Forecast(double* out, int count) const;
  const std::vector<double>& frequencies() const { return freq_; }  // [Hz]
  const ObserverPoles& observer_poles() const { return poles_; }  // in use
  const PredictorParams& params() const { return p_; }
  // The whole state as a flat array (history, count, order, frequencies, observer), so a host
  // (the MuJoCo plugin) can keep it in mjData::plugin_state. Load() rebuilds the observer matrices
  // only when the frequencies differ from this object's.
  int StateSize() const;
  void Save(double* out) const;
  void Load(const double* in);  // throws std::invalid_argument for a state Save() cannot write

 private:
  bool Identify();  // false when no mode was found (the model is kept)
  // Its parts: the candidate frequencies (spectral peaks of the last `have` samples, mean
  // removed), the PEM scoring among candidates, and adopting the winner (observer re-run).
  ModeSet SpectralPeaks(size_t have, double mean);
  void PickCandidate(ModeSet* freq, ObserverPoles* poles);
  bool Adopt(const ModeSet& freq, const ObserverPoles& poles, size_t have, double mean);
  // p clamped to what the kept measurements make plausible.
  Prediction Plausible(Prediction p) const;
  // The plausible range's mean and largest excursion: recomputed over the kept history at each
  // update_interval (every sample before the first identification), widened by each sample in
  // between (so for up to one interval a sample that has left the history still counts).
  void UpdatePlausible(double y);
  void Rebuild();
  static void Step(const SmoModel& m, Vec& x, double y);  // one observer step, eq. (7)
  double History(long i) const;                            // sample i (of those kept)
  // Copies the last `have` samples into window_ (oldest first) and the measurement H after each
  // (interpolated) into target_, for the scoring below.
  void LinearizeWindow(long have);
  // Mean squared H-ahead prediction error of model m over the linearized window after `settle`
  // samples; writes the WindowRows(settle) residuals when given.
  double WindowError(const SmoModel& m, long settle, double* residuals) const;
  long Settle(const ObserverPoles& poles) const;  // 10 time constants, at most half the window
  long WindowRows(long settle) const;
  // PEM refinement of freq and poles in place; returns the window's mean squared error.
  double Refine(ModeSet* freq, ObserverPoles* poles);
  // The PEM cost of parameters x (n_modes frequencies, then the poles): the window's residuals
  // into r and their sum of squares, or infinity where x is inadmissible (modes closer than 5 %,
  // a model that is not finite).
  double PemCost(const PemVec& x, int n_modes, long settle, double* r) const;
  SmoModel BuildModel(std::span<const double> freq, const ObserverPoles& poles) const;

  PredictorParams p_;
  int n_;                       // 2N
  double ts_;
  // History (ring buffer) at the measurement rate, for identification.
  std::vector<double> history_;
  long count_ = 0;
  std::vector<double> freq_;
  bool locked_ = false;
  ObserverPoles poles_;
  // Observer in canonical coordinates.
  Vec xhat_;
  SmoModel model_;
  double plausible_mean_ = 0, plausible_span_ = 0;  // UpdatePlausible()
  // Identification scratch, sized at configure; nothing in it outlives one identification.
  struct Fft;
  std::unique_ptr<Fft> fft_;  // the FFT and its plan
  std::vector<double> fft_in_;
  std::vector<std::complex<double>> fft_out_;
  std::vector<std::pair<double, double>> peaks_;  // (magnitude, frequency)
  std::vector<double> window_, target_;
  std::vector<double> pem_work_;  // PemMinimize's columns
};

// Least-squares autoregressive baseline: AR(order) on samples decimated to `rate`, refitted every
// `refit` seconds on the last `window` seconds, iterated to the horizon.
class ArPredictor {
 public:
  ArPredictor(int order, double rate, double sample_rate, double window, double refit,
              double horizon);
  double Sample(double y);  // prediction of y(t + H)

 private:
  int order_, decimate_, steps_;
  double ts_;
  long count_ = 0, fitted_at_ = -1;
  std::vector<double> hist_;  // decimated
  Eigen::VectorXd coef_;
  double refit_samples_, window_samples_;
};

// Scores the three predictors on a synthetic record: heave(t) sampled at `rate`, plus white noise
// of std `noise`; relative RMS errors (to the RMS of the true heave) of the prediction of
// heave(t + H) over t >= lock_on. If trace is given it receives (t, true, measured, SMOPA).
struct PredictorScores {
  double smopa = 0, delayed = 0, ar = 0;
};
struct TraceRow {
  double t, truth, measured, predicted;
};
PredictorScores ScorePredictors(const std::function<double(double)>& heave, double duration,
                                double horizon, double rate, double noise, uint64_t seed,
                                double lock_on, std::vector<TraceRow>* trace = nullptr);

}  // namespace ahc

#endif  // AHC_CORE_SENSING_PREDICTOR_H_
