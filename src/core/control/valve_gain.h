// Online estimate of the servo valve's flow gain relative to the controller's nominal valve,
// theta = Q_plant / Q_nominal at the same spool opening and pressure drops: the one parameter of
// the hydraulic plant the VS law is most sensitive to (eq. (39) divides by f4, which theta scales).
//
// The force model of eq. (1)-(3) in force units, with the nominal stiffnesses h = beta / V:
//   x3' = theta f4(x, p, xv) xv - f3 - f5,   x3 = A_cap p_cap - A_rod p_rod,
// so over a tick (trapezoid on the measured signals; xv the measured spool, LVDT)
//   y = x3(t) - x3(t - tc) + (f3 + f5) tc = theta phi,   phi = f4 xv tc.
// y and phi are summed over blocks of `block` seconds (the pressure transients of the valve's
// own dynamics average out) and theta is the exponentially weighted least-squares fit of the
// blocks (recursive least squares with forgetting, Ljung, System Identification, 2nd ed., 11.2;
// the adaptive hydraulic law of Yao et al., IEEE/ASME Trans. Mechatronics 5(1), 2000, adapts
// the same flow gain), regularised toward 1 by a prior worth `prior` of spool opening held over
// the forgetting time and projected onto [min, max]:
//   S_yphi <- l S_yphi + Y Phi,  S_phiphi <- l S_phiphi + Phi^2,  l = exp(-block / time),
//   theta = clamp((S_yphi + R) / (S_phiphi + R), min, max).
// Because x3 changes little against the integrated flows, theta is the flow balance
// (A v + V p' / beta) / Q_nominal: a wrong nominal bulk modulus barely biases it. A supply
// pressure off its nominal is measured (the supply transducer) and enters f4 directly.
#ifndef AHC_CORE_CONTROL_VALVE_GAIN_H_
#define AHC_CORE_CONTROL_VALVE_GAIN_H_

namespace ahc {

struct ValveGainParams {
  bool adapt = true;
  double time = 10;      // forgetting time [s]
  double block = 0.05;   // block length [s]
  double min = 0.5, max = 2.0;  // projection [1]
  double prior = 0.005;  // prior weight, as a spool opening held over `time` [1]
};

// The estimator's state, stored in the controller's flat state (ControllerState gain_*).
struct ValveGainState {
  double gain = 1;              // theta [1]
  double s_yphi = 0, s_phiphi = 0;  // weighted sums [N^2]
  double y = 0, phi = 0;        // the open block's sums [N]
  double ticks = 0;             // ticks in the open block
  double x3 = 0, drift = 0, flow = 0;  // the last tick's x3 [N], f3 + f5 [N/s], f4 xv [N/s]
  double primed = 0;            // 1 once the last tick's values are there
};

class ValveGainEstimator {
 public:
  ValveGainEstimator() = default;
  // tc: the control period [s]; flow_scale: f4 of the nominal valve fully open at mid-stroke
  // and half the supply across each land [N/s] (scales the prior).
  ValveGainEstimator(const ValveGainParams& p, double tc, double flow_scale);
  // One tick. active: the valve is the law's and nothing else moves the oil (no fault, blocking
  // valves open); otherwise the block is dropped and the estimate held. Returns theta.
  double Step(const ValveGainState& s, double x3, double drift, double flow, bool active,
              ValveGainState* next) const;
  const ValveGainParams& params() const { return p_; }
  // Whether the fit rests on data rather than on its prior: S_phiphi (ValveGainState's
  // s_phiphi) at least `times` R.
  bool Excited(double s_phiphi, double times) const { return s_phiphi >= times * prior_; }

 private:
  ValveGainParams p_;
  double tc_ = 0;
  long block_ticks_ = 1;
  double forget_ = 1;
  double prior_ = 0;  // R [N^2]
};

}  // namespace ahc

#endif  // AHC_CORE_CONTROL_VALVE_GAIN_H_
