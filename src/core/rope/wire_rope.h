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
// Damping acts on the strain rate: while a winch pays out, the segments grow without stretching.
//
// Paying out, node i (i/S down the rope) moves at i/S of the line speed while the rope's
// material there moves at the full speed: it slides down through the node at (1 - i/S) dL/dt.
// Its inertia is the material's: node i's equation carries -m (1 - i/S) L'' along the rope,
// and the top half piece's -(m/2) L'' at the sheave, so a winch that accelerates the line
// carries the whole rope's mass, mu L, besides the payload's.
//
// The half pieces at the ends move with the ends: their weight and their inertia, -(m/2) times
// the end's acceleration, act there (MoorDyn gives an attached body its end node's half mass).
//
// In water (RopeWater): each piece of rope weighs mu g l less its steel's buoyancy b l times its
// wet fraction (src/core/sea/hydrodynamics.h); the statics iterate the wet fractions on the node
// heights so a chain that crosses the still surface also starts at rest. WaterLoads gives the
// nodes' buoyancy and Morison drag (on the rope material's velocity: while paying out, material
// slides through the nodes) with its velocity Jacobian for the implicit step.
//
// Time stepping: linearly implicit (backward) Euler on the nodes with the ends' motion given,
// a block-tridiagonal solve, O(S) and allocation-free. Stable at any segment stiffness and
// drag.
#ifndef AHC_CORE_ROPE_WIRE_ROPE_H_
#define AHC_CORE_ROPE_WIRE_ROPE_H_

#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/base/params.h"
#include "core/sea/hydrodynamics.h"
#include "core/sea/water.h"

namespace ahc {

struct WireRopeParams {
  double diameter = 0;         // [m]
  double ea = 0;               // [N]; 0: derived from the diameter
  double mass_per_length = 0;  // mu [kg/m]; 0: derived from the diameter
  double mbl = 0;              // minimum breaking load [N]; 0: derived from the diameter
  double damping_ratio = 0;    // of the fundamental axial mode [1]
  int segments = 0;            // S, hanging segments
  double normal_drag = 0;      // Morison C_Dn on the diameter [1]
  double tangential_drag = 0;  // Morison C_Dt on the circumference [1]
  double normal_added_mass = 0;  // C_an on pi d^2 / 4 [1]

  static std::span<const ParamSpec> Specs();
  // Parses and fills the derived values (steel wire rope, 6x36 class with steel core).
  static WireRopeParams From(const ParamSet& set);
};

// The minimum breaking load of a steel wire rope of axial stiffness ea [N], of the class
// WireRopeParams derives from the diameter (6x36 IWRC, grade 1960): both go with d^2 [N].
double SteelRopeBreakingLoad(double ea);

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

// Where the chain's ends are, and how they move, over a step.
struct RopeEnds {
  Vec3 top = Vec3::Zero(), top_velocity = Vec3::Zero();  // the exit point
  double air_length = 0, air_rate = 0;  // the in-air part's stretched length [m] and its rate
  Vec3 hook = Vec3::Zero(), hook_velocity = Vec3::Zero();
  // The paid-out unstretched length now [m] (a winch changes it; every segment takes its share,
  // so no segment boundary moves through the rope); 0: the length the rope was built with.
  double paid_out = 0;
  double paid_out_rate = 0;          // [m/s]
  double paid_out_acceleration = 0;  // [m/s^2]
  // Wet fractions of the half segments at the ends (their weight acts there).
  double top_wet = 0, hook_wet = 0;
  // The ends' accelerations [m/s^2]: the half segments there move with them (their inertia).
  Vec3 top_acceleration = Vec3::Zero(), hook_acceleration = Vec3::Zero();
};

// The water a rope hangs in: its steel's buoyancy per length (0: in air) below the still
// surface at height `surface` (the statics; the dynamics take the wave surface).
struct RopeWater {
  double buoyancy = 0;  // rho g mu / rho_steel [N/m]
  double surface = 0;   // [m]
  double density = 0;   // rho [kg/m^3] (drag)
  WaterCurrent current;  // steady, on the drag
  // A steel rope of mass mu per length in water of density rho: the steel's volume is mu / 7850
  // per length (the water fills the strands' voids).
  static RopeWater In(double rho, double g, double mu) {
    return {rho * g * mu / kSteelDensity, 0.0, rho, WaterCurrent{}};
  }
};

// The static chain: node positions, segment tensions (1..S, top first) and what they give.
struct StaticChain {
  std::vector<Vec3> nodes;
  std::vector<double> tension;
  double hanging_length = 0;   // exit point to hook, stretched [m]
  double sheave_tension = 0;   // the top segment's with its upper half piece [N]
};

struct RopeForces {
  double top_tension = 0;     // in the top segment [N]
  double bottom_tension = 0;  // in the bottom segment [N]
  // At the ends: the segment's tension with the weight of its half that hangs between the end
  // and the segment's middle: at the sheave (what the in-air part, the sheaves and the pulley
  // carry; with the top half's inertia as the line accelerates) and at the hook (what the
  // payload feels) [N].
  double sheave_tension = 0, hook_tension = 0;
  // The half pieces' loads on the exit point and on the payload at the hook: their weight less
  // their material's inertia [N].
  Vec3 top_piece = Vec3::Zero(), hook_piece = Vec3::Zero();
  Vec3 top_direction = Vec3::Zero();     // unit, from the exit point to node 1
  Vec3 bottom_direction = Vec3::Zero();  // unit, from the hook to node S-1
};

class WireRope {
 public:
  // length: unstretched paid-out length L [m]; gravity [m/s^2] (a vector); payload_mass for the
  // damping's mode. Throws ConfigError on inconsistent values.
  WireRope(const WireRopeParams& p, double length, double payload_mass, const Vec3& gravity,
           RopeWater water = {});

  int nodes() const { return p_.segments - 1; }
  int StateSize() const { return 6 * nodes(); }  // positions, then velocities
  double segment_length() const { return l_; }
  double length() const { return length_; }  // as built [m]
  double node_mass() const { return mu_ * l_; }
  double damping_time() const { return tau_; }
  const WireRopeParams& params() const { return p_; }

  // The static chain from `top` toward `hook` (straight, at rest) for payload weight w [N] (in
  // water: its weight in water), written to state; returns the in-air part's unstretched length
  // that makes `air_length` carry the static top tension.
  double StaticState(const Vec3& top, const Vec3& hook, double w, double air_length,
                     double* state) const;
  // The static chain hung from `top` along the unit `down` for payload weight W at the hook.
  StaticChain Static(const Vec3& top, const Vec3& down, double payload_weight) const;
  // In air: the stretched hanging length.
  double StaticHangingLength(double payload_weight) const;
  double payload_mass() const { return payload_mass_; }
  const RopeWater& water() const { return water_; }
  // The unstretched length for which the chain hung from `top` holds `payload_weight` [N] at rest
  // with its end at `hook`.
  static double LengthForDistance(const WireRopeParams& p, const Vec3& top, const Vec3& hook,
                                  double payload_weight, const Vec3& gravity,
                                  RopeWater water = {});
  // The weight (in water: less the buoyancy of its wet fraction) of a piece of length l [N].
  double PieceWeight(double length, double wet) const;

  // Segment length, node mass and damping time at paid-out length `paid_out` (0: built length).
  struct Current {
    double l, m, tau;
    double l_rate;  // dl/dt [m/s]
  };
  Current At(double paid_out, double rate = 0) const;
  // The weight vector of the half segment at an end, wet fraction `wet` [N].
  Vec3 EndPieceWeight(const Current& now, double wet) const;
  // The centre of an end's half piece: a quarter segment from the end along `inward` (a unit
  // vector into the rope), where its wet fraction is taken.
  Vec3 EndPieceCentre(const Vec3& end, const Vec3& inward) const {
    return end + inward * (0.25 * l_);
  }

  RopeForces Forces(const double* state, const RopeEnds& ends, double air_unstretched) const;

  // Scratch for Step (one per user; Step allocates nothing).
  struct Workspace {
    std::vector<Eigen::Matrix3d> diag, upper, cprime;
    std::vector<Vec3> rhs, dprime;
  };
  Workspace MakeWorkspace() const;
  // Advances the nodes over dt with the ends moving as given; `external` (nodes() forces, or
  // empty) is the per-node hook for water loads, `damping` (nodes() matrices -dF/dv, or empty)
  // their velocity Jacobian, taken implicitly, `added_mass` (nodes() matrices, or empty) joins
  // the nodes' mass. Linearly implicit Euler.
  void Step(double* state, const RopeEnds& ends, double air_unstretched, double dt,
            std::span<const Vec3> external, std::span<const Eigen::Matrix3d> damping,
            Workspace* ws, std::span<const Eigen::Matrix3d> added_mass = {}) const;
  // The water's loads on the nodes in the wave field `waves` (nodes() each): buoyancy, Morison
  // drag (src/core/sea/hydrodynamics.h) and the waves' inertia across the rope, (1 + C_an) rho
  // (pi d^2 / 4) l times the water's acceleration normal to it, to force; the drag's velocity
  // Jacobian to damping; the added mass across the rope, C_an rho (pi d^2 / 4) l (I - t t^T),
  // to added_mass. `phases`: the waves prepared near the rope at that time (WaveField::Prepare).
  void WaterLoads(const double* state, const RopeEnds& ends, const WaveField& waves,
                  const WaveField::Phases& phases, std::span<Vec3> force,
                  std::span<Eigen::Matrix3d> damping,
                  std::span<Eigen::Matrix3d> added_mass) const;

 private:
  // Solves the assembled block-tridiagonal system for the velocity change (block Thomas) and
  // advances velocities and positions.
  static void SolveAndAdvance(double* state, int n, double h, Workspace* ws);
  // Tension of a segment of unstretched length l0 (growing at l0_rate) from its stretched length
  // and its rate: damping on the strain rate.
  static double Tension(double ea, double tau, double l0, double l0_rate, double length,
                        double rate);

  WireRopeParams p_;
  double length_, payload_mass_, l_, mu_, tau_;
  Vec3 g_;
  RopeWater water_;
};

}  // namespace ahc

#endif  // AHC_CORE_ROPE_WIRE_ROPE_H_
