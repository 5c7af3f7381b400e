#include "core/spectrum.h"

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
