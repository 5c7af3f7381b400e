// Heave prediction (issue: MRU and SMOPA): SMOPA against the delayed measurement and an AR model.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/base/params.h"
#include "core/sea/sea_state.h"
#include "core/sensing/predictor.h"

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRate = 20.0, kHorizon = 0.5, kNoise = 0.005, kLockOn = 120.0;

struct Errors {
  double smopa, delayed, ar;
};

Errors Evaluate(const std::function<double(double)>& heave, double duration, double horizon,
                uint64_t seed = 7) {
  const PredictorScores s = ScorePredictors(heave, duration, horizon, kRate, kNoise, seed, kLockOn);
  return {s.smopa, s.delayed, s.ar};
}

std::function<double(double)> SeaHeave(std::vector<std::pair<std::string, std::string>> kv) {
  ParamSet set(SeaStateParams::Specs(), "sea.");
  for (auto& [k, v] : kv) set.Set(k, v);
  set.Set("ramp", "0");
  auto sea = std::make_shared<SeaState>(SeaStateParams::From(set));
  return [sea](double t) { return sea->Heave(t).z; };
}

void Report(const char* name, const Errors& e) {
  std::printf("%-24s SMOPA %.4f  delayed %.4f  AR %.4f\n", name, e.smopa, e.delayed, e.ar);
}

TEST(Predictor, RegularHeave) {
  const Errors e = Evaluate([](double t) { return 0.2 * std::sin(2 * kPi * t / 8.0); }, 600,
                            kHorizon);
  Report("regular 0.2 m / 8 s", e);
  EXPECT_LE(e.smopa, 0.02);
  EXPECT_LE(e.smopa, 0.5 * e.delayed);
  EXPECT_LT(e.smopa, e.ar);
}

TEST(Predictor, TwoComponentHeave) {
  const Errors e = Evaluate([](double t) {
    return 0.15 * std::sin(2 * kPi * t / 9.0) + 0.08 * std::sin(2 * kPi * t / 5.5 + 1.0);
  }, 600, kHorizon);
  Report("two components", e);
  EXPECT_LE(e.smopa, 0.05);
  EXPECT_LE(e.smopa, 0.5 * e.delayed);
  EXPECT_LT(e.smopa, e.ar);
}

TEST(Predictor, JonswapHeave) {
  const Errors e = Evaluate(SeaHeave({{"kind", "irregular"}, {"hs", "2"}, {"tp", "8"},
                                      {"gamma", "3.3"}, {"seed", "5"}}), 1200, kHorizon);
  Report("JONSWAP Tp 8 s", e);
  EXPECT_LE(e.smopa, 0.15);
  EXPECT_LE(e.smopa, 0.5 * e.delayed);
  EXPECT_LT(e.smopa, e.ar);
}

// A sea whose spectrum changes slowly: the period drifts from 8 to 11 s over 20 minutes. The
// sliding window follows it; after each identification the observer re-runs on the history, so
// the frequency updates cost no transient.
// A 2 s gap in the measurements (an MRU dropout at 200 s, 0.2 m / 8 s sea): coasting through it
// keeps the time base, so 30 s on the prediction is as good as without the gap; skipping the
// slots instead splices a quarter-period phase jump into the record.
// Before its first identification (30 s) SMOPA's observer runs on the starting model (modes spread
// over the band); from start_time (5 s) its prediction is usable: 0.5 s ahead of a regular sea of
// any period in 6-16 s, through 2 mm of noise, within 0.10 of RMS over 5-29 s; not usable before.
TEST(Predictor, StartingModelPredictsWellEnoughToUseBeforeTheLockOn) {
  for (double period : {6.0, 9.0, 12.5, 16.0}) {
    PredictorParams p;
    SmopaPredictor smopa(p);
    const auto heave = [&](double t) { return 0.2 * std::sin(2 * kPi * t / period + 0.7); };
    double se = 0, sy = 0;
    for (long k = 0; k < std::lround(29 * kRate); ++k) {
      const double t = k / kRate;
      const Prediction pr = smopa.Sample(heave(t - kHorizon) + 0.002 * GaussianNoise(3, k));
      EXPECT_FALSE(pr.locked) << period;
      EXPECT_EQ(pr.usable, t >= p.start_time - 1e-9) << period << " s at " << t;
      if (t < p.start_time) continue;
      se += std::pow(pr.w - heave(t), 2);
      sy += std::pow(heave(t), 2);
    }
    std::printf("regular %.1f s: relative RMS error of the starting model's prediction, 5-29 s: "
                "%.4f\n", period, std::sqrt(se / sy));
    EXPECT_LE(std::sqrt(se / sy), 0.10) << period;
  }
}

TEST(Predictor, CoastsThroughAGapWithoutAPhaseJump) {
  const auto heave = [](double t) { return 0.2 * std::sin(2 * kPi * t / 8); };
  ParamSet set(PredictorParams::Specs(), "");
  PredictorParams p = PredictorParams::From(set);
  p.horizon = kHorizon;
  p.sample_rate = kRate;
  double rms[3];  // no gap, coast, skip: H-ahead error over 230 .. 300 s
  for (int mode = 0; mode < 3; ++mode) {
    SmopaPredictor smopa(p);
    double e = 0, n = 0;
    for (long i = 0; i < std::lround(300 * kRate); ++i) {
      const double t = i / kRate;
      const bool gap = mode > 0 && t >= 200 && t < 202;
      if (gap && mode == 2) continue;
      const double pred =
          gap ? smopa.Coast().w : smopa.Sample(heave(t) + kNoise * GaussianNoise(7, i)).w;
      if (t < 230 || t + kHorizon > 300) continue;
      e += std::pow(pred - heave(t + kHorizon), 2);
      n += 1;
    }
    rms[mode] = std::sqrt(e / n);
  }
  std::printf("gap 200 .. 202 s, error over 230 .. 300 s: none %.2f mm, coasted %.2f mm, skipped "
              "%.2f mm\n", 1e3 * rms[0], 1e3 * rms[1], 1e3 * rms[2]);
  EXPECT_LE(rms[1], 1.25 * rms[0]);
  EXPECT_GE(rms[2], 1.5 * rms[1]);
  SmopaPredictor fresh(p);
  const Prediction none = fresh.Coast();  // nothing to run on before the first sample
  EXPECT_EQ(none.w, 0.0);
  EXPECT_FALSE(none.locked);
}

TEST(Predictor, FollowsASlowlyDriftingPeriod) {
  const double t0 = 8, t1 = 11, duration = 1200, k = (t1 - t0) / duration;
  // Instantaneous frequency 1 / (t0 + k t); the phase is its integral.
  const auto heave = [=](double t) { return 0.2 * std::sin(2 * kPi * std::log1p(k * t / t0) / k); };
  ParamSet set(PredictorParams::Specs(), "");
  PredictorParams p = PredictorParams::From(set);
  p.horizon = kHorizon;
  p.sample_rate = kRate;
  SmopaPredictor smopa(p);
  double e = 0, ed = 0, rms = 0;
  for (long i = 0; i < std::lround(duration * kRate); ++i) {
    const double t = i / kRate, y = heave(t) + kNoise * GaussianNoise(7, i);
    const double pred = smopa.Sample(y).w;
    if (t < kLockOn || t + kHorizon > duration) continue;
    const double future = heave(t + kHorizon);
    e += (pred - future) * (pred - future);
    ed += (y - future) * (y - future);
    rms += future * future;
  }
  // The identification follows the drift: a mode lies among the frequencies the last window saw,
  // and none is left nearer the start's 0.125 Hz than that window (PEM may add a mode on either
  // side for the chirp).
  const double f_end = 1.0 / t1, f_window = 1.0 / (t0 + k * (duration - p.window));
  const std::vector<double>& f = smopa.frequencies();
  std::printf("period 8 -> 11 s: SMOPA %.4f, delayed %.4f; modes", std::sqrt(e / rms),
              std::sqrt(ed / rms));
  for (double each : f) std::printf(" %.5f", each);
  std::printf(" Hz; last window [%.5f, %.5f] Hz\n", f_end, f_window);
  EXPECT_LE(std::sqrt(e / rms), 0.05);
  EXPECT_LE(std::sqrt(e / rms), 0.5 * std::sqrt(ed / rms));
  EXPECT_TRUE(
      std::any_of(f.begin(), f.end(), [&](double x) { return x >= f_end && x <= f_window; }));
  EXPECT_LT(f.back(), 0.5 * (f_window + 1.0 / t0));
}

TEST(Predictor, PemIsRobustToTheStartingPole) {
  const auto heave = SeaHeave({{"kind", "irregular"}, {"hs", "2"}, {"tp", "8"}, {"gamma", "3.3"},
                               {"seed", "5"}});
  for (double start : {0.3, 4.0}) {
    ParamSet set(PredictorParams::Specs(), "");
    set.Set("predictor_observer_pole", FormatNumber(start));
    PredictorParams p = PredictorParams::From(set);
    p.horizon = kHorizon;
    p.sample_rate = kRate;
    SmopaPredictor smopa(p);
    double e = 0, rms = 0, worst = 0;
    for (long i = 0; i < std::lround(900 * kRate); ++i) {
      const double t = i / kRate, y = heave(t) + kNoise * GaussianNoise(7, i);
      const double pred = smopa.Sample(y).w;
      if (t < kLockOn) continue;
      const double future = heave(t + kHorizon);
      e += (pred - future) * (pred - future);
      rms += future * future;
      worst = std::max(worst, std::abs(pred - future));
    }
    std::printf("JONSWAP, PEM from lambda = %.1f 1/s: error %.4f, worst %.3f m\n", start,
                std::sqrt(e / rms), worst);
    EXPECT_LE(std::sqrt(e / rms), 0.06);
    EXPECT_LE(worst, 0.3);
  }
}

// The accelerometer MRU's high-pass against the analytic Butterworth response
// H(jw) = -r^2 / (1 - r^2 + j sqrt(2) r), r = w / w_c: gain and phase lead at a wave period and
// at a long one.
TEST(Predictor, AccelerometerMruHasTheHighPassGainAndPhase) {
  ParamSet set(MruParams::Specs(), "");
  set.Set("mru_kind", "accelerometer");
  set.Set("mru_highpass_period", "20");
  const MruParams mru = MruParams::From(set);
  for (double period : {8.0, 30.0}) {
    std::vector<double> line(MruParams::LineSize(0), 0.0);
    const double w = 2 * kPi / period, fs = mru.sample_rate;
    double c = 0, s = 0;
    long n = 0;
    const long cycles = 40, start = std::lround(20 * period * fs);  // transient gone
    const long end = start + std::lround(cycles * period * fs);
    for (long k = 0; k < end; ++k) {
      const double t = k / fs, out = mru.Sample(line.data(), 0, k, std::sin(w * t), t, 0.0);
      if (k < start) continue;
      c += out * std::cos(w * t);
      s += out * std::sin(w * t);
      ++n;
    }
    const double gain = 2 * std::hypot(c, s) / n, phase = std::atan2(c, s);
    const double r = 20.0 / period;  // T_c / T = w / w_c
    const std::complex<double> h = -r * r / std::complex<double>(1 - r * r, std::sqrt(2.0) * r);
    std::printf("accelerometer MRU, T_c 20 s, period %.0f s: gain %.4f (analytic %.4f), phase lead "
                "%.2f deg (analytic %.2f)\n", period, gain, std::abs(h), phase * 180 / kPi,
                std::arg(h) * 180 / kPi);
    EXPECT_NEAR(gain, std::abs(h), 2e-3 * std::abs(h));
    EXPECT_NEAR(phase, std::arg(h), 2e-3);
  }
}

TEST(Predictor, MruNoiseIsWhiteGaussianAndReproducible) {
  double sum = 0, sum2 = 0, lag = 0, prev = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double g = GaussianNoise(3, i);
    EXPECT_EQ(g, GaussianNoise(3, i));
    sum += g;
    sum2 += g * g;
    lag += g * prev;
    prev = g;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(lag / n, 0.0, 0.01);
  EXPECT_NE(GaussianNoise(3, 5), GaussianNoise(4, 5));
}

// PemMinimize, the identification's own box-constrained Levenberg-Marquardt (with Broyden's
// updates between finite-difference Jacobians), on problems whose optimum is known exactly.
PemOptions TightPem() {
  PemOptions o;
  o.x_tol = 1e-10;
  o.f_tol = 1e-14;
  o.max_evals = 600;
  return o;
}

TEST(Pem, FitsAnExponentialDecayExactly) {
  // y = 2 exp(-0.7 t) + 0.3 sampled on [0, 5]: zero residual at (2, 0.7, 0.3).
  constexpr long kRows = 101;
  const auto cost = [](const PemVec& x, double* r) {
    if (x(1) <= 0) return std::numeric_limits<double>::infinity();
    double sse = 0;
    for (long k = 0; k < kRows; ++k) {
      const double t = 0.05 * k;
      r[k] = x(0) * std::exp(-x(1) * t) + x(2) - (2 * std::exp(-0.7 * t) + 0.3);
      sse += r[k] * r[k];
    }
    return sse;
  };
  PemVec x(3), lo(3), hi(3);
  x << 1, 0.1, 0;
  lo << -10, 1e-3, -10;
  hi << 10, 10, 10;
  std::vector<double> work(kRows * (3 + 3));
  const PemResult res = PemMinimize(cost, x, lo, hi, kRows, work.data(), TightPem());
  std::printf("exponential: %d evaluations, %d iterations, cost %.3g\n", res.evals,
              res.iterations, res.cost);
  EXPECT_NEAR(x(0), 2.0, 1e-6);
  EXPECT_NEAR(x(1), 0.7, 1e-6);
  EXPECT_NEAR(x(2), 0.3, 1e-6);
  EXPECT_LT(res.cost, 1e-12);
  EXPECT_LT(res.evals, 600);
}

TEST(Pem, ConvergesOnRosenbrocksValley) {
  // r = (10 (x2 - x1^2), 1 - x1) from (-1.2, 1): the curved valley to (1, 1).
  const auto cost = [](const PemVec& x, double* r) {
    r[0] = 10 * (x(1) - x(0) * x(0));
    r[1] = 1 - x(0);
    return r[0] * r[0] + r[1] * r[1];
  };
  PemVec x(2), lo(2), hi(2);
  x << -1.2, 1;
  lo << -5, -5;
  hi << 5, 5;
  std::vector<double> work(2 * (3 + 2));
  const PemResult res = PemMinimize(cost, x, lo, hi, 2, work.data(), TightPem());
  std::printf("Rosenbrock: %d evaluations, cost %.3g\n", res.evals, res.cost);
  EXPECT_NEAR(x(0), 1.0, 1e-5);
  EXPECT_NEAR(x(1), 1.0, 1e-5);
}

TEST(Pem, StopsOnTheActiveBoundAtTheConstrainedOptimum) {
  // r = (x1 - 3, x2 - 1, x1 + x2 - 5): free optimum (10/3, 4/3); with x1 <= 2 the optimum is
  // (2, 2), cost 3, where the gradient in x1 (-4) points out of the box.
  const auto cost = [](const PemVec& x, double* r) {
    r[0] = x(0) - 3;
    r[1] = x(1) - 1;
    r[2] = x(0) + x(1) - 5;
    return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  };
  PemVec x(2), lo(2), hi(2);
  x << 0, 0;
  lo << -10, -10;
  hi << 10, 10;
  std::vector<double> work(3 * (3 + 2));
  PemResult res = PemMinimize(cost, x, lo, hi, 3, work.data(), TightPem());
  EXPECT_NEAR(x(0), 10.0 / 3, 1e-6);
  EXPECT_NEAR(x(1), 4.0 / 3, 1e-6);
  x << 0, 0;
  hi(0) = 2;
  res = PemMinimize(cost, x, lo, hi, 3, work.data(), TightPem());
  EXPECT_EQ(x(0), 2.0);
  EXPECT_NEAR(x(1), 2.0, 1e-6);
  EXPECT_NEAR(res.cost, 3.0, 1e-9);
}

}  // namespace
}  // namespace ahc
