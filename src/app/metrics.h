// Run metrics (design note section 6). Safety figures (end-stop hits, the rod's extremes, time
// beyond each bound, the 100 ms acceleration, tension extremes, slack and overload events) count
// over the whole run from t = 0; the residual statistics (*_rms, heave_reduction,
// payload_heave_peak) over t >= settle. With a winch (ahc.rope's paid_out) the payload heave is
// taken about its descent: its height plus the rope paid out since t = 0.
#ifndef AHC_APP_METRICS_H_
#define AHC_APP_METRICS_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "src/core/rope/fatigue.h"

namespace ahc::app {


class Metrics {
 public:
  // Resolves the sensors by role (roles.h), the payload weight, the controller's bounds and the
  // cylinder's capacity from m. Missing sensors give null metrics (ahc run refuses such a model).
  Metrics(const mjModel* m, double settle);

  // sensordata of the state at time t (called once per model step, t = k dt).
  void Add(double t, const mjtNum* sensordata);
  // metrics.ideal: also record the crane-tip heave every dt [s] (room for duration [s] reserved
  // here), so that Finish solves the offline optimum on it (src/core/studies/ideal.h, the controller's
  // bounds) and reports ideal_reduction and ideal_ratio.
  void RecordIdeal(double dt, double duration);
  // All metric keys; time keys are filled by the caller.
  nlohmann::json Finish() const;

  // Averaging window of piston_acceleration_max [s].
  static constexpr double kAccelerationWindow = 0.1;

 private:
  // One signal: its extremes over the whole run, and its residual (t >= settle) statistics
  // streamed (Welford's mean and variance, the extremes): constant memory in the duration.
  struct Channel {
    int adr = -1;
    double min = 0, max = 0;  // whole run
    bool seen = false;
    long count = 0;           // residual samples
    double mean = 0, m2 = 0;  // residual mean and sum of squared deviations
    double rmin = 0, rmax = 0;
    void Extremes(double v);
    void Residual(double v);
    double StdDev() const { return count > 0 ? std::sqrt(m2 / count) : 0.0; }
    // The largest deviation from the residual mean.
    double Peak() const { return count > 0 ? std::max(rmax - mean, mean - rmin) : 0.0; }
  };
  void ReadBounds(const mjModel* m);    // from the ahc.controller block, if any
  void ReadCapacity(const mjModel* m);  // from the ahc.cylinder the rod joint carries, if any

  double settle_, dt_;
  Channel crane_, payload_, piston_pos_, piston_vel_, tension_;
  // The payload's swing: crane_tip_x, crane_tip_y, payload_x, payload_y (-1: absent).
  std::array<int, 4> swing_adr_{-1, -1, -1, -1};
  double swing_max_ = 0;  // [m] whole run
  bool has_swing_ = false;
  Channel swing_x_, swing_y_;  // the offset's components (residual: the swing's RMS about its mean)
  // The payload's contacts with the vessel: count and net force sensors (-1: absent).
  int contacts_adr_ = -1, contact_force_adr_ = -1;
  int impacts_ = 0;
  bool in_contact_ = false;
  double contact_force_max_ = 0, contact_time_ = 0;
  void AddSwingAndContacts(double t, const mjtNum* sensordata);
  double stroke_min_ = 0, stroke_max_ = 0;
  bool has_stroke_ = false;
  double static_tension_ = -1;
  // The rope with mass (ahc.rope): tension at the payload, paid-out length, breaking load.
  Channel payload_tension_;
  int paid_out_adr_ = -1;
  double paid_out_ = 0, paid_out_start_ = 0, mbl_ = -1;
  void ReadRope(const mjModel* m, int tension_sensor);
  double position_bound_ = -1, velocity_bound_ = -1, acceleration_bound_ = -1;
  double position_min_ = 0, position_max_ = 0, velocity_min_ = 0, velocity_max_ = 0;
  double capacity_ = -1, relief_capacity_ = -1;  // A_cap p_s (p_relief) - A_rod p_t [N]
  double relief_pressure_ = -1;                    // the chambers' reliefs [Pa]
  int p_cap_adr_ = -1, p_rod_adr_ = -1;            // the chamber pressures (-1: not logged)
  double rod_weight_ = 0;                          // m_rod g [N]
  int endstop_hits_ = 0, overload_events_ = 0, hits_after_overload_ = 0;
  bool on_stop_ = false, overload_ = false;
  // Slack and snap (DNV): on the payload tension against its static tension now where the
  // model has water (its static_tension column), else on the rope tension against its static.
  SnapCounter snaps_;
  int snap_adr_ = -1, snap_static_adr_ = -1;
  // Fatigue of the rope tension (t >= settle): rainflow, S-N slopes 3 and 5.
  RainflowCounter rainflow_;
  double residual_time_ = 0;
  double last_overload_end_ = -1;  // time the last overload ended (-1: none yet)
  double time_beyond_position_ = 0, time_beyond_velocity_ = 0, time_beyond_acceleration_ = 0;
  std::vector<double> velocity_ring_;  // the last window of piston velocities
  long samples_ = 0;
  double acceleration_max_ = 0;
  std::vector<double> hit_times_, overload_times_;
  // metrics.ideal: the crane-tip heave every ideal_dt_ from t = 0 (ideal_dt_ 0: off).
  double ideal_dt_ = 0;
  std::vector<double> ideal_w_;
  void FinishIdeal(nlohmann::json* j) const;
  // The detected fault (src/core/control/faults.h): the first one and when.
  int fault_adr_ = -1, fault_code_ = 0;
  double fault_time_ = -1;
};

}  // namespace ahc::app

#endif  // AHC_APP_METRICS_H_
