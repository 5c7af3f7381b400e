// Wave spectra, the vessel heave RAO, and spectral estimation of records.
#ifndef AHC_CORE_SPECTRUM_H_
#define AHC_CORE_SPECTRUM_H_

#include <complex>
#include <vector>

namespace ahc {

// JONSWAP spectrum S(omega) [m^2 s/rad], DNV-RP-C205 (2021) eq. 3.5.5.1-3.5.5.4:
//   S_J = A_g * S_PM * gamma^exp(-0.5 ((omega - omega_p) / (sigma omega_p))^2),
//   S_PM = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4),  A_g = 1 - 0.287 ln(gamma),
// sigma = sigma_a for omega <= omega_p, sigma_b above.
struct JonswapParams {
  double hs;       // significant wave height [m]
  double tp;       // peak period [s]
  double gamma;    // peak enhancement [1]
  double sigma_a;  // spectral width below the peak [1]
  double sigma_b;  // spectral width above the peak [1]
};
double JonswapDensity(const JonswapParams& p, double omega);

// Heave RAO of the vessel (crane-tip heave per unit wave amplitude): a second-order fit,
//   H(omega) = 1 / (1 - r^2 + 2 i zeta r),  r = omega / omega_n,
// which is 1 for long waves, has its peak |H| = peak at peak_period and falls as (omega_n/omega)^2
// for short waves. Defaults (peak 1.2 at 7 s) fit a typical 80 m platform supply vessel in beam
// seas. zeta and omega_n follow from (peak_period, peak).
class HeaveRao {
 public:
  HeaveRao(double peak_period, double peak);  // peak > 1
  std::complex<double> operator()(double omega) const;
  double zeta() const { return zeta_; }
  double omega_n() const { return omega_n_; }

 private:
  double zeta_;
  double omega_n_;
};

// One-sided power spectral density of a uniformly sampled record by Welch's method (Hann window,
// 50% overlap), with Eigen's FFT. frequency[k] in Hz, density[k] in unit^2/Hz.
struct Psd {
  std::vector<double> frequency;
  std::vector<double> density;
};
Psd WelchPsd(const std::vector<double>& x, double dt, int segment_length);

// Frequency [Hz] of the PSD maximum, refined by a parabola through the three bins around it.
double PeakFrequency(const Psd& psd);

}  // namespace ahc

#endif  // AHC_CORE_SPECTRUM_H_
