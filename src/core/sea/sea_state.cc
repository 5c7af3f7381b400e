#include "core/sea/sea_state.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>

#include "core/sea/spectrum.h"

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr ParamSpec kSeaSpecs[] = {
    Choice("kind", "regular", "regular|irregular|file",
           "regular sine, irregular (sea.spectrum) through the heave RAO, or a t,z file"),
    Choice("spectrum", "jonswap", "jonswap|torsethaugen|ochi_hubble",
           "irregular: jonswap (plus a swell_* JONSWAP system), torsethaugen (the two-peak wind "
           "sea and swell of hs and tp, DNV-RP-C205 3.5.7) or ochi_hubble (two terms: hs, tp, "
           "lambda and swell_hs, swell_tp, swell_lambda, DNV-RP-C205 3.5.6); each system scaled "
           "to m0 = Hs^2 / 16 exactly"),
    Real("amplitude", "m", 0.2, 0.0, 10.0,
         "regular: crane-tip heave amplitude (vessel motion six_dof: the wave amplitude)"),
    Real("period", "s", 8.0, 1.0, 60.0, "regular: heave period"),
    Real("hs", "m", 2.0, 0.0, 20.0, "irregular: significant wave height"),
    Real("tp", "s", 8.0, 2.0, 30.0, "irregular: spectral peak period"),
    Real("gamma", "1", 3.3, 1.0, 10.0, "irregular: JONSWAP peak enhancement"),
    Real("sigma_a", "1", 0.07, 0.01, 0.5, "irregular: JONSWAP width below the peak"),
    Real("sigma_b", "1", 0.09, 0.01, 0.5, "irregular: JONSWAP width above the peak"),
    Integer("seed", 1, 0, 4294967295.0, "irregular: random-phase seed"),
    Integer("components", 400, 1, 20000, "irregular: number of wave components"),
    Real("band_low", "1", 0.5, 0.05, 1.0, "irregular: lowest component frequency / peak"),
    Real("band_high", "1", 5.0, 1.0, 20.0, "irregular: highest component frequency / peak"),
    Real("rao_peak_period", "s", 7.0, 2.0, 30.0, "irregular: period of the heave RAO peak"),
    Real("rao_peak", "1", 1.2, 1.01, 5.0, "irregular: heave RAO peak value"),
    Real("swell_hs", "m", 0.0, 0.0, 20.0,
         "irregular: significant height of a second (swell) system, JONSWAP or Ochi-Hubble's "
         "second term; 0: none"),
    Real("swell_tp", "s", 11.0, 2.0, 30.0, "irregular: peak period of the swell system"),
    Real("swell_gamma", "1", 3.3, 1.0, 10.0,
         "irregular, jonswap: peak enhancement of the swell system"),
    Real("lambda", "1", 1.0, 0.5, 20.0,
         "irregular, ochi_hubble: shape of the first term (1: Bretschneider; larger: narrower)"),
    Real("swell_lambda", "1", 3.0, 0.5, 20.0,
         "irregular, ochi_hubble: shape of the second (swell) term"),
    Real("swell_direction_offset", "deg", 0.0, -180.0, 180.0,
         "irregular: the swell system's direction minus sea.direction, for the six_dof motion "
         "and the water (torsethaugen: the peak of the longer period)"),
    Real("ramp", "s", 10.0, 0.0, 600.0, "start-up ramp time (C2 smootherstep)"),
    Real("direction", "deg", 180.0, 0.0, 360.0,
         "direction the waves travel toward, in the vessel frame, counter-clockwise from the bow "
         "(0 following, 90 beam waves from starboard, 180 head): the six_dof motion's RAOs and "
         "the water's waves"),
    Text("file", "", "file: path of a t,z CSV of crane-tip heave [s, m]"),
    // A vessel's heave stays far inside these; a sea beyond them is a unit or logging error, or
    // not a sea. The upper ends switch the checks off, for a deliberately violent motion.
    Real("max_velocity", "m/s", 10.0, 0.01, 1e12,
         "largest heave rate accepted as plausible: a file's between samples, a regular or "
         "irregular sea's over its start and first periods"),
    Real("max_acceleration", "m/s^2", 20.0, 0.01, 1e15,
         "largest heave acceleration accepted as plausible (a file's second difference; the "
         "start-up included: ramp 0 on a sea that starts moving is a jump)"),
    Real("max_steepness", "1", 1.0 / 7.0, 0.01, 100.0,
         "irregular: largest Hs / lambda_p (lambda_p = g Tp^2 / (2 pi), deep water) accepted: "
         "1/7, the breaking limit; DNV-RP-C205 3.5.5 designs for 1/15 to 1/10"),
};

}  // namespace

std::span<const ParamSpec> SeaStateParams::Specs() { return kSeaSpecs; }

void SeaRamp(double t, double duration, double* r, double* rd, double* rdd) {
  if (duration <= 0.0 || t >= duration) {
    *r = 1.0;
    *rd = *rdd = 0.0;
    return;
  }
  if (t <= 0.0) {
    *r = *rd = *rdd = 0.0;
    return;
  }
  const double s = t / duration;
  *r = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  *rd = 30.0 * s * s * (1.0 - s) * (1.0 - s) / duration;
  *rdd = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (duration * duration);
}


std::vector<const char*> SpectrumUnreadKeys(const std::string& spectrum) {
  if (spectrum == "jonswap") return {"lambda", "swell_lambda"};
  if (spectrum == "torsethaugen") {
    return {"gamma", "swell_hs", "swell_tp", "swell_gamma", "lambda", "swell_lambda"};
  }
  if (spectrum == "ochi_hubble") return {"gamma", "sigma_a", "sigma_b", "swell_gamma"};
  return {};
}

std::string SeaKeyKind(const std::string& key) {
  if (key == "amplitude" || key == "period") return "regular";
  if (key == "file") return "file";
  for (const char* k : {"hs", "tp", "gamma", "sigma_a", "sigma_b", "seed", "components",
                        "band_low", "band_high", "rao_peak_period", "rao_peak", "swell_hs",
                        "swell_tp", "swell_gamma", "max_steepness", "spectrum", "lambda",
                        "swell_lambda", "swell_direction_offset"}) {
    if (key == k) return "irregular";
  }
  return "";
}

void CheckSteepness(const std::string& prefix, const char* hs_key, double hs, const char* tp_key,
                    double tp, double max_steepness) {
  const double wavelength = kStandardGravity * tp * tp / (2.0 * kPi);
  if (hs / wavelength <= max_steepness) return;
  FailConfig(prefix + hs_key + " = " + FormatNumber(hs) + " m with " + prefix + tp_key + " = " +
             FormatNumber(tp) + " s: steepness Hs / lambda_p = " + FormatFigure(hs / wavelength) +
             " (lambda_p = g Tp^2 / 2 pi = " + FormatFigure(wavelength) + " m) is past " +
             prefix + "max_steepness = " + FormatFigure(max_steepness) + ": such a sea breaks "
             "(at most Hs " + FormatFigure(max_steepness * wavelength) + " m at this Tp); raise "
             "the bound if you mean it");
}

namespace {

// The keys a spectrum does not read, refused where given.
void RejectOtherSpectrumKeys(const ParamSet& set) {
  const std::string& spectrum = set.Text("spectrum");
  for (const char* key : SpectrumUnreadKeys(spectrum)) {
    if (!set.IsSet(key)) continue;
    FailConfig(set.prefix() + key + " = " + set.ValueText(key) + ": not a key of " +
               set.prefix() + "spectrum = " + spectrum + (spectrum == "torsethaugen"
               ? " (its two peaks and their gamma follow from hs and tp, DNV-RP-C205 3.5.7)"
               : "") + "; leave it out, or give the spectrum it belongs to");
  }
}

}  // namespace

SeaStateParams SeaStateParams::From(const ParamSet& set) {
  SeaStateParams p;
  const std::string& kind = set.Text("kind");
  p.kind = kind == "regular" ? Kind::kRegular : kind == "irregular" ? Kind::kIrregular : Kind::kFile;
  const std::string& spectrum = set.Text("spectrum");
  p.spectrum = spectrum == "jonswap"        ? Spectrum::kJonswap
               : spectrum == "torsethaugen" ? Spectrum::kTorsethaugen
                                            : Spectrum::kOchiHubble;
  if (p.kind == Kind::kIrregular) RejectOtherSpectrumKeys(set);
  p.amplitude = set.Real("amplitude");
  p.period = set.Real("period");
  p.hs = set.Real("hs");
  p.tp = set.Real("tp");
  p.gamma = set.Real("gamma");
  p.sigma_a = set.Real("sigma_a");
  p.sigma_b = set.Real("sigma_b");
  p.seed = static_cast<uint64_t>(set.Integer("seed"));
  p.components = static_cast<int>(set.Integer("components"));
  p.band_low = set.Real("band_low");
  p.band_high = set.Real("band_high");
  p.rao_peak_period = set.Real("rao_peak_period");
  p.rao_peak = set.Real("rao_peak");
  p.swell_hs = set.Real("swell_hs");
  p.swell_tp = set.Real("swell_tp");
  p.swell_gamma = set.Real("swell_gamma");
  p.lambda = set.Real("lambda");
  p.swell_lambda = set.Real("swell_lambda");
  p.swell_direction_offset = set.Real("swell_direction_offset") * kPi / 180.0;
  p.ramp = set.Real("ramp");
  p.direction = set.Real("direction") * kPi / 180.0;
  p.file = set.Text("file");
  p.max_velocity = set.Real("max_velocity");
  p.max_acceleration = set.Real("max_acceleration");
  p.max_steepness = set.Real("max_steepness");
  if (p.kind == Kind::kFile && p.file.empty()) {
    FailConfig(set.prefix() + "file = \"\": kind is file, so a path to a t,z CSV is required");
  }
  if (p.band_high <= p.band_low) {
    FailConfig(set.prefix() + "band_high = " + FormatNumber(p.band_high) +
               ": must exceed band_low = " + FormatNumber(p.band_low));
  }
  if (p.kind == Kind::kIrregular) {
    CheckSteepness(set.prefix(), "hs", p.hs, "tp", p.tp, p.max_steepness);
    if (p.spectrum != Spectrum::kTorsethaugen) {
      CheckSteepness(set.prefix(), "swell_hs", p.swell_hs, "swell_tp", p.swell_tp,
                     p.max_steepness);
    }
  }
  return p;
}

std::vector<WaveSystemParams> SeaStateParams::Systems() const {
  std::vector<WaveSystemParams> systems;
  if (kind != Kind::kIrregular) return systems;
  WaveSystemParams first, swell;
  first.sigma_a = swell.sigma_a = sigma_a;
  first.sigma_b = swell.sigma_b = sigma_b;
  swell.direction_offset = swell_direction_offset;
  switch (spectrum) {
    case Spectrum::kJonswap:
      first.hs = hs, first.tp = tp, first.gamma = gamma;
      swell.hs = swell_hs, swell.tp = swell_tp, swell.gamma = swell_gamma;
      break;
    case Spectrum::kTorsethaugen: {
      const auto peaks = TorsethaugenPeaks(hs, tp);
      first = peaks[0];
      swell = peaks[1];
      // The swell is the peak of the longer period.
      (first.tp > swell.tp ? first : swell).direction_offset = swell_direction_offset;
      break;
    }
    case Spectrum::kOchiHubble:
      first.form = swell.form = WaveSystemParams::Form::kOchiHubble;
      first.hs = hs, first.tp = tp, first.lambda = lambda;
      swell.hs = swell_hs, swell.tp = swell_tp, swell.lambda = swell_lambda;
      break;
  }
  for (const WaveSystemParams& s : {first, swell}) {
    if (s.hs > 0.0) systems.push_back(s);
  }
  return systems;
}

HeaveRecord HeaveRecord::Read(const std::string& path, const std::string& what) {
  std::ifstream in = OpenInputFile(path, what, kMaxRecordBytes);
  return Parse(in, path, what);
}

HeaveRecord HeaveRecord::Parse(std::istream& in, const std::string& path,
                               const std::string& what) {
  HeaveRecord rec;
  std::string line;
  int number = 0;
  bool header_seen = false;
  while (NextCsvLine(in, &line, &number)) {
    if (!header_seen) {
      header_seen = true;
      if (WithoutBlanks(line) != "t,z") {
        FailConfig(what + " \"" + path + "\" line " + std::to_string(number) + ": header \"" +
                   line + "\"; expected \"t,z\"");
      }
      continue;
    }
    const size_t comma = line.find(',');
    double t, z;
    if (comma == std::string::npos || !ParseReal(line.substr(0, comma), &t) ||
        !ParseReal(line.substr(comma + 1), &z)) {
      FailConfig(what + " \"" + path + "\" line " + std::to_string(number) + ": \"" + line +
                 "\" is not two numbers t,z");
    }
    if (!rec.t.empty() && !(t > rec.t.back())) {
      FailConfig(what + " \"" + path + "\" line " + std::to_string(number) + ": t = " +
                 FormatNumber(t) + " does not increase (previous " + FormatNumber(rec.t.back()) +
                 ")");
    }
    rec.t.push_back(t);
    rec.z.push_back(z);
  }
  if (rec.t.size() < 4) {
    FailConfig(what + " \"" + path + "\": " + std::to_string(rec.t.size()) +
               " samples; at least 4 are needed");
  }
  return rec;
}

void HeaveRecord::CheckPlausible(const std::string& path, const std::string& what,
                                 double max_velocity, double max_acceleration) const {
  const std::string file = what + " \"" + path + "\": ";
  double v_prev = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double v = (z[i] - z[i - 1]) / (t[i] - t[i - 1]);
    if (!(std::abs(v) <= max_velocity)) {
      FailConfig(file + "heave rate " + FormatFigure(v) + " m/s between t = " +
                 FormatFigure(t[i - 1], 8) + " and " + FormatFigure(t[i], 8) + " s (z " +
                 FormatFigure(z[i - 1], 8) + " -> " + FormatFigure(z[i], 8) + " m) exceeds " +
                 what.substr(0, what.find('.') + 1) + "max_velocity = " +
                 FormatNumber(max_velocity) + " m/s: not a vessel's heave (a unit or logging "
                 "error?); raise the bound if the record is right");
    }
    if (i >= 2) {
      const double a = 2.0 * (v - v_prev) / (t[i] - t[i - 2]);
      if (!(std::abs(a) <= max_acceleration)) {
        FailConfig(file + "heave acceleration " + FormatFigure(a) + " m/s^2 around t = " +
                   FormatFigure(t[i - 1], 8) + " s exceeds " + what.substr(0, what.find('.') + 1) +
                   "max_acceleration = " + FormatNumber(max_acceleration) +
                   " m/s^2: not a vessel's heave (a step, spike or noise?); smooth the record "
                   "or raise the bound");
      }
    }
    v_prev = v;
  }
}

SeaState::SeaState(const SeaStateParams& params) : params_(params) {
  switch (params_.kind) {
    case SeaStateParams::Kind::kRegular:
      break;
    case SeaStateParams::Kind::kIrregular: {
      // Equal bins over [band_low, band_high] * omega_p of each wave system, one component per
      // bin at a random frequency inside it: this keeps the record from repeating with period
      // 2 pi / d_omega. The systems draw from one generator, in turn.
      std::mt19937_64 rng(params_.seed);
      const HeaveRao rao(params_.rao_peak_period, params_.rao_peak);
      const std::vector<WaveSystemParams> systems = params_.Systems();
      components_.reserve(params_.components * systems.size());
      for (const WaveSystemParams& sp : systems) {
        const WaveSystem system(sp);
        const double wp = 2.0 * kPi / sp.tp;
        const double lo = params_.band_low * wp, hi = params_.band_high * wp;
        const int n = params_.components;
        const double dw = (hi - lo) / n;
        for (int i = 0; i < n; ++i) {
          const double omega = lo + (i + UnitUniform(rng())) * dw;
          const double phase = 2.0 * kPi * UnitUniform(rng());
          const double a = std::sqrt(2.0 * system.Density(omega) * dw);
          const std::complex<double> h = rao(omega);
          components_.push_back(
              {omega, a, phase, std::abs(h) * a, phase + std::arg(h), sp.direction_offset});
        }
      }
      break;
    }
    case SeaStateParams::Kind::kFile: {
      record_ = HeaveRecord::Read(params_.file, "sea.file");
      record_.CheckPlausible(params_.file, "sea.file", params_.max_velocity,
                             params_.max_acceleration);
      // Natural cubic spline moments (Thomas algorithm on the tridiagonal system).
      const auto& t = record_.t;
      const auto& z = record_.z;
      const size_t n = t.size();
      second_derivative_.assign(n, 0.0);
      std::vector<double> c(n, 0.0), d(n, 0.0);
      for (size_t i = 1; i + 1 < n; ++i) {
        const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
        const double rhs = (z[i + 1] - z[i]) / h1 - (z[i] - z[i - 1]) / h0;
        const double m = b - a * c[i - 1];
        c[i] = cc / m;
        d[i] = (rhs - a * d[i - 1]) / m;
      }
      for (size_t i = n - 2; i >= 1; --i) {
        second_derivative_[i] = d[i] - c[i] * second_derivative_[i + 1];
      }
      break;
    }
  }
}

double SeaState::end_time() const {
  return params_.kind == SeaStateParams::Kind::kFile ? record_.t.back() : INFINITY;
}

HeaveSample SeaState::Spline(double t) const {
  const auto& ts = record_.t;
  const auto& zs = record_.z;
  // Outside the record the heave holds its end value.
  if (t <= ts.front()) return {zs.front(), 0.0, 0.0};
  if (t >= ts.back()) return {zs.back(), 0.0, 0.0};
  const size_t i = std::upper_bound(ts.begin(), ts.end(), t) - ts.begin() - 1;
  const double h = ts[i + 1] - ts[i];
  const double a = (ts[i + 1] - t) / h, b = (t - ts[i]) / h;
  const double m0 = second_derivative_[i], m1 = second_derivative_[i + 1];
  HeaveSample s;
  s.z = a * zs[i] + b * zs[i + 1] + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
  s.zd = (zs[i + 1] - zs[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 +
         (3.0 * b * b - 1.0) / 6.0 * h * m1;
  s.zdd = a * m0 + b * m1;
  return s;
}

HeaveSample SeaState::Raw(double t) const {
  HeaveSample s;
  switch (params_.kind) {
    case SeaStateParams::Kind::kRegular: {
      const double w = 2.0 * kPi / params_.period;
      const double sn = std::sin(w * t), cs = std::cos(w * t);
      s.z = params_.amplitude * sn;
      s.zd = params_.amplitude * w * cs;
      s.zdd = -params_.amplitude * w * w * sn;
      break;
    }
    case SeaStateParams::Kind::kIrregular:
      for (const WaveComponent& c : components_) {
        const double arg = c.omega * t + c.heave_phase;
        const double sn = std::sin(arg), cs = std::cos(arg);
        s.z += c.heave_amplitude * cs;
        s.zd -= c.heave_amplitude * c.omega * sn;
        s.zdd -= c.heave_amplitude * c.omega * c.omega * cs;
      }
      break;
    case SeaStateParams::Kind::kFile:
      s = Spline(t);
      break;
  }
  return s;
}

void SeaState::CheckMotion(double dt) const {
  const HeaveSample start = Heave(0.0);
  const std::string ramp = "sea.ramp = " + FormatNumber(params_.ramp) + " s";
  // From rest at z = 0 to the sea's start in one step dt: the acceleration of that jump.
  const double jump = std::max(2.0 * std::abs(start.z) / (dt * dt), std::abs(start.zd) / dt);
  if (jump > params_.max_acceleration) {
    FailConfig(ramp + ": the sea starts at z = " + FormatFigure(start.z) + " m, z' = " +
               FormatFigure(start.zd) + " m/s, where the vessel rests at z = 0: it would jump "
               "there in one " + FormatNumber(dt) + " s step (" + FormatFigure(jump) +
               " m/s^2, past sea.max_acceleration = " + FormatNumber(params_.max_acceleration) +
               " m/s^2); give a ramp (the default 10 s) or a record that starts at rest");
  }
  // Over the ramp and three peak periods (a file: its first 120 s), 20 samples a period of its
  // fastest component.
  const bool irregular = params_.kind == SeaStateParams::Kind::kIrregular;
  const bool file = params_.kind == SeaStateParams::Kind::kFile;
  double slow = params_.period, fast = params_.period;
  if (irregular) {
    slow = 0.0, fast = INFINITY;
    for (const WaveSystemParams& sp : params_.Systems()) {
      slow = std::max(slow, sp.tp);
      fast = std::min(fast, sp.tp / params_.band_high);
    }
    if (!(slow > 0.0)) slow = fast = params_.tp;  // no system: a calm sea
  }
  const double span = file ? std::min(end_time(), params_.ramp + 120.0)
                           : params_.ramp + 3.0 * slow;
  const int n = file ? 2000 : std::clamp(static_cast<int>(20.0 * span / fast), 100, 2000);
  for (int i = 0; i <= n; ++i) {
    const double t = span * i / n;
    const HeaveSample h = Heave(t);
    const bool too_fast = !(std::abs(h.zd) <= params_.max_velocity);
    if (!too_fast && std::abs(h.zdd) <= params_.max_acceleration) continue;
    FailConfig(std::string("sea: the heave reaches ") +
               (too_fast ? "a rate of " + FormatFigure(h.zd) + " m/s, past sea.max_velocity = " +
                           FormatNumber(params_.max_velocity) + " m/s"
                     : "an acceleration of " + FormatFigure(h.zdd) +
                           " m/s^2, past sea.max_acceleration = " +
                           FormatNumber(params_.max_acceleration) + " m/s^2") +
               ", at t = " + FormatFigure(t) + " s (" + ramp + "): no vessel heaves so; a "
               "longer ramp, a smaller or slower sea, or raise the bound if you mean it");
  }
}

HeaveSample SeaState::Heave(double t) const {
  const HeaveSample raw = Raw(t);
  double r, rd, rdd;
  SeaRamp(t, params_.ramp, &r, &rd, &rdd);
  return {r * raw.z, rd * raw.z + r * raw.zd, rdd * raw.z + 2.0 * rd * raw.zd + r * raw.zdd};
}

std::vector<WaveComponent> SeaState::SurfaceComponents() const {
  switch (params_.kind) {
    case SeaStateParams::Kind::kRegular: {
      // amplitude sin(omega t) = amplitude cos(omega t - pi / 2)
      const double w = 2.0 * kPi / params_.period;
      return {{w, params_.amplitude, -0.5 * kPi, params_.amplitude, -0.5 * kPi}};
    }
    case SeaStateParams::Kind::kIrregular:
      return components_;
    case SeaStateParams::Kind::kFile:
      break;
  }
  return {};
}

double SeaState::WaveElevation(double t) const {
  double eta = 0.0;
  for (const WaveComponent& c : components_) eta += c.amplitude * std::cos(c.omega * t + c.phase);
  return eta;
}

PhasorBank::PhasorBank(std::vector<double> omega, std::vector<double> phase, double dt)
    : omega_(std::move(omega)), phase_(std::move(phase)), dt_(dt) {
  const size_t n = omega_.size();
  c_.resize(n);
  s_.resize(n);
  rc_.resize(n);
  rs_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    rc_[i] = std::cos(omega_[i] * dt);
    rs_[i] = std::sin(omega_[i] * dt);
  }
}

void PhasorBank::Rotate() {
  for (size_t i = 0; i < c_.size(); ++i) {
    const double c = c_[i] * rc_[i] - s_[i] * rs_[i];
    s_[i] = s_[i] * rc_[i] + c_[i] * rs_[i];
    c_[i] = c;
  }
}

void PhasorBank::Seek(long step) {
  if (step == step_) return;
  // Direct at every multiple of kResync, rotated from it otherwise.
  const long base = step - ((step % kResync) + kResync) % kResync;
  if (step == step_ + 1 && step != base) {
    Rotate();
  } else {
    const double ts = base * dt_;
    for (size_t i = 0; i < c_.size(); ++i) {
      const double arg = omega_[i] * ts + phase_[i];
      c_[i] = std::cos(arg);
      s_[i] = std::sin(arg);
    }
    for (long k = base; k < step; ++k) Rotate();
  }
  step_ = step;
}

HeaveStepper::HeaveStepper(const SeaState* sea, double dt)
    : sea_(sea), dt_(dt),
      phasors_(sea->params().kind == SeaStateParams::Kind::kIrregular && dt > 0) {
  if (!phasors_) return;
  std::vector<double> omega, phase;
  for (const WaveComponent& c : sea->components()) {
    omega.push_back(c.omega);
    phase.push_back(c.heave_phase);
  }
  bank_ = PhasorBank(std::move(omega), std::move(phase), dt);
}

HeaveSample HeaveStepper::Sum(double t) const {
  HeaveSample raw;
  const auto& comps = sea_->components();
  const std::vector<double>& c = bank_.c();
  const std::vector<double>& s = bank_.s();
  for (size_t i = 0; i < comps.size(); ++i) {
    const double a = comps[i].heave_amplitude, w = comps[i].omega;
    raw.z += a * c[i];
    raw.zd -= a * w * s[i];
    raw.zdd -= a * w * w * c[i];
  }
  double r, rd, rdd;
  SeaRamp(t, sea_->params().ramp, &r, &rd, &rdd);
  return {r * raw.z, rd * raw.z + r * raw.zd, rdd * raw.z + 2.0 * rd * raw.zd + r * raw.zdd};
}

HeaveSample HeaveStepper::At(double t) {
  if (!phasors_) {
    if (t != exact_t_) {
      last_ = sea_->Heave(t);
      exact_t_ = t;
    }
    return last_;
  }
  const long step = std::lround(t / dt_);
  if (std::abs(t - step * dt_) > 1e-6 * dt_) {
    // Off the step grid (another timestep, an arbitrary time): directly.
    step_ = -2;
    return sea_->Heave(t);
  }
  if (step == step_) return last_;
  bank_.Seek(step);
  step_ = step;
  last_ = Sum(step * dt_);
  return last_;
}

}  // namespace ahc
