// A hoisting wire rope with mass: the paid-out part below the sheave as a chain of lumped point
// masses joined by tension-only axial springs with internal (strain-rate) damping. The wrapped,
// in-air part above it is massless and in series with the top segment (the rope slides over
// frictionless sheaves, so one tension runs through both).
//
//   exit point (end of the in-air part) --seg 1-- node 1 --seg 2-- ... node S-1 --seg S-- hook
//
// Segments share one unstretched length l = L / S (L the paid-out length); node i carries mu l.
// Half of the bottom segment's mass hangs at the hook (its weight is applied there), half of the
// top one at the sheave. The in-air part's unstretched length follows from the static tension,
// so the chain starts in equilibrium.
//
// Damping: stiffness-proportional, c_seg = tau EA / l_seg, with tau = 2 zeta / omega_1 from the
// fundamental axial mode of the payload on the rope: the damping ratio of that mode is zeta at
// every length (the material's own damping, not a dashpot of fixed size).
//
// Time stepping: linearly implicit (backward) Euler on the nodes with the ends' motion given,
// a block-tridiagonal solve, O(S) and allocation-free. Stable at any segment stiffness.
#ifndef AHC_CORE_WIRE_ROPE_H_
#define AHC_CORE_WIRE_ROPE_H_

#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/params.h"

namespace ahc {

struct WireRopeParams {
  double diameter = 0;         // [m]
  double ea = 0;               // [N]; 0: derived from the diameter
  double mass_per_length = 0;  // mu [kg/m]; 0: derived from the diameter
  double mbl = 0;              // minimum breaking load [N]; 0: derived from the diameter
  double damping_ratio = 0;    // of the fundamental axial mode [1]
  int segments = 0;            // S, hanging segments

  static std::span<const ParamSpec> Specs();
  // Parses and fills the derived values (steel wire rope, 6x36 class with steel core).
  static WireRopeParams From(const ParamSet& set);
};

// The fundamental axial mode of a payload M [kg] hung on a rope of length L [m], EA [N] and mass
// per length mu [kg/m], top held still: omega solves (omega L / c) tan(omega L / c) = mu L / M,
// c = sqrt(EA / mu). Returns omega [rad/s].
double RopeFundamental(double ea, double mu, double length, double payload_mass);
// The same with the top held by a spring of stiffness k [N/m] (the in-air part over the sheaves,
// EA / l_air) instead of fixed: with beta = omega L / c, r = mu L / M, b = k L / (EA beta),
// sin(beta) - b cos(beta) + (beta / r) (cos(beta) + b sin(beta)) = 0, lowest root.
double RopeFundamentalElasticTop(double ea, double mu, double length, double payload_mass,
                                 double top_stiffness);

// The mass that moves with a payload M [kg] on a rope of mass m_rope [kg] in its fundamental
// (Rayleigh: a third of the rope's): what the rope reflects to whatever holds its top.
inline double RopeCarriedMass(double payload_mass, double rope_mass) {
  return payload_mass + rope_mass / 3;
}

using Vec3 = Eigen::Vector3d;

// Where the chain's ends are, and how they move, over a step.
struct RopeEnds {
  Vec3 top = Vec3::Zero(), top_velocity = Vec3::Zero();  // the exit point
  double air_length = 0, air_rate = 0;  // the in-air part's stretched length [m] and its rate
  Vec3 hook = Vec3::Zero(), hook_velocity = Vec3::Zero();
  // The paid-out unstretched length now [m] (a winch changes it; every segment takes its share,
  // so no segment boundary moves through the rope); 0: the length the rope was built with.
  double paid_out = 0;
};

struct RopeForces {
  double top_tension = 0;     // in the top segment [N]
  double bottom_tension = 0;  // in the bottom segment [N]
  // At the ends: the segment's tension with the weight of its half that hangs between the end
  // and the segment's middle: at the sheave (what the in-air part, the sheaves and the pulley
  // carry) and at the hook (what the payload feels) [N].
  double sheave_tension = 0, hook_tension = 0;
  Vec3 top_direction = Vec3::Zero();     // unit, from the exit point to node 1
  Vec3 bottom_direction = Vec3::Zero();  // unit, from the hook to node S-1
};

class WireRope {
 public:
  // length: unstretched paid-out length L [m]; gravity [m/s^2] (a vector); payload_mass for the
  // damping's mode. Throws ConfigError on inconsistent values.
  WireRope(const WireRopeParams& p, double length, double payload_mass, const Vec3& gravity);

  int nodes() const { return p_.segments - 1; }
  int StateSize() const { return 6 * nodes(); }  // positions, then velocities
  double segment_length() const { return l_; }
  double length() const { return length_; }  // as built [m]
  double node_mass() const { return mu_ * l_; }
  double damping_time() const { return tau_; }
  const WireRopeParams& params() const { return p_; }

  // The static chain from `top` toward `hook` (straight, at rest) for payload weight w [N],
  // written to state; returns the in-air part's unstretched length that makes `air_length`
  // carry the static top tension.
  double StaticState(const Vec3& top, const Vec3& hook, double w, double air_length,
                     double* state) const;
  // Static tensions: payload weight W at the hook -> top (W + mu g (L - l/2)) and hook (W + mu g
  // l/2), and the stretched hanging length they give.
  double StaticTopTension(double payload_weight) const;
  double StaticHangingLength(double payload_weight) const;
  double payload_mass() const { return payload_mass_; }
  // The unstretched length for which the chain, hung from a point `distance` [m] above the hook,
  // holds `payload_weight` [N] at rest.
  static double LengthForDistance(const WireRopeParams& p, double distance, double payload_weight,
                                  double g);

  // Segment length, node mass and damping time at paid-out length `paid_out` (0: built length).
  struct Current {
    double l, m, tau;
  };
  Current At(double paid_out) const;

  RopeForces Forces(const double* state, const RopeEnds& ends, double air_unstretched) const;

  // Scratch for Step (one per user; Step allocates nothing).
  struct Workspace {
    std::vector<Eigen::Matrix3d> diag, upper, cprime;
    std::vector<Vec3> rhs, dprime;
  };
  Workspace MakeWorkspace() const;
  // Advances the nodes over dt with the ends moving as given; `external` (nodes() forces, or
  // empty) is the per-node hook for water loads. Linearly implicit Euler.
  void Step(double* state, const RopeEnds& ends, double air_unstretched, double dt,
            std::span<const Vec3> external, Workspace* ws) const;

 private:
  // Solves the assembled block-tridiagonal system for the velocity change (block Thomas) and
  // advances velocities and positions.
  static void SolveAndAdvance(double* state, int n, double h, Workspace* ws);
  // Tension of a segment of unstretched length l0 from its stretched length and rate.
  static double Tension(double ea, double tau, double l0, double length, double rate);

  WireRopeParams p_;
  double length_, payload_mass_, l_, mu_, tau_;
  Vec3 g_;
};

}  // namespace ahc

#endif  // AHC_CORE_WIRE_ROPE_H_
