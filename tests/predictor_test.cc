// Heave prediction (issue: MRU and SMOPA): SMOPA against the delayed measurement and an AR model.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/params.h"
#include "core/predictor.h"
#include "core/sea_state.h"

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
  // The identification follows the drift: its lowest mode lies among the frequencies the last
  // window saw (0.125 Hz at the start of the run). PEM may add a mode for the chirp.
  const double f_end = 1.0 / t1, f_window = 1.0 / (t0 + k * (duration - p.window));
  const double f_low = smopa.frequencies().front();
  std::printf("period 8 -> 11 s: SMOPA %.4f, delayed %.4f; modes %zu, lowest %.5f Hz, last window "
              "[%.5f, %.5f] Hz\n", std::sqrt(e / rms), std::sqrt(ed / rms),
              smopa.frequencies().size(), f_low, f_end, f_window);
  EXPECT_LE(std::sqrt(e / rms), 0.05);
  EXPECT_LE(std::sqrt(e / rms), 0.5 * std::sqrt(ed / rms));
  EXPECT_GE(f_low, f_end);
  EXPECT_LE(f_low, f_window);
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

}  // namespace
}  // namespace ahc
