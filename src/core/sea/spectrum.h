// Wave spectra, the vessel heave RAO, and spectral estimation of records.
#ifndef AHC_CORE_SEA_SPECTRUM_H_
#define AHC_CORE_SEA_SPECTRUM_H_

#include <array>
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

// One wave system of a sea: its spectral form, significant height and peak period.
//   jonswap:     JonswapDensity (above).
//   torsethaugen_peak: one peak of the Torsethaugen two-peak spectrum, DNV-RP-C205 (2021)
//                eq. 3.5.7.1-3.5.7.3 (Torsethaugen and Haver 2004): with w_j = omega Tp / (2 pi),
//                S = H^2 Tp / (32 pi) G0 A_gamma w_j^-4 exp(-w_j^-4) gamma^exp(-(w_j-1)^2/(2 s^2)),
//                G0 = 3.26, A_gamma = (1 + 1.1 ln(gamma)^1.19) / gamma (the 1/(2 pi): per rad/s).
//   ochi_hubble: one term of the Ochi-Hubble six-parameter spectrum (Ochi and Hubble 1976;
//                DNV-RP-C205 3.5.6): with c = (4 lambda + 1) / 4 w_p^4,
//                S = 1/4 c^lambda / Gamma(lambda) H^2 omega^-(4 lambda + 1) exp(-c omega^-4).
struct WaveSystemParams {
  enum class Form { kJonswap, kTorsethaugenPeak, kOchiHubble };
  Form form = Form::kJonswap;
  double hs = 0;           // [m]
  double tp = 0;           // [s]
  double gamma = 1;        // [1] jonswap, torsethaugen_peak
  double sigma_a = 0.07;   // [1] jonswap, torsethaugen_peak
  double sigma_b = 0.09;   // [1]
  double lambda = 1;       // [1] ochi_hubble shape (1: Bretschneider)
  double direction_offset = 0;  // [rad] its waves' direction relative to the sea's
};

// The density [m^2 s/rad] of the published formula, at omega [rad/s].
double FormulaDensity(const WaveSystemParams& p, double omega);

// The zeroth moment of a density over omega in (0, inf) [m^2]: trapezoids on ln(omega / w_p)
// over [0.1, 400] w_p (8000 of them; the formulas' tails beyond hold < 1e-7 of it).
double SpectralMoment0(const WaveSystemParams& p);

// A wave system whose density is the formula's scaled so that its m0 is exactly hs^2 / 16 (Hs is
// 4 sqrt(m0)): the formulas' normalizations are approximations (DNV's A_gamma: JONSWAP's m0 is
// 1.8 % low at gamma 7, a Torsethaugen peak's 3 % high at gamma 2). The scale is kept.
class WaveSystem {
 public:
  explicit WaveSystem(const WaveSystemParams& params);
  double Density(double omega) const { return scale_ * FormulaDensity(params_, omega); }
  double scale() const { return scale_; }
  const WaveSystemParams& params() const { return params_; }

 private:
  WaveSystemParams params_;
  double scale_;
};

// The two peaks of a Torsethaugen sea of significant height hs [m] and peak period tp [s],
// DNV-RP-C205 (2021) 3.5.7.3-3.5.7.4: the primary (at tp) first. T_f = 6.6 hs^(1/3) parts a
// wind-dominated sea (tp <= T_f; the swell at T_f + 2 s) from a swell-dominated one (the wind
// sea at 6.6 H_2^(1/3)).
std::array<WaveSystemParams, 2> TorsethaugenPeaks(double hs, double tp);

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

#endif  // AHC_CORE_SEA_SPECTRUM_H_
