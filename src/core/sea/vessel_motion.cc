#include "core/sea/vessel_motion.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

constexpr ParamSpec kMotionSpecs[] = {
    Choice("motion", "heave", "heave|six_dof",
           "heave: the vessel only heaves (the sea's heave at the crane tip); six_dof: surge, "
           "sway, heave, roll, pitch and yaw from the RAO table (needs a free joint)"),
    Text("rao_file", "",
         "six_dof: displacement-RAO table, CSV (plugin/README.md, \"RAO tables\"), relative to the "
         "model's folder"),
    // A ship's displacement RAOs stay well inside these (heave near 1 m/m for long waves, roll
    // some deg/m at its resonance); a table beyond them is a unit error or not a ship.
    Real("rao_max_translation", "m/m", 5.0, 0.1, 100.0,
         "six_dof: largest surge, sway or heave RAO amplitude accepted as plausible"),
    Real("rao_max_rotation", "deg/m", 30.0, 0.1, 100.0,
         "six_dof: largest roll, pitch or yaw RAO amplitude accepted as plausible"),
};

constexpr ParamSpec kRemoteSpecs[] = {
    Choice("remote_heave", "on", "on|off",
           "six-DOF vessel: on, the crane tip's heave from the measured heave, roll and pitch and "
           "the nominal lever arm (exact form, src/core/sea/vessel_motion.h); off, the heave where it "
           "is measured (the vessel's origin, or the MRU) taken as the crane tip's"),
    Real("mru_x", "m", 0.0, -500.0, 500.0,
         "six-DOF vessel: the MRU's mounting point, vessel frame x (must lie inside a geom of the "
         "vessel's body)"),
    Real("mru_y", "m", 0.0, -500.0, 500.0, "the MRU's mounting point, vessel frame y"),
    Real("mru_z", "m", 0.0, -500.0, 500.0, "the MRU's mounting point, vessel frame z"),
    Real("mru_angle_noise", "rad", 0.0, 0.0, 0.1,
         "white noise (standard deviation) on the MRU's roll and pitch"),
    Real("lever_arm_error_x", "m", 0.0, -100.0, 100.0,
         "error of the controller's nominal crane-tip position (x), a mismatch case"),
    Real("lever_arm_error_y", "m", 0.0, -100.0, 100.0, "the same, y"),
    Real("lever_arm_error_z", "m", 0.0, -100.0, 100.0, "the same, z"),
};

constexpr const char* kDofNames[kDofs] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

std::string Header() {
  std::string h = "period,direction";
  for (const char* d : kDofNames) h += std::string(",") + d + "_amp," + d + "_phase";
  return h;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

std::span<const ParamSpec> VesselMotionParams::Specs() { return kMotionSpecs; }

VesselMotionParams VesselMotionParams::From(const ParamSet& set) {
  VesselMotionParams p;
  p.motion = set.Text("motion") == "six_dof" ? Motion::kSixDof : Motion::kHeave;
  p.rao_file = set.Text("rao_file");
  p.rao_max_translation = set.Real("rao_max_translation");
  p.rao_max_rotation = set.Real("rao_max_rotation");
  if (p.motion == Motion::kSixDof && p.rao_file.empty()) {
    FailConfig(set.prefix() + "rao_file = \"\": motion is six_dof, so an RAO table is required "
               "(the supply vessel's: models/rao/supply_vessel.csv)");
  }
  return p;
}

std::span<const ParamSpec> RemoteHeaveParams::Specs() { return kRemoteSpecs; }

RemoteHeaveParams RemoteHeaveParams::From(const ParamSet& set) {
  RemoteHeaveParams p;
  p.remote = set.Text("remote_heave") == "on";
  p.mru_position = {set.Real("mru_x"), set.Real("mru_y"), set.Real("mru_z")};
  p.angle_noise = set.Real("mru_angle_noise");
  p.lever_error = {set.Real("lever_arm_error_x"), set.Real("lever_arm_error_y"),
                   set.Real("lever_arm_error_z")};
  return p;
}

RaoTable RaoTable::Read(const std::string& path, const std::string& what) {
  std::ifstream in = OpenInputFile(path, what, kMaxScenarioBytes);
  return Parse(in, path, what);
}

RaoTable RaoTable::Parse(std::istream& in, const std::string& path, const std::string& what) {
  const std::string file = what + " \"" + path + "\"";
  const std::string header = Header();
  std::map<std::pair<double, double>, Rao6> rows;  // (period, direction deg)
  std::string line;
  int number = 0;
  bool header_seen = false;
  while (NextCsvLine(in, &line, &number)) {
    const std::string at = file + " line " + std::to_string(number) + ": ";
    if (!header_seen) {
      header_seen = true;
      if (WithoutBlanks(line) != header) {
        FailConfig(at + "header \"" + line + "\"; expected \"" + header + "\"");
      }
      continue;
    }
    const std::vector<std::string> fields = SplitCommas(line);
    if (fields.size() != 2 + 2 * kDofs) {
      FailConfig(at + std::to_string(fields.size()) + " fields; expected " +
                 std::to_string(2 + 2 * kDofs) + " (" + header + ")");
    }
    double v[2 + 2 * kDofs];
    for (size_t k = 0; k < fields.size(); ++k) {
      const std::string name =
          k == 0 ? "period" : k == 1 ? "direction"
                            : std::string(kDofNames[(k - 2) / 2]) + ((k % 2) ? "_phase" : "_amp");
      if (!ParseReal(fields[k], &v[k])) {
        FailConfig(at + name + " = \"" + fields[k] + "\": " + WhyNotReal(fields[k]));
      }
      auto range = [&](double lo, double hi, bool hi_open, const char* unit) {
        if (v[k] >= lo && (hi_open ? v[k] < hi : v[k] <= hi)) return;
        FailConfig(at + name + " = " + FormatNumber(v[k]) + " " + unit +
                   ": out of range; allowed: [" + FormatNumber(lo) + ", " + FormatNumber(hi) +
                   (hi_open ? ")" : "]") + " " + unit);
      };
      if (k == 0) range(0.1, 1000, false, "s");
      else if (k == 1) range(0, 360, true, "deg");
      else if (k % 2 == 0) range(0, 100, false, (k - 2) / 2 < 3 ? "m/m" : "deg/m");
      else range(-360, 360, false, "deg");
    }
    Rao6 r;
    for (int j = 0; j < kDofs; ++j) {
      const double amp = v[2 + 2 * j] * (j < 3 ? 1.0 : kDeg);
      r[j] = std::polar(amp, -v[3 + 2 * j] * kDeg);
    }
    if (!rows.emplace(std::make_pair(v[0], v[1]), r).second) {
      FailConfig(at + "period " + FormatNumber(v[0]) + " s, direction " + FormatNumber(v[1]) +
                 " deg given twice");
    }
  }
  if (!header_seen) FailConfig(file + ": no header; expected \"" + header + "\"");
  RaoTable t;
  std::vector<double> dirs_deg;
  for (const auto& [key, r] : rows) {
    if (t.periods_.empty() || t.periods_.back() != key.first) t.periods_.push_back(key.first);
    if (std::find(dirs_deg.begin(), dirs_deg.end(), key.second) == dirs_deg.end()) {
      dirs_deg.push_back(key.second);
    }
  }
  std::sort(dirs_deg.begin(), dirs_deg.end());
  if (t.periods_.size() < 2) {
    FailConfig(file + ": " + std::to_string(t.periods_.size()) +
               " period(s); at least 2 are needed");
  }
  // A full grid: a period without a direction's row would interpolate from the wrong one.
  for (double p : t.periods_) {
    for (double d : dirs_deg) {
      const auto it = rows.find({p, d});
      if (it == rows.end()) {
        FailConfig(file + ": no row for period " + FormatNumber(p) + " s at direction " +
                   FormatNumber(d) + " deg; every period needs every direction of the table (" +
                   std::to_string(dirs_deg.size()) + " directions, " +
                   std::to_string(t.periods_.size()) + " periods)");
      }
      t.values_.push_back(it->second);
    }
  }
  for (size_t i = 0; i < dirs_deg.size(); ++i) {
    const double next = i + 1 < dirs_deg.size() ? dirs_deg[i + 1] : dirs_deg[0] + 360.0;
    if (next - dirs_deg[i] > 45.0 + 1e-9) {
      FailConfig(file + ": directions leave a gap of " + FormatFigure(next - dirs_deg[i]) +
                 " deg between " + FormatNumber(dirs_deg[i]) + " and " +
                 FormatNumber(std::fmod(next, 360.0)) + " deg; give directions around the whole "
                 "circle [0, 360) deg, at most 45 deg apart (a symmetric vessel's too)");
    }
  }
  for (double d : dirs_deg) t.directions_.push_back(d * kDeg);
  return t;
}

void RaoTable::CheckPlausible(const std::string& what, double max_translation,
                              double max_rotation_deg) const {
  const size_t nd = directions_.size();
  for (size_t k = 0; k < values_.size(); ++k) {
    for (int j = 0; j < kDofs; ++j) {
      const double amp = std::abs(values_[k][j]) / (j < 3 ? 1.0 : kDeg);
      const double limit = j < 3 ? max_translation : max_rotation_deg;
      if (amp <= limit) continue;
      const char* unit = j < 3 ? "m/m" : "deg/m";
      FailConfig(what + ": the " + kDofNames[j] + " RAO at period " +
                 FormatNumber(periods_[k / nd]) + " s, direction " +
                 FormatFigure(directions_[k % nd] / kDeg) + " deg is " + FormatFigure(amp) + " " +
                 unit + ", past vessel.rao_max_" + (j < 3 ? "translation" : "rotation") + " = " +
                 FormatNumber(limit) + " " + unit + ": no ship moves so (a unit error?); raise "
                 "the bound if the table is right");
    }
  }
}

Rao6 RaoTable::At(double period, double direction) const {
  // Period: clamped to the table, linear between rows.
  const size_t np = periods_.size(), nd = directions_.size();
  size_t i = 0;
  double fp = 0;
  if (period >= periods_.back()) {
    i = np - 2;
    fp = 1;
  } else if (period > periods_.front()) {
    i = std::upper_bound(periods_.begin(), periods_.end(), period) - periods_.begin() - 1;
    fp = (period - periods_[i]) / (periods_[i + 1] - periods_[i]);
  }
  // Direction: circular.
  double d = std::fmod(direction, 2 * kPi);
  if (d < 0) d += 2 * kPi;
  size_t j = nd - 1;
  for (size_t k = 0; k + 1 < nd; ++k) {
    if (d < directions_[k + 1]) {
      j = k;
      break;
    }
  }
  if (d < directions_[0]) j = nd - 1;
  const size_t j1 = (j + 1) % nd;
  double lo = directions_[j], hi = directions_[j1];
  if (hi <= lo) hi += 2 * kPi;
  if (d < lo) d += 2 * kPi;
  const double fd = nd == 1 ? 0.0 : (d - lo) / (hi - lo);
  Rao6 out;
  for (int k = 0; k < kDofs; ++k) {
    const auto v = [&](size_t p, size_t q) { return values_[p * nd + q][k]; };
    out[k] = (1 - fp) * ((1 - fd) * v(i, j) + fd * v(i, j1)) +
             fp * ((1 - fd) * v(i + 1, j) + fd * v(i + 1, j1));
  }
  return out;
}

VesselMotion::VesselMotion(const SeaState& sea, const RaoTable& raos, double direction)
    : ramp_(sea.params().ramp) {
  if (sea.params().kind == SeaStateParams::Kind::kFile) {
    FailConfig("sea.kind = file with vessel motion six_dof: a t,z record gives heave only; use "
               "kind regular or irregular (the six motions follow from the RAO table)");
  }
  // A regular sea's amplitude is the wave's here: its height over its deep-water length.
  if (sea.params().kind == SeaStateParams::Kind::kRegular) {
    CheckSteepness("sea.", "amplitude (x 2, the wave height)", 2.0 * sea.params().amplitude,
                   "period", sea.params().period, sea.params().max_steepness);
  }
  for (const WaveComponent& w : sea.SurfaceComponents()) {
    Component c{w.omega, w.phase, raos.At(2 * kPi / w.omega, direction + w.direction_offset)};
    for (auto& v : c.c) v *= w.amplitude;
    components_.push_back(c);
  }
}

namespace {

// The ramped pose from the raw sums (q, q', q'' before the ramp).
VesselPose Ramped(const VesselPose& raw, double t, double ramp) {
  double r, rd, rdd;
  SeaRamp(t, ramp, &r, &rd, &rdd);
  VesselPose p;
  for (int j = 0; j < kDofs; ++j) {
    p.q[j] = r * raw.q[j];
    p.qd[j] = rd * raw.q[j] + r * raw.qd[j];
    p.qdd[j] = rdd * raw.q[j] + 2.0 * rd * raw.qd[j] + r * raw.qdd[j];
  }
  return p;
}

void Accumulate(const VesselMotion::Component& c, double cs, double sn, VesselPose* raw) {
  const double w = c.omega;
  for (int j = 0; j < kDofs; ++j) {
    const double re = c.c[j].real(), im = c.c[j].imag();
    const double q = re * cs - im * sn;  // Re(c e^{i theta})
    raw->q[j] += q;
    raw->qd[j] += -w * (re * sn + im * cs);
    raw->qdd[j] += -w * w * q;
  }
}

}  // namespace

VesselPose VesselMotion::At(double t) const {
  VesselPose raw;
  for (const Component& c : components_) {
    const double arg = c.omega * t + c.phase;
    Accumulate(c, std::cos(arg), std::sin(arg), &raw);
  }
  return Ramped(raw, t, ramp_);
}

VesselMotionStepper::VesselMotionStepper(const VesselMotion* motion, double dt)
    : motion_(motion), dt_(dt) {
  std::vector<double> omega, phase;
  for (const VesselMotion::Component& c : motion->components()) {
    omega.push_back(c.omega);
    phase.push_back(c.phase);
  }
  bank_ = PhasorBank(std::move(omega), std::move(phase), dt);
}

VesselPose VesselMotionStepper::At(double t) {
  const long step = std::lround(t / dt_);
  if (!(dt_ > 0) || std::abs(t - step * dt_) > 1e-6 * dt_) {
    step_ = -2;
    return motion_->At(t);
  }
  if (step == step_) return last_;
  bank_.Seek(step);
  VesselPose raw;
  const auto& comps = motion_->components();
  for (size_t i = 0; i < comps.size(); ++i) Accumulate(comps[i], bank_.c()[i], bank_.s()[i], &raw);
  step_ = step;
  last_ = Ramped(raw, step * dt_, motion_->ramp());
  return last_;
}

Rotation Rotation::FromEuler(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll), sf = std::sin(roll);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  return {{{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
           {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
           {-st, ct * sf, ct * cf}}};
}

std::array<double, 3> Rotation::Apply(const std::array<double, 3>& v) const {
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return out;
}

void BodyRates(const VesselPose& p, std::array<double, 3>* omega, std::array<double, 3>* alpha) {
  const double f = p.q[3], th = p.q[4];
  const double fd = p.qd[3], thd = p.qd[4], psd = p.qd[5];
  const double fdd = p.qdd[3], thdd = p.qdd[4], psdd = p.qdd[5];
  const double cf = std::cos(f), sf = std::sin(f), ct = std::cos(th), st = std::sin(th);
  // omega_body = E(phi, theta) (phi', theta', psi') for R = Rz Ry Rx; alpha its derivative.
  *omega = {fd - psd * st, thd * cf + psd * ct * sf, -thd * sf + psd * ct * cf};
  *alpha = {fdd - psdd * st - psd * thd * ct,
            thdd * cf - thd * fd * sf + psdd * ct * sf - psd * thd * st * sf + psd * fd * ct * cf,
            -thdd * sf - thd * fd * cf + psdd * ct * cf - psd * thd * st * cf - psd * fd * ct * sf};
}

std::array<double, 4> EulerQuaternion(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll / 2), sf = std::sin(roll / 2);
  const double ct = std::cos(pitch / 2), st = std::sin(pitch / 2);
  const double cp = std::cos(yaw / 2), sp = std::sin(yaw / 2);
  return {cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp, cf * st * cp + sf * ct * sp,
          cf * ct * sp - sf * st * cp};
}

void RollPitch(const Rotation& r, double* roll, double* pitch) {
  *pitch = -std::asin(std::clamp(r.m[2][0], -1.0, 1.0));
  *roll = std::atan2(r.m[2][1], r.m[2][2]);
}

namespace {

std::array<double, 3> Cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

void RigidInertia::Add(double m, const std::array<double, 3>& r, const double inertia[3][3]) {
  const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  for (int i = 0; i < 3; ++i) {
    first_moment[i] += m * r[i];
    for (int j = 0; j < 3; ++j) {
      about_origin[i][j] += inertia[i][j] + m * ((i == j ? r2 : 0.0) - r[i] * r[j]);
    }
  }
  mass += m;
}

void RigidInertia::Finish() {
  for (int i = 0; i < 3; ++i) com[i] = mass > 0 ? first_moment[i] / mass : 0.0;
}

Wrench DriveWrench(const RigidInertia& body, const VesselPose& p,
                   const std::array<double, 3>& gravity) {
  const Rotation r = Rotation::FromEuler(p.q[3], p.q[4], p.q[5]);
  std::array<double, 3> w, alpha;
  BodyRates(p, &w, &alpha);
  const std::array<double, 3>& c = body.com;
  const std::array<double, 3> ac = Cross(alpha, c), wwc = Cross(w, Cross(w, c));
  const std::array<double, 3> rel_world =
      r.Apply({ac[0] + wwc[0], ac[1] + wwc[1], ac[2] + wwc[2]});
  std::array<double, 3> a_g, a_g_body;  // the origin's acceleration against gravity; R^T of it
  for (int i = 0; i < 3; ++i) a_g[i] = p.qdd[i] - gravity[i];
  for (int i = 0; i < 3; ++i) {
    a_g_body[i] = r.m[0][i] * a_g[0] + r.m[1][i] * a_g[1] + r.m[2][i] * a_g[2];
  }
  std::array<double, 3> iw{}, ia{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      iw[i] += body.about_origin[i][j] * w[j];
      ia[i] += body.about_origin[i][j] * alpha[j];
    }
  }
  const std::array<double, 3> gyro = Cross(w, iw), lever = Cross(c, a_g_body);
  Wrench out;
  for (int i = 0; i < 3; ++i) {
    out.force[i] = body.mass * (a_g[i] + rel_world[i]);
    out.moment[i] = ia[i] + gyro[i] + body.mass * lever[i];
  }
  return out;
}

HeaveSample PointHeave(const Rotation& rot, double dz, const std::array<double, 3>& v,
                       const std::array<double, 3>& a, const std::array<double, 3>& w,
                       const std::array<double, 3>& alpha, const std::array<double, 3>& r) {
  // World frame: r_w = R r, w_w = R w, alpha_w = R alpha (d(R w)/dt = R alpha, as R' = R [w]x).
  const std::array<double, 3> rw = rot.Apply(r), ww = rot.Apply(w), aw = rot.Apply(alpha);
  const std::array<double, 3> wr = Cross(ww, rw), ar = Cross(aw, rw), wwr = Cross(ww, wr);
  return {dz + rw[2] - r[2], v[2] + wr[2], a[2] + ar[2] + wwr[2]};
}

double RemoteHeave(double heave, double roll, double pitch, const std::array<double, 3>& lever) {
  const double cf = std::cos(roll), sf = std::sin(roll);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  return heave - st * lever[0] + ct * sf * lever[1] + (ct * cf - 1.0) * lever[2];
}

}  // namespace ahc
