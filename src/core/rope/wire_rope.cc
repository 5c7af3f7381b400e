#include "core/rope/wire_rope.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Dense>

#include "core/sea/hydrodynamics.h"

namespace ahc {
namespace {

// Steel wire rope, 6x36 class with a steel core (IWRC), grade 1960, the usual offshore lifting
// rope; catalogue factors as in EN 12385-4: mass 4.16 kg/m per (d/mm)^2 x 1e-3, minimum breaking
// load K d^2 R with K = 0.356 and R = 1960 N/mm^2; EA from a metallic area of 0.58 d^2 at a rope
// modulus of 110 GPa (25 mm: 2.6 kg/m, 436 kN, 40 MN).
constexpr double kMassFactor = 4160.0;               // [kg/m per m^2 of d^2]
constexpr double kMblFactor = 0.356 * 1960e6;        // [N per m^2 of d^2]
constexpr double kEaFactor = 0.58 * 110e9;           // [N per m^2 of d^2]

constexpr ParamSpec kWireRopeSpecs[] = {
    Real("diameter", "m", 0.025, 0.004, 0.2, "nominal rope diameter d"),
    Real("ea", "N", 0.0, 0.0, 1.0e11,
         "axial stiffness EA; 0: derived, 0.58 d^2 x 110 GPa (6x36 IWRC; 40 MN at 25 mm)"),
    Real("mass_per_length", "kg/m", 0.0, 0.0, 1000.0,
         "rope mass per length mu; 0: derived, 4160 d^2 (6x36 IWRC, EN 12385-4; 2.6 kg/m at "
         "25 mm)"),
    Real("mbl", "N", 0.0, 0.0, 1.0e9,
         "minimum breaking load; 0: derived, 0.356 d^2 x 1960 MPa (6x36 IWRC grade 1960; 436 kN "
         "at 25 mm)"),
    Real("damping_ratio", "1", 0.05, 0.0, 0.5,
         "damping ratio of the fundamental axial mode (the payload on the rope, in air), the "
         "same at every length (stiffness-proportional internal damping)"),
    Integer("segments", 20, 1, 1000, "hanging segments S (S - 1 lumped nodes)"),
    Real("normal_drag", "1", 1.2, 0.0, 10.0,
         "in water: Morison drag coefficient across the rope, on its diameter (stranded wire)"),
    Real("tangential_drag", "1", 0.01, 0.0, 1.0,
         "in water: skin-friction drag coefficient along the rope, on its circumference pi d"),
    Real("normal_added_mass", "1", 1.0, 0.0, 10.0,
         "in water: added-mass coefficient C_an across the rope, on pi d^2 / 4 per length (1: a "
         "circular cylinder, DNV-RP-C205 6.9); the waves' inertia across it is (1 + C_an) times "
         "that water's"),
    Real("max_ratio", "1", 4.0, 1.0, 1e9,
         "a given ea, mass_per_length or mbl may differ from the diameter's 6x36 IWRC value by at "
         "most this factor either way (a rope beyond is no rope of that diameter: a unit error?); "
         "raise it for a rope of another make"),
};

}  // namespace

std::span<const ParamSpec> WireRopeParams::Specs() { return kWireRopeSpecs; }

double SteelRopeBreakingLoad(double ea) { return ea * kMblFactor / kEaFactor; }

WireRopeParams WireRopeParams::From(const ParamSet& s) {
  WireRopeParams p;
  p.diameter = s.Real("diameter");
  const double d2 = p.diameter * p.diameter;
  p.ea = s.Real("ea") > 0 ? s.Real("ea") : kEaFactor * d2;
  p.mass_per_length = s.Real("mass_per_length") > 0 ? s.Real("mass_per_length") : kMassFactor * d2;
  p.mbl = s.Real("mbl") > 0 ? s.Real("mbl") : kMblFactor * d2;
  p.damping_ratio = s.Real("damping_ratio");
  p.segments = static_cast<int>(s.Integer("segments"));
  p.normal_drag = s.Real("normal_drag");
  p.tangential_drag = s.Real("tangential_drag");
  p.normal_added_mass = s.Real("normal_added_mass");
  const double ratio = s.Real("max_ratio");
  auto plausible = [&](const char* key, double catalogue, const char* unit) {
    const double v = s.Real(key);
    if (v == 0 || (v <= ratio * catalogue && v * ratio >= catalogue)) return;
    FailConfig(s.prefix() + key + " = " + FormatNumber(v) + " " + unit + ": a " +
               FormatNumber(p.diameter * 1e3) + " mm wire rope has about " +
               FormatFigure(catalogue) + " " + unit + " (6x36 IWRC), and this is " +
               FormatFigure(v > catalogue ? v / catalogue : catalogue / v) + " times " +
               (v > catalogue ? "that" : "less") + "; allowed: within " + s.prefix() +
               "max_ratio = " + FormatNumber(ratio) + " of it, either way (raise it for a rope "
               "of another make)");
  };
  plausible("ea", kEaFactor * d2, "N");
  plausible("mass_per_length", kMassFactor * d2, "kg/m");
  plausible("mbl", kMblFactor * d2, "N");
  return p;
}

double RopeFundamental(double ea, double mu, double length, double payload_mass) {
  const double r = mu * length / payload_mass;
  // beta tan beta = r on (0, pi/2): f = beta sin beta - r cos beta rises from -r to pi/2.
  // Safeguarded Newton from Rayleigh's beta^2 = r / (1 + r / 3) (a third of the rope's mass moving
  // with the payload): a few iterations, as it runs every step while a winch changes the length.
  double lo = 0, hi = std::numbers::pi / 2;
  double beta = std::min(std::sqrt(r / (1 + r / 3)), 0.999 * hi);
  for (int i = 0; i < 60; ++i) {
    const double sn = std::sin(beta), cs = std::cos(beta);
    const double f = beta * sn - r * cs;
    (f < 0 ? lo : hi) = beta;
    const double next = beta - f / ((1 + r) * sn + beta * cs);
    const double step = next > lo && next < hi ? next : 0.5 * (lo + hi);
    if (std::abs(step - beta) <= 1e-15 * beta) {
      beta = step;
      break;
    }
    beta = step;
  }
  return beta * std::sqrt(ea / mu) / length;
}

double RopeFundamentalElasticTop(double ea, double mu, double length, double payload_mass,
                                 double k) {
  const double r = mu * length / payload_mass, kr = k * length / ea;
  // f(beta) = sin - b cos + (beta / r)(cos + b sin), b = kr / beta; multiplied by beta:
  // g = beta sin - kr cos + (beta / r)(beta cos + kr sin), negative at 0 (-kr) and positive at
  // pi/2 (pi/2 + kr pi / (2 r)): bisection on (0, pi/2) finds the lowest root.
  auto g = [&](double b) {
    return b * std::sin(b) - kr * std::cos(b) + (b / r) * (b * std::cos(b) + kr * std::sin(b));
  };
  double lo = 1e-12, hi = std::numbers::pi / 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * std::sqrt(ea / mu) / length;
}

WireRope::WireRope(const WireRopeParams& p, double length, double payload_mass,
                   const Vec3& gravity, RopeWater water)
    : p_(p), length_(length), payload_mass_(payload_mass), g_(gravity), water_(water) {
  if (!(length > 0)) FailConfig("rope length = " + FormatNumber(length) + " m: must be > 0");
  if (p.segments < 1) {
    FailConfig("segments = " + std::to_string(p.segments) + ": must be at least 1");
  }
  l_ = length / p.segments;
  mu_ = p.mass_per_length;
  const double omega = RopeFundamental(p.ea, mu_, length, payload_mass);
  tau_ = 2 * p.damping_ratio / omega;
}

double WireRope::StaticHangingLength(double w) const {
  const double g = g_.norm();
  double sum = 0;
  for (int i = 1; i <= p_.segments; ++i) {
    const double t = w + mu_ * g * l_ * (0.5 + p_.segments - i);
    sum += l_ * (1 + t / p_.ea);
  }
  return sum;
}

double WireRope::PieceWeight(double length, double wet) const {
  return (mu_ * g_.norm() - water_.buoyancy * wet) * length;
}

StaticChain WireRope::Static(const Vec3& top, const Vec3& down, double w) const {
  const int segs = p_.segments, n = segs - 1;
  auto wet = [&](double z, double piece) {
    return water_.buoyancy > 0 ? WetFraction(z, water_.surface, piece) : 0.0;
  };
  StaticChain c;
  c.nodes.resize(n);
  c.tension.resize(segs);
  for (int i = 1; i <= n; ++i) c.nodes[i - 1] = top + down * (l_ * i);
  Vec3 hook = top + down * length_;
  // The wet fractions depend on the heights, the heights on the stretch: a few passes (the
  // stretch moves a node by T / EA of its depth, so this converges at once).
  for (int pass = 0; pass < 4; ++pass) {
    // Segment j carries the payload, the half piece at the hook and the nodes below it.
    double t = w + PieceWeight(0.5 * l_, wet(EndPieceCentre(hook, -down).z(), 0.5 * l_));
    c.tension[segs - 1] = t;
    for (int i = n; i >= 1; --i) {
      t += PieceWeight(l_, wet(c.nodes[i - 1].z(), l_));
      c.tension[i - 1] = t;
    }
    Vec3 p = top;
    for (int j = 1; j <= segs; ++j) {
      p += down * (l_ * (1 + c.tension[j - 1] / p_.ea));
      if (j <= n) c.nodes[j - 1] = p;
    }
    hook = p;
  }
  c.hanging_length = (hook - top).norm();
  c.sheave_tension =
      c.tension[0] + PieceWeight(0.5 * l_, wet(EndPieceCentre(top, down).z(), 0.5 * l_));
  return c;
}

double WireRope::LengthForDistance(const WireRopeParams& p, const Vec3& top, const Vec3& hook,
                                   double w, const Vec3& gravity, RopeWater water) {
  const double distance = (hook - top).norm(), g = gravity.norm();
  const Vec3 down = (hook - top) / distance;
  // In air: S l + (l / EA) (S W + mu g l S^2 / 2) = distance, a l^2 + b l - distance = 0.
  const double s = p.segments;
  const double a = p.mass_per_length * g * s * s / (2 * p.ea);
  const double b = s * (1 + w / p.ea);
  double length = s * (a > 0 ? (-b + std::sqrt(b * b + 4 * a * distance)) / (2 * a) : distance / b);
  if (water.buoyancy <= 0) return length;
  // In water: the hanging length grows with L nearly in proportion; a few secant-like steps.
  for (int i = 0; i < 20; ++i) {
    const WireRope rope(p, length, 1.0, gravity, water);
    const double h = rope.Static(top, down, w).hanging_length;
    const double step = (distance - h) * length / h;
    length += step;
    if (std::abs(step) <= 1e-13 * length) break;
  }
  return length;
}

double WireRope::StaticState(const Vec3& top, const Vec3& hook, double w, double air_length,
                             double* state) const {
  const StaticChain c = Static(top, (hook - top).normalized(), w);
  const int n = nodes();
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) state[3 * i + k] = c.nodes[i](k);
  }
  std::fill(state + 3 * n, state + 6 * n, 0.0);
  return air_length * p_.ea / (p_.ea + c.tension[0]);
}

double WireRope::Tension(double ea, double tau, double l0, double l0_rate, double length,
                         double rate) {
  if (length <= l0) return 0.0;
  const double k = ea / l0;
  // d(strain)/dt l0 = rate - length l0_rate / l0.
  return std::max(0.0, k * (length - l0) + tau * k * (rate - length * l0_rate / l0));
}

WireRope::Current WireRope::At(double paid_out, double rate) const {
  const double l_rate = rate / p_.segments;
  if (paid_out <= 0 || paid_out == length_) return {l_, mu_ * l_, tau_, l_rate};
  const double l = paid_out / p_.segments;
  const double omega = RopeFundamental(p_.ea, mu_, paid_out, payload_mass_);
  return {l, mu_ * l, 2 * p_.damping_ratio / omega, l_rate};
}

Vec3 WireRope::EndPieceWeight(const Current& now, double wet) const {
  return g_.normalized() * PieceWeight(0.5 * now.l, water_.buoyancy > 0 ? wet : 0.0);
}

RopeForces WireRope::Forces(const double* state, const RopeEnds& e, double air_l0) const {
  const int n = nodes();
  const Current now = At(e.paid_out, e.paid_out_rate);
  RopeForces f;
  const Vec3 p1 = n > 0 ? Vec3(state[0], state[1], state[2]) : e.hook;
  const Vec3 v1 = n > 0 ? Vec3(state[3 * n], state[3 * n + 1], state[3 * n + 2]) : e.hook_velocity;
  Vec3 d = p1 - e.top;
  double len = d.norm();
  f.top_direction = len > 0 ? Vec3(d / len) : Vec3(0, 0, -1);
  f.top_tension = Tension(p_.ea, now.tau, air_l0 + now.l, now.l_rate, e.air_length + len,
                          e.air_rate + f.top_direction.dot(v1 - e.top_velocity));
  // The top half piece's material accelerates with the exit point and at L'' along the rope
  // (into it, paying out); the hook's moves with the hook.
  f.top_piece = EndPieceWeight(now, e.top_wet) -
                0.5 * now.m * (e.top_acceleration + e.paid_out_acceleration * f.top_direction);
  const Vec3 hook_piece = EndPieceWeight(now, e.hook_wet) - 0.5 * now.m * e.hook_acceleration;
  f.sheave_tension = f.top_tension + f.top_piece.dot(f.top_direction);
  if (n == 0) {
    f.bottom_tension = f.top_tension;
    f.bottom_direction = -f.top_direction;
    f.hook_piece = hook_piece;
    f.hook_tension = f.bottom_tension + hook_piece.dot(f.bottom_direction);
    return f;
  }
  const Vec3 pn(state[3 * (n - 1)], state[3 * (n - 1) + 1], state[3 * (n - 1) + 2]);
  const Vec3 vn(state[3 * (2 * n - 1)], state[3 * (2 * n - 1) + 1], state[3 * (2 * n - 1) + 2]);
  d = pn - e.hook;
  len = d.norm();
  f.bottom_direction = len > 0 ? Vec3(d / len) : Vec3(0, 0, 1);
  f.bottom_tension = Tension(p_.ea, now.tau, now.l, now.l_rate, len,
                             f.bottom_direction.dot(vn - e.hook_velocity));
  f.hook_piece = hook_piece;
  f.hook_tension = f.bottom_tension + hook_piece.dot(f.bottom_direction);
  return f;
}

WireRope::Workspace WireRope::MakeWorkspace() const {
  const int n = std::max(1, nodes());
  Workspace ws;
  ws.diag.assign(n, Eigen::Matrix3d::Zero());
  ws.upper.assign(n, Eigen::Matrix3d::Zero());
  ws.cprime.assign(n, Eigen::Matrix3d::Zero());
  ws.rhs.assign(n, Vec3::Zero());
  ws.dprime.assign(n, Vec3::Zero());
  return ws;
}

void WireRope::Step(double* state, const RopeEnds& e, double air_l0, double h,
                    std::span<const Vec3> external, std::span<const Eigen::Matrix3d> damping,
                    Workspace* ws, std::span<const Eigen::Matrix3d> added_mass) const {
  const int n = nodes();
  if (n == 0) return;
  const Current now = At(e.paid_out, e.paid_out_rate);
  const double m = now.m;
  auto pos = [&](int i) -> Vec3 {  // i = 0 top, 1..n nodes, n + 1 hook
    if (i == 0) return e.top;
    if (i == n + 1) return e.hook;
    return Vec3(state[3 * (i - 1)], state[3 * (i - 1) + 1], state[3 * (i - 1) + 2]);
  };
  auto vel = [&](int i) -> Vec3 {
    if (i == 0) return e.top_velocity;
    if (i == n + 1) return e.hook_velocity;
    const double* v = state + 3 * n + 3 * (i - 1);
    return Vec3(v[0], v[1], v[2]);
  };
  for (int i = 0; i < n; ++i) {
    ws->diag[i] = m * Eigen::Matrix3d::Identity();
    ws->upper[i].setZero();
    ws->rhs[i] = h * (m * g_ + (external.empty() ? Vec3::Zero() : external[i]));
    if (!damping.empty()) ws->diag[i] += h * damping[i];
    if (!added_mass.empty()) ws->diag[i] += added_mass[i];
    if (e.paid_out_acceleration != 0) {
      // The material's acceleration beyond the node's: (1 - i/S) L'' along the rope (down).
      const Vec3 along = (pos(i + 2) - pos(i)).normalized();
      const double slide = 1.0 - double(i + 1) / p_.segments;
      ws->rhs[i] -= h * m * slide * e.paid_out_acceleration * along;
    }
  }
  // Segment j joins point j - 1 (upper) and point j (lower), j = 1 .. n + 1.
  for (int j = 1; j <= n + 1; ++j) {
    const Vec3 pu = pos(j - 1), pl = pos(j), vu = vel(j - 1), vl = vel(j);
    const Vec3 d = pu - pl;
    const double len = d.norm();
    if (!(len > 0)) continue;
    const Vec3 u = d / len;  // from the lower point up
    const bool top = j == 1;
    const double l0 = top ? air_l0 + now.l : now.l;
    const double stretched = top ? e.air_length + len : len;
    const double rate = u.dot(vu - vl) + (top ? e.air_rate : 0.0);
    const double t = Tension(p_.ea, now.tau, l0, now.l_rate, stretched, rate);
    if (t <= 0) continue;
    const double k = p_.ea / l0, c = now.tau * k;
    const Eigen::Matrix3d nn = u * u.transpose();
    const Eigen::Matrix3d ks = k * nn + (t / len) * (Eigen::Matrix3d::Identity() - nn);
    const Eigen::Matrix3d s = h * c * nn + h * h * ks;
    // Force t u on the lower point, -t u on the upper; the implicit terms.
    const Vec3 drift = h * h * (ks * (vu - vl) + (top ? Vec3(k * e.air_rate * u) : Vec3::Zero()));
    const int a = j - 2, b = j - 1;  // node indices (0-based) of the upper and lower points
    if (b < n) {
      ws->diag[b] += s;
      ws->rhs[b] += h * t * u + drift;
    }
    if (a >= 0) {
      ws->diag[a] += s;
      ws->rhs[a] -= h * t * u + drift;
    }
    if (a >= 0 && b < n) ws->upper[a] -= s;
  }
  SolveAndAdvance(state, n, h, ws);
}

void WireRope::WaterLoads(const double* state, const RopeEnds& e, const WaveField& waves,
                          const WaveField::Phases& phases, std::span<Vec3> force,
                          std::span<Eigen::Matrix3d> damping,
                          std::span<Eigen::Matrix3d> added_mass) const {
  const int n = nodes();
  const Current now = At(e.paid_out, e.paid_out_rate);
  const Vec3 up = -g_.normalized();
  auto pos = [&](int i) -> Vec3 {  // i = 0 top, 1..n nodes, n + 1 hook
    if (i == 0) return e.top;
    if (i == n + 1) return e.hook;
    return Vec3(state[3 * (i - 1)], state[3 * (i - 1) + 1], state[3 * (i - 1) + 2]);
  };
  for (int i = 1; i <= n; ++i) {
    const Vec3 p = pos(i);
    const double* vp = state + 3 * n + 3 * (i - 1);
    const Vec3 v(vp[0], vp[1], vp[2]);
    WaterKinematics k;
    double wet = 1;
    if (p.z() - 0.5 * now.l > waves.crest() + water_.surface) {
      wet = 0;  // above every crest: dry
    } else if (!waves.Deep(p.z() + 0.5 * now.l - water_.surface)) {  // the piece's top
      k = waves.At(phases, p.x(), p.y(), p.z());
      wet = WetFraction(p.z(), k.eta + water_.surface, now.l);
    }
    force[i - 1] = up * (water_.buoyancy * now.l * wet);
    damping[i - 1].setZero();
    added_mass[i - 1].setZero();
    if (wet <= 0 || water_.density <= 0) continue;
    const Vec3 along = (pos(i + 1) - pos(i - 1)).normalized();
    // Across the rope: the added mass and the waves' inertia (Froude-Krylov and added mass).
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - along * along.transpose();
    const double water_mass =
        water_.density * 0.25 * std::numbers::pi * p_.diameter * p_.diameter * now.l * wet;
    added_mass[i - 1] = p_.normal_added_mass * water_mass * across;
    force[i - 1] += (1 + p_.normal_added_mass) * water_mass * across *
                    Vec3(k.u_dot, k.v_dot, k.w_dot);
    // The material at node i slides down through it at the paid-out rate less the node's share.
    const Vec3 material = v + e.paid_out_rate * (1.0 - double(i) / p_.segments) * along;
    double cu, cv;
    water_.current.At(p.z() - water_.surface, phases.t, &cu, &cv);
    const RopePieceLoad load =
        RopeMorison(water_.density, p_.diameter, p_.normal_drag, p_.tangential_drag, now.l, wet,
                    along, Vec3(k.u + cu, k.v + cv, k.w) - material);
    force[i - 1] += load.force;
    damping[i - 1] = load.damping;
  }
}

void WireRope::SolveAndAdvance(double* state, int n, double h, Workspace* ws) {
  // Block Thomas (symmetric): the system is SPD (mass plus PSD stiffness and damping).
  Eigen::Matrix3d denom = ws->diag[0];
  Eigen::Matrix3d inv = denom.inverse();
  ws->cprime[0] = inv * ws->upper[0];
  ws->dprime[0] = inv * ws->rhs[0];
  for (int i = 1; i < n; ++i) {
    denom = ws->diag[i] - ws->upper[i - 1].transpose() * ws->cprime[i - 1];
    inv = denom.inverse();
    ws->cprime[i] = inv * ws->upper[i];
    ws->dprime[i] = inv * (ws->rhs[i] - ws->upper[i - 1].transpose() * ws->dprime[i - 1]);
  }
  for (int i = n - 1; i >= 0; --i) {
    if (i < n - 1) ws->dprime[i] -= ws->cprime[i] * ws->dprime[i + 1];
    double* v = state + 3 * n + 3 * i;
    double* x = state + 3 * i;
    for (int k = 0; k < 3; ++k) {
      v[k] += ws->dprime[i](k);
      x[k] += h * v[k];
    }
  }
}

}  // namespace ahc
