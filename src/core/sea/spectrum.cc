#include "core/sea/spectrum.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

namespace ahc {

double JonswapDensity(const JonswapParams& p, double omega) {
  if (omega <= 0.0 || p.hs <= 0.0) return 0.0;
  const double wp = 2.0 * std::numbers::pi / p.tp;
  const double ratio = omega / wp;
  const double s_pm =
      5.0 / 16.0 * p.hs * p.hs * std::pow(wp, 4) * std::pow(omega, -5) *
      std::exp(-1.25 * std::pow(ratio, -4));
  const double sigma = omega <= wp ? p.sigma_a : p.sigma_b;
  const double a_gamma = 1.0 - 0.287 * std::log(p.gamma);
  const double peak = std::exp(-0.5 * std::pow((omega - wp) / (sigma * wp), 2));
  return a_gamma * s_pm * std::pow(p.gamma, peak);
}

namespace {

constexpr double kGravity = 9.80665;  // [m/s^2] DNV-RP-C205's g

double TorsethaugenPeakDensity(const WaveSystemParams& p, double omega) {
  const double w = omega * p.tp / (2.0 * std::numbers::pi);
  const double sigma = w <= 1.0 ? p.sigma_a : p.sigma_b;
  const double a_gamma = (1.0 + 1.1 * std::pow(std::log(p.gamma), 1.19)) / p.gamma;
  const double e = p.hs * p.hs * p.tp / (32.0 * std::numbers::pi);
  const double w4 = std::pow(w, -4);
  return e * 3.26 * a_gamma * w4 * std::exp(-w4) *
         std::pow(p.gamma, std::exp(-0.5 * std::pow((w - 1.0) / sigma, 2)));
}

double OchiHubbleDensity(const WaveSystemParams& p, double omega) {
  const double wp = 2.0 * std::numbers::pi / p.tp;
  const double c = (4.0 * p.lambda + 1.0) / 4.0 * std::pow(wp, 4);
  // In logarithms: c^lambda and omega^-(4 lambda + 1) overflow apart for a large lambda.
  const double log_s = std::log(0.25) + p.lambda * std::log(c) - std::lgamma(p.lambda) +
                       2.0 * std::log(p.hs) - (4.0 * p.lambda + 1.0) * std::log(omega) -
                       c * std::pow(omega, -4);
  return std::exp(log_s);
}

}  // namespace

double FormulaDensity(const WaveSystemParams& p, double omega) {
  if (omega <= 0.0 || p.hs <= 0.0) return 0.0;
  switch (p.form) {
    case WaveSystemParams::Form::kJonswap:
      return JonswapDensity({p.hs, p.tp, p.gamma, p.sigma_a, p.sigma_b}, omega);
    case WaveSystemParams::Form::kTorsethaugenPeak:
      return TorsethaugenPeakDensity(p, omega);
    case WaveSystemParams::Form::kOchiHubble:
      return OchiHubbleDensity(p, omega);
  }
  return 0.0;
}

double SpectralMoment0(const WaveSystemParams& p) {
  constexpr int kSteps = 8000;
  const double wp = 2.0 * std::numbers::pi / p.tp;
  const double lo = std::log(0.1), hi = std::log(400.0), du = (hi - lo) / kSteps;
  double m0 = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    const double omega = wp * std::exp(lo + i * du);
    const double f = FormulaDensity(p, omega) * omega;  // d omega = omega du
    m0 += (i == 0 || i == kSteps ? 0.5 : 1.0) * f * du;
  }
  return m0;
}

WaveSystem::WaveSystem(const WaveSystemParams& params) : params_(params), scale_(0.0) {
  if (params_.hs <= 0.0) return;
  const double m0 = SpectralMoment0(params_);
  if (!(m0 > 0.0) || !std::isfinite(m0)) {
    throw std::invalid_argument("WaveSystem: the spectrum has no finite energy");
  }
  scale_ = params_.hs * params_.hs / 16.0 / m0;
}

std::array<WaveSystemParams, 2> TorsethaugenPeaks(double hs, double tp) {
  WaveSystemParams primary, secondary;
  primary.form = secondary.form = WaveSystemParams::Form::kTorsethaugenPeak;
  const double tf = 6.6 * std::cbrt(hs);
  const auto peak_gamma = [](double h, double t) {
    return 35.0 * std::pow(2.0 * std::numbers::pi * h / (kGravity * t * t), 0.857);
  };
  primary.tp = tp;
  if (tp <= tf) {  // wind dominated: eq. 3.5.7.3
    const double tl = 2.0 * std::sqrt(hs);
    const double eps_l = std::clamp((tf - tp) / (tf - tl), 0.0, 1.0);
    const double r_pw = 0.7 + 0.3 * std::exp(-std::pow(eps_l / 0.5, 2));
    primary.hs = r_pw * hs;
    primary.gamma = peak_gamma(primary.hs, tp);
    secondary.hs = std::sqrt(1.0 - r_pw * r_pw) * hs;
    secondary.tp = tf + 2.0;
  } else {  // swell dominated: eq. 3.5.7.4
    const double eps_u = std::clamp((tp - tf) / (25.0 - tf), 0.0, 1.0);
    const double r_ps = 0.6 + 0.4 * std::exp(-std::pow(eps_u / 0.3, 2));
    primary.hs = r_ps * hs;
    primary.gamma = peak_gamma(hs, tf) * (1.0 + 6.0 * eps_u);
    secondary.hs = std::sqrt(1.0 - r_ps * r_ps) * hs;
    secondary.tp = 6.6 * std::cbrt(secondary.hs);
  }
  // gamma below 1 (a gentle sea) would carve a notch at the peak: DNV's form is for gamma >= 1.
  primary.gamma = std::max(1.0, primary.gamma);
  secondary.gamma = 1.0;
  return {primary, secondary};
}

HeaveRao::HeaveRao(double peak_period, double peak) {
  if (!(peak > 1.0) || !(peak_period > 0.0)) {
    throw std::invalid_argument("HeaveRao: needs peak > 1 and peak_period > 0");
  }
  // |H| peak of a 2nd-order system: 1 / (2 zeta sqrt(1 - zeta^2)) at r = sqrt(1 - 2 zeta^2).
  const double zeta2 = 0.5 * (1.0 - std::sqrt(1.0 - 1.0 / (peak * peak)));
  zeta_ = std::sqrt(zeta2);
  omega_n_ = 2.0 * std::numbers::pi / peak_period / std::sqrt(1.0 - 2.0 * zeta2);
}

std::complex<double> HeaveRao::operator()(double omega) const {
  const double r = omega / omega_n_;
  return 1.0 / std::complex<double>(1.0 - r * r, 2.0 * zeta_ * r);
}

Psd WelchPsd(const std::vector<double>& x, double dt, int segment_length) {
  const int n = segment_length;
  if (n < 8 || static_cast<int>(x.size()) < n) {
    throw std::invalid_argument("WelchPsd: record shorter than one segment");
  }
  std::vector<double> window(n);
  double window_power = 0.0;
  for (int i = 0; i < n; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / n);
    window_power += window[i] * window[i];
  }
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= x.size();

  Eigen::FFT<double> fft;
  std::vector<double> segment(n);
  std::vector<std::complex<double>> spectrum;
  Psd psd;
  const int bins = n / 2 + 1;
  psd.density.assign(bins, 0.0);
  psd.frequency.resize(bins);
  for (int k = 0; k < bins; ++k) psd.frequency[k] = k / (n * dt);
  int count = 0;
  for (size_t start = 0; start + n <= x.size(); start += n / 2) {
    for (int i = 0; i < n; ++i) segment[i] = (x[start + i] - mean) * window[i];
    fft.fwd(spectrum, segment);
    for (int k = 0; k < bins; ++k) psd.density[k] += std::norm(spectrum[k]);
    ++count;
  }
  for (int k = 0; k < bins; ++k) {
    const double one_sided = (k == 0 || (n % 2 == 0 && k == n / 2)) ? 1.0 : 2.0;
    psd.density[k] *= one_sided * dt / (window_power * count);
  }
  return psd;
}

double PeakFrequency(const Psd& psd) {
  const auto& s = psd.density;
  const size_t k = std::max_element(s.begin() + 1, s.end()) - s.begin();
  if (k == 0 || k + 1 >= s.size()) return psd.frequency[k];
  const double denom = s[k - 1] - 2.0 * s[k] + s[k + 1];
  const double shift = denom != 0.0 ? 0.5 * (s[k - 1] - s[k + 1]) / denom : 0.0;
  const double df = psd.frequency[1] - psd.frequency[0];
  return psd.frequency[k] + shift * df;
}

}  // namespace ahc
