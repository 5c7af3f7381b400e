// Sea state and the crane-tip heave it imposes (design note section 5).
//   regular:   z = amplitude sin(2 pi t / period)                  (crane-tip heave directly)
//   irregular: eta = sum_i a_i cos(omega_i t + phi_i), a_i = sqrt(2 S(omega_i) d_omega) over the
//              sea's wave systems (spectrum.h): one JONSWAP (plus a swell JONSWAP), the two peaks
//              of a Torsethaugen sea, or the two terms of an Ochi-Hubble one,
//              z   = sum_i |H(omega_i)| a_i cos(omega_i t + phi_i + arg H(omega_i))   (RAO)
//   file:      z from a t,z record, natural cubic spline             (crane-tip heave directly)
// Every kind is multiplied by a C2 start-up ramp so the vessel starts at rest.
#ifndef AHC_CORE_SEA_SEA_STATE_H_
#define AHC_CORE_SEA_SEA_STATE_H_

#include <cstdint>
#include <span>
#include <istream>
#include <string>
#include <vector>

#include "core/base/params.h"
#include "core/sea/spectrum.h"

namespace ahc {

inline constexpr double kHeadSea = 3.141592653589793;  // [rad]

struct SeaStateParams {
  enum class Kind { kRegular, kIrregular, kFile };
  enum class Spectrum { kJonswap, kTorsethaugen, kOchiHubble };
  Kind kind = Kind::kRegular;
  Spectrum spectrum = Spectrum::kJonswap;
  double amplitude = 0;  // [m]
  double period = 0;     // [s]
  double hs = 0;         // [m]
  double tp = 0;         // [s]
  double gamma = 0;      // [1]
  double sigma_a = 0;    // [1]
  double sigma_b = 0;    // [1]
  uint64_t seed = 0;
  int components = 0;
  double band_low = 0;   // lowest component frequency / peak frequency [1]
  double band_high = 0;  // highest component frequency / peak frequency [1]
  double rao_peak_period = 0;  // [s]
  double rao_peak = 0;         // [1]
  double swell_hs = 0;         // [m] second JONSWAP system (0: none)
  double swell_tp = 0;         // [s]
  double swell_gamma = 0;      // [1]
  double lambda = 0;           // [1] ochi_hubble: shape of the first term
  double swell_lambda = 0;     // [1] ochi_hubble: shape of the second term
  double swell_direction_offset = 0;  // [rad] the swell system's direction minus `direction`
  double ramp = 0;             // [s]
  double direction = kHeadSea;  // [rad] waves travel toward (vessel frame): RAOs and water
  std::string file;
  double max_velocity = 10;      // [m/s] plausibility of the heave (any kind)
  double max_acceleration = 20;  // [m/s^2]
  double max_steepness = 1.0 / 7.0;  // [1] irregular: Hs / lambda_p

  static std::span<const ParamSpec> Specs();
  static SeaStateParams From(const ParamSet& set);  // also checks cross-parameter rules
  // An irregular sea's wave systems (those of Hs > 0), the spectrum's primary first.
  std::vector<WaveSystemParams> Systems() const;
};

// The kind of sea a sea.* key belongs to ("regular", "irregular" or "file"), "" for a key of every
// kind (kind, ramp, direction, the plausibility bounds).
std::string SeaKeyKind(const std::string& key);

// The irregular sea's keys a spectrum ("jonswap", ...) does not read: a Torsethaugen sea's
// peaks are its hs and tp's (DNV's gamma, its own swell); an Ochi-Hubble term has no gamma or
// sigma; a JONSWAP system no lambda. Refused where given.
std::vector<const char*> SpectrumUnreadKeys(const std::string& spectrum);

// Standard gravity [m/s^2]: the wavelength of a period, for the plausibility checks.
inline constexpr double kStandardGravity = 9.80665;

// Refuses (ConfigError, keys named with `prefix`) a sea of significant height hs [m] at peak
// period tp [s] steeper than max_steepness (Hs / lambda_p, deep-water lambda_p = g Tp^2 / 2 pi).
void CheckSteepness(const std::string& prefix, const char* hs_key, double hs, const char* tp_key,
                    double tp, double max_steepness);

struct HeaveSample {
  double z = 0;    // [m]
  double zd = 0;   // [m/s]
  double zdd = 0;  // [m/s^2]
};

struct WaveComponent {
  double omega;      // [rad/s]
  double amplitude;  // wave amplitude a_i [m]
  double phase;      // [rad]
  double heave_amplitude;  // |H| a_i [m]
  double heave_phase;      // phase + arg H [rad]
  double direction_offset = 0;  // [rad] its direction minus the sea's (a swell's own)
};

// A t,z record; throws ConfigError naming the file, line and value on any malformed row.
struct HeaveRecord {
  std::vector<double> t, z;
  // `what` names the file in errors ("sea.file", "--input").
  static HeaveRecord Read(const std::string& path, const std::string& what);
  // The same from a stream (`path` only names it in errors).
  static HeaveRecord Parse(std::istream& in, const std::string& path, const std::string& what);
  // Refuses a record whose heave rate or acceleration (first and second differences) is beyond
  // the bounds: a step, a spike or a unit error, which would otherwise run as garbage.
  void CheckPlausible(const std::string& path, const std::string& what, double max_velocity,
                      double max_acceleration) const;
};

// Immutable once built: Heave() and WaveElevation() are const and allocate nothing, so one
// SeaState may be shared by threads.
class SeaState {
 public:
  explicit SeaState(const SeaStateParams& params);  // throws ConfigError
  // Refuses (ConfigError) a heave no vessel has, as the vessel gets it from rest at z = 0: its
  // start (z and z' at t = 0 taken up from rest in one step dt [s]: a sea that starts moving
  // with ramp 0 is a jump) and its rate and acceleration over the ramp and the first periods,
  // against max_velocity and max_acceleration. The scene's vessel (ahc.vessel) calls it.
  void CheckMotion(double dt) const;

  HeaveSample Heave(double t) const;  // crane-tip heave, ramp included
  double WaveElevation(double t) const;  // irregular only: elevation at the vessel, no ramp
  // The wave components of the free surface at the vessel (x = 0), before the ramp: irregular,
  // the sea's own; regular, one wave whose elevation is the heave (a heave RAO of 1, the vessel
  // riding the wave); file, none (no elevation is known: still water).
  std::vector<WaveComponent> SurfaceComponents() const;

  const SeaStateParams& params() const { return params_; }
  const std::vector<WaveComponent>& components() const { return components_; }
  // Time span covered by a file record ([0, inf) for the other kinds).
  double end_time() const;

 private:
  HeaveSample Raw(double t) const;
  HeaveSample Spline(double t) const;

  SeaStateParams params_;
  std::vector<WaveComponent> components_;
  HeaveRecord record_;
  std::vector<double> second_derivative_;  // spline moments at the knots
};

// Phasors e^{i(omega_k step dt + phase_k)} of a set of components at a fixed dt, for one user:
// advanced by the precomputed e^{i omega_k dt} from one step to the next, and evaluated directly
// at every multiple of kResync steps. The phasors at step k are those evaluated at the multiple
// below k rotated on to k, a function of k alone: a copied or reset mjData (which builds its
// own) and a jump (which replays from the multiple) give the values a straight run does.
// Rounding grows by about 1e-16 per rotation.
class PhasorBank {
 public:
  static constexpr int kResync = 1000;
  PhasorBank() = default;
  PhasorBank(std::vector<double> omega, std::vector<double> phase, double dt);
  void Seek(long step);  // c()[k], s()[k] = cos, sin at that step
  const std::vector<double>& c() const { return c_; }
  const std::vector<double>& s() const { return s_; }

 private:
  void Rotate();
  std::vector<double> omega_, phase_;
  double dt_ = 0;
  std::vector<double> c_, s_, rc_, rs_;  // cos, sin of each phase; of its rotation per step
  long step_ = -2;  // the step the phasors hold (-2: none)
};

// The heave of a sea state stepped at a fixed dt, for one user (one mjData): an irregular sea's
// components as a PhasorBank (above). Steps are round(t / dt), so a time whose last bits differ
// (d->time set from the step index, or advanced by MuJoCo) asks for the same step. The heave
// stays within 1e-11 m of SeaState::Heave (tests/water_test.cc: 9e-12 m over 3 h at 1 ms, Hs
// 8 m). Other kinds: SeaState::Heave, memoized on the exact time. A time off the step grid is
// evaluated directly.
class HeaveStepper {
 public:
  static constexpr int kResync = PhasorBank::kResync;
  HeaveStepper(const SeaState* sea, double dt);
  HeaveSample At(double t);
  double dt() const { return dt_; }

 private:
  HeaveSample Sum(double t) const;  // from the phasors, the ramp at t
  const SeaState* sea_;
  double dt_;
  bool phasors_;
  PhasorBank bank_;
  long step_ = -2;  // the step last_ holds (-2: none)
  double exact_t_ = -1;  // other kinds: the memo's time
  HeaveSample last_;
};

// The C2 smootherstep start-up ramp r(t) of duration T (r(0) = r'(0) = r''(0) = 0, r = 1 for
// t >= T) and its derivatives: the heave and the waves start from rest with it.
void SeaRamp(double t, double duration, double* r, double* rd, double* rdd);

// Uniform double in [0, 1) from a 64-bit draw, the same on every platform (std's distributions
// are implementation-defined).
inline double UnitUniform(uint64_t bits) { return (bits >> 11) * 0x1.0p-53; }

}  // namespace ahc

namespace ahc {
// Feed-forward force on the vessel's heave joint [N] that gives its subtree (mass [kg]) the
// prescribed acceleration zdd [m/s^2] against gravity g [m/s^2, positive].
inline double HeaveDriveForce(double mass, double gravity, double zdd) {
  return mass * (gravity + zdd);
}
}  // namespace ahc

#endif  // AHC_CORE_SEA_SEA_STATE_H_
