#include "core/sea/water.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/sea/sea_state.h"

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr ParamSpec kWaterSpecs[] = {
    Real("density", "kg/m^3", 1025.0, 900.0, 1100.0, "sea water density rho"),
    Real("water_depth", "m", 0.0, 0.0, 12000.0,
         "water depth h for the wave kinematics (0: deep water)"),
    Real("current_speed", "m/s", 0.0, 0.0, 5.0,
         "steady current at the surface (0: none), on the payload's and the rope's drag"),
    Real("current_direction", "deg", 0.0, 0.0, 360.0,
         "direction the current flows toward, vessel frame as sea.direction (0: toward the bow)"),
    Choice("current_profile", "uniform", "uniform|linear|power",
           "the current with depth, to the seabed (linear and power need water_depth > 0): "
           "uniform; linear U0 (1 + z/h); power U0 ((h + z)/h)^current_exponent (DNV-RP-C205 "
           "4.1.4)"),
    Real("current_exponent", "1", 1.0 / 7.0, 0.01, 1.0,
         "current_profile power: the exponent (1/7 for a tidal current)"),
};

}  // namespace

std::span<const ParamSpec> WaterParams::Specs() { return kWaterSpecs; }

WaterParams WaterParams::From(const ParamSet& s) {
  WaterParams p;
  p.density = s.Real("density");
  p.depth = s.Real("water_depth");
  p.current_speed = s.Real("current_speed");
  p.current_direction = s.Real("current_direction") * kPi / 180.0;
  const std::string& profile = s.Text("current_profile");
  p.current_profile = profile == "linear"  ? WaterCurrent::Profile::kLinear
                      : profile == "power" ? WaterCurrent::Profile::kPower
                                           : WaterCurrent::Profile::kUniform;
  p.current_exponent = s.Real("current_exponent");
  if (p.current_profile != WaterCurrent::Profile::kUniform && p.depth <= 0) {
    FailConfig(s.prefix() + "current_profile = " + profile + ": runs to the seabed, so needs " +
               s.prefix() + "water_depth > 0 (now 0: deep water); give the depth, or uniform");
  }
  return p;
}

WaterCurrent WaterParams::Current(double heading, double ramp) const {
  WaterCurrent c;
  c.speed = current_speed;
  c.direction = heading + current_direction;
  c.profile = current_profile;
  c.exponent = current_exponent;
  c.depth = depth;
  c.ramp = ramp;
  return c;
}

void WaterCurrent::At(double z, double t, double* u, double* v) const {
  *u = *v = 0;
  if (speed <= 0) return;
  const double zc = std::min(z, 0.0);
  double factor = 1;
  if (profile != Profile::kUniform) {
    const double above = std::clamp((depth + zc) / depth, 0.0, 1.0);  // 0 at the seabed
    factor = profile == Profile::kLinear ? above : std::pow(above, exponent);
  }
  double r, rd, rdd;
  SeaRamp(t, ramp, &r, &rd, &rdd);
  *u = r * factor * speed * std::cos(direction);
  *v = r * factor * speed * std::sin(direction);
}

double WaveNumber(double omega, double depth, double g) {
  const double deep = omega * omega / g;
  if (depth <= 0) return deep;
  // Newton on f(k) = g k tanh(k h) - omega^2 from the larger of the deep and shallow roots (f is
  // increasing and concave there, so Newton converges monotonically).
  double k = std::max(deep, omega / std::sqrt(g * depth));
  for (int i = 0; i < 50; ++i) {
    const double t = std::tanh(k * depth);
    const double f = g * k * t - omega * omega;
    const double df = g * t + g * k * depth * (1 - t * t);
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

WaterKinematics AiryKinematics(std::span<const WaveComponent> components, double depth, double g,
                               double x, double z, double t) {
  WaterKinematics out;
  const double zc = std::min(z, 0.0);
  for (const WaveComponent& c : components) {
    const double k = WaveNumber(c.omega, depth, g);
    const double theta = c.omega * t - k * x + c.phase;
    const double cs = std::cos(theta), sn = std::sin(theta);
    double horizontal, vertical;  // depth factors of u and w
    if (depth <= 0) {
      horizontal = vertical = std::exp(k * zc);
    } else {
      // cosh(k(z+h))/sinh(kh) and sinh(k(z+h))/sinh(kh), written to stay finite for large kh.
      const double e = std::exp(k * zc), f = std::exp(-k * (zc + 2 * depth));
      const double denom = 1 - std::exp(-2 * k * depth);
      horizontal = (e + f) / denom;
      vertical = (e - f) / denom;
    }
    const double wa = c.omega * c.amplitude;
    out.eta += c.amplitude * cs;
    out.u += wa * horizontal * cs;
    out.w += -wa * vertical * sn;
    out.u_dot += -wa * c.omega * horizontal * sn;
    out.w_dot += -wa * c.omega * vertical * cs;
  }
  return out;
}

WaveField::WaveField(std::span<const WaveComponent> components, double depth, double g,
                     double ramp, const WaveFrame& frame)
    : depth_(depth), ramp_(ramp), direction_(frame.direction), x_ref_(frame.x), y_ref_(frame.y) {
  waves_.reserve(components.size());
  for (const WaveComponent& c : components) {
    if (c.amplitude == 0) continue;
    const double beta = frame.direction + c.direction_offset;
    waves_.push_back({WaveNumber(c.omega, depth, g), c.omega, c.amplitude, c.phase,
                      std::cos(beta), std::sin(beta)});
    amplitude_sum_ += std::abs(c.amplitude);
  }
  std::stable_sort(waves_.begin(), waves_.end(),
                   [](const Wave& a, const Wave& b) { return a.k < b.k; });
}

const WaveField::Phases& WaveField::Prepare(double x0, double y0, double t, Phases* out) const {
  if (out->ready && out->x0 == x0 && out->y0 == y0 && out->t == t &&
      out->c.size() == waves_.size()) {
    return *out;
  }
  out->x0 = x0;
  out->y0 = y0;
  out->t = t;
  out->ready = true;
  out->c.resize(waves_.size());
  out->s.resize(waves_.size());
  double rdd;
  SeaRamp(t, ramp_, &out->r, &out->rd, &rdd);
  for (size_t i = 0; i < waves_.size(); ++i) {
    const Wave& c = waves_[i];
    const double theta = c.omega * t - c.k * Along(c, x0 - x_ref_, y0 - y_ref_) + c.phase;
    out->c[i] = std::cos(theta);
    out->s[i] = std::sin(theta);
  }
  return *out;
}

namespace {

// cos and sin of a = k (x - x0): by their series where |a| < 0.05 (error below 1e-12).
inline void Shift(double a, double* ca, double* sa) {
  if (std::abs(a) < 0.05) {
    const double a2 = a * a;
    *ca = 1 - a2 * (0.5 - a2 / 24);
    *sa = a * (1 - a2 * (1.0 / 6 - a2 / 120));
  } else {
    *ca = std::cos(a);
    *sa = std::sin(a);
  }
}

}  // namespace

double WaveField::Elevation(const Phases& ph, double x, double y) const {
  if (waves_.empty() || (ph.r == 0 && ph.rd == 0)) return 0.0;
  const double dx = x - ph.x0, dy = y - ph.y0;
  double eta = 0;
  for (size_t i = 0; i < waves_.size(); ++i) {
    double ca, sa;
    Shift(waves_[i].k * Along(waves_[i], dx, dy), &ca, &sa);
    eta += waves_[i].amplitude * (ph.c[i] * ca + ph.s[i] * sa);
  }
  return ph.r * eta;
}

WaterKinematics WaveField::At(const Phases& ph, double x, double y, double z) const {
  WaterKinematics out;
  if (waves_.empty() || (ph.r == 0 && ph.rd == 0)) return out;
  const double zc = std::min(z, 0.0);
  const double k_max = zc < 0 ? 7.6 / -zc : INFINITY;
  const double dx = x - ph.x0, dy = y - ph.y0;
  double eta = 0, u = 0, v = 0, w = 0, ud = 0, vd = 0, wd = 0;
  for (size_t i = 0; i < waves_.size(); ++i) {
    const Wave& c = waves_[i];
    double ca, sa;
    Shift(c.k * Along(c, dx, dy), &ca, &sa);
    // theta = theta0 - k . dp
    const double cs = ph.c[i] * ca + ph.s[i] * sa, sn = ph.s[i] * ca - ph.c[i] * sa;
    eta += c.amplitude * cs;
    if (c.k > k_max) continue;  // decayed below 1e-3 here (the elevation still counts)
    double horizontal, vertical;
    if (depth_ <= 0) {
      horizontal = vertical = std::exp(c.k * zc);
    } else {
      const double e = std::exp(c.k * zc), f = std::exp(-c.k * (zc + 2 * depth_));
      const double denom = 1 - std::exp(-2 * c.k * depth_);
      horizontal = (e + f) / denom;
      vertical = (e - f) / denom;
    }
    const double wa = c.omega * c.amplitude;
    const double along = wa * horizontal * cs, along_dot = -wa * c.omega * horizontal * sn;
    u += c.cx * along;
    v += c.cy * along;
    w += -wa * vertical * sn;
    ud += c.cx * along_dot;
    vd += c.cy * along_dot;
    wd += -wa * c.omega * vertical * cs;
  }
  const double r = ph.r, rd = ph.rd;
  out.eta = r * eta;
  out.u = r * u;
  out.v = r * v;
  out.w = r * w;
  out.u_dot = r * ud + rd * u;
  out.v_dot = r * vd + rd * v;
  out.w_dot = r * wd + rd * w;
  return out;
}

WaterKinematics WaveField::At(double x, double y, double z, double t) const {
  Phases ph;
  return At(Prepare(x, y, t, &ph), x, y, z);
}

double WaveField::Elevation(double x, double y, double t) const {
  Phases ph;
  return Elevation(Prepare(x, y, t, &ph), x, y);
}

}  // namespace ahc
