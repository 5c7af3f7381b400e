// The servo-valve-controlled differential cylinder of Yu et al. (2019), section II-A, derived
// from continuity with a bulk modulus (the paper's reduced eq. (1)-(3) lost some factors).
//
// Rod position x (up, 0 at mid-stroke), velocity v. Cap (bore-side) chamber below the piston,
// rod (annulus) chamber above it; the paper's rodless chamber (A2, P2) is our cap chamber.
//   V_cap = V_dead,cap + A_cap (x - x_min),      V_rod = V_dead,rod + A_rod (x_max - x)
//   p_cap' = beta / V_cap (Q_cap - A_cap v - Q_int - C_ext (p_cap - p_t) - Q_rel,cap)   cf. (1)-(3)
//   p_rod' = beta / V_rod (Q_rod + A_rod v + Q_int - C_ext (p_rod - p_t) - Q_rel,rod)
//   Q_int  = C_int (p_cap - p_rod)
//   Q_rel  = G_rel max(0, p - p_rel)   port relief (shock) valve of each chamber, to tank; it
//            bounds the pressure a stalled spool sees when the load's inertia drives the rod
// Critically lapped 4-way valve, turbulent orifices with the paper's g1, g2 (eq. 3), spool
// x_v in [-1, 1], k = Q_N / sqrt(dp_N / 2) per metering edge:
//   x_v >= 0:  Q_cap = k x_v s(p_s - p_cap),  Q_rod = -k x_v s(p_rod - p_t)
//   x_v <  0:  Q_cap = k x_v s(p_cap - p_t),  Q_rod = -k x_v s(p_s - p_rod)
//   s(dp) = dp / (dp^2 + dp_lam^2)^(1/4)  (= sign(dp) sqrt|dp| for |dp| >> dp_lam, laminar and
//   smooth near 0; a reversed drop reverses the flow, so the valve bounds pressures by p_s, p_t).
// Spool: x_v'' = w_v^2 (u - x_v) - 2 zeta_v w_v x_v', saturated at |x_v| = 1.
// Rod force on the joint: F = A_cap p_cap - A_rod p_rod - F_friction (LuGre, friction.h).
//
// Integration (Step): the spool exactly (zero-order-hold input), the LuGre bristle exactly at
// constant v, and the pressures by backward Euler solved with Newton, using the rod position and
// velocity at the end of the step. The orifice term makes the pressure ODE stiff near dp = 0
// (rate ~ beta k / (V sqrt(dp_lam)), about 2700 1/s here), beyond explicit Euler at 1 ms; backward
// Euler is stable there for any step. Pressures never fall below the cavitation floor.
#ifndef AHC_CORE_HYDRAULICS_HYDRAULICS_H_
#define AHC_CORE_HYDRAULICS_HYDRAULICS_H_

#include <span>

#include <Eigen/Core>

#include "core/base/params.h"
#include "core/base/state_fields.h"
#include "core/hydraulics/friction.h"

namespace ahc {

struct CylinderParams {
  double bore_diameter = 0;       // [m]
  double rod_diameter = 0;        // [m]
  double dead_volume_cap = 0;     // [m^3] hoses + end clearance, cap side
  double dead_volume_rod = 0;     // [m^3]
  double bulk_modulus = 0;        // effective, oil + hoses [Pa]
  double supply_pressure = 0;     // [Pa]
  double tank_pressure = 0;       // [Pa]
  double cavitation_pressure = 0; // absolute floor [Pa]
  double internal_leakage = 0;    // C_int [m^3/(s Pa)]
  double external_leakage = 0;    // C_ext per chamber [m^3/(s Pa)]
  double valve_rated_flow = 0;    // Q_N [m^3/s] at valve_rated_pressure_drop
  double valve_rated_pressure_drop = 0;  // dp_N over both edges [Pa]
  double valve_bandwidth = 0;     // spool natural frequency [Hz]
  double valve_damping = 0;       // spool damping ratio [1]
  double laminar_pressure = 0;    // dp_lam [Pa]
  double relief_pressure = 0;     // cracking pressure p_rel of the port reliefs [Pa]
  double relief_conductance = 0;  // G_rel [m^3/(s Pa)]
  double initial_cap_pressure = 0;  // [Pa]
  double initial_rod_pressure = 0;  // [Pa]
  LuGreParams friction;

  // The plant's own table (the LuGre table is separate: LuGreParams::Specs()).
  static std::span<const ParamSpec> Specs();
  // Checks the rules that combine parameters (rod < bore, tank < supply, ...).
  static CylinderParams From(const ParamSet& cylinder, const ParamSet& friction);

  double cap_area() const;   // A_cap [m^2]
  double rod_area() const;   // A_rod, annulus [m^2]
  double valve_coefficient() const;  // k [m^3/(s sqrt(Pa))]
  // Cap pressure that holds hold_force [N] up with the rod chamber at initial_rod_pressure.
  double StaticCapPressure(double hold_force) const;
  // The largest static load the cylinder can hold while still raising the rod at `velocity`
  // [m/s] with the valve full open (what the supply edge then drops) [N].
  double MaxHoldForce(double velocity) const;
  // The largest static load that can still be lowered in control: above it, metering the cap out
  // while the supply fills the annulus drives the cap pressure past its relief [N].
  double MaxLoweringForce() const;
  // The cap pressure that lowering `force` [N] at steady speed reaches [Pa].
  double LoweringCapPressure(double force) const;
  // The supply that holds `force` while raising at `velocity` with the valve open [Pa].
  double HoldingSupplyPressure(double force, double velocity) const;
  // The smallest bore (rod kept) that holds and lowers `force` [m]; -1 if no bore up to 4x does.
  double RequiredBore(double force, double velocity) const;
};

struct CylinderState {
  double p_cap = 0;       // [Pa]
  double p_rod = 0;       // [Pa]
  double spool = 0;       // x_v [1]
  double spool_rate = 0;  // [1/s]
  double bristle = 0;     // LuGre z [m]

  // The layout in a flat array (plugin_state). Reset is Cylinder::InitialState(): the pressures
  // from the parameters (their table rows say 0), the spool and bristle at rest.
  static std::span<const StateField<CylinderState>> Fields();
  static constexpr int kSize = 5;
  void Save(double* out) const { SaveFields(Fields(), *this, out); }
  static CylinderState Load(const double* in) { return LoadFields(Fields(), in); }
};

struct CylinderInput {
  double x = 0;  // rod position [m]
  double v = 0;  // rod velocity [m/s]
  double u = 0;  // valve command [-1, 1]
  // Faults (faults.h): the supply pressure at the valve after a pump trip (0: the nominal, no
  // trip; with a trip a check valve keeps the chambers from draining into the pressure line),
  // a spool frozen where it is, and the blocking valves' opening (1 open, 0 shut: no valve flow).
  double supply_pressure = 0;
  bool spool_stuck = false;
  double block = 1;
};

struct ChamberFlows {
  double valve_cap = 0;   // into the cap chamber [m^3/s]
  double valve_rod = 0;   // into the rod chamber [m^3/s]
  double internal = 0;    // cap -> rod [m^3/s]
  double external_cap = 0, external_rod = 0;  // out to drain [m^3/s]
  double relief_cap = 0, relief_rod = 0;      // out through the port reliefs [m^3/s]
};

class Cylinder {
 public:
  // x_min, x_max: the mechanical stroke (the joint range). Throws ConfigError if the stroke is
  // empty. dt: the step that Step() advances (the spool's exact discretization depends on it).
  Cylinder(const CylinderParams& params, double x_min, double x_max, double dt);

  CylinderState InitialState() const;
  double CapVolume(double x) const;
  double RodVolume(double x) const;
  // The oil columns' spring on the rod at x, beta (A_cap^2 / V_cap + A_rod^2 / V_rod) [N/m]: the
  // rod force follows the pressures of the step's start, so this spring is stepped explicitly.
  double OilColumnStiffness(double x) const;
  // supply: the supply pressure after a pump trip (0: nominal, no trip; see CylinderInput).
  ChamberFlows Flows(const CylinderState& s, double p_cap, double p_rod, double spool,
                     double supply = 0) const;
  double HydraulicForce(const CylinderState& s) const;  // A_cap p_cap - A_rod p_rod [N]
  double FrictionForce(const CylinderState& s, double v) const;  // [N], opposes v
  double Force(const CylinderState& s, double v) const;  // on the rod, up positive [N]
  // Explicit pressure rates (p_cap', p_rod') at state s: what an explicit scheme would use.
  Eigen::Vector2d PressureRates(const CylinderState& s, double x, double v) const;

  // Advances s over one step dt to the end-of-step rod state in. Allocates nothing.
  CylinderState Step(const CylinderState& s, const CylinderInput& in,
                     ChamberFlows* flows = nullptr) const;

  const CylinderParams& params() const { return p_; }
  const LuGre& friction() const { return lugre_; }
  double dt() const { return dt_; }
  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }

 private:
  double Orifice(double dp) const;       // s(dp)
  double OrificeSlope(double dp) const;  // s'(dp)

  CylinderParams p_;
  LuGre lugre_;
  double x_min_, x_max_, dt_;
  double a_cap_, a_rod_, k_;
  Eigen::Matrix2d spool_phi_;    // exact spool transition over dt
  Eigen::Vector2d spool_gamma_;  // its input column
};

}  // namespace ahc

#endif  // AHC_CORE_HYDRAULICS_HYDRAULICS_H_
