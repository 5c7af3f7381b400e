#include "src/app/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "plugin/config.h"
#include "src/app/roles.h"
#include "src/core/base/params.h"
#include "src/core/control/controller.h"
#include "src/core/hydraulics/hydraulics.h"
#include "src/core/rope/cable.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/studies/ideal.h"

namespace ahc::app {
namespace {

// A rod within this distance of a range end is on the mechanical stop.
constexpr double kStopTolerance = 0.5e-3;  // [m]

int SensorAdr(const mjModel* m, Role role, int* id = nullptr) {
  const int s = RoleSensor(m, role);
  if (id) *id = s;
  return s < 0 ? -1 : m->sensor_adr[s];
}

nlohmann::json OrNull(bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void Metrics::Channel::Extremes(double v) {
  min = seen ? std::min(min, v) : v;
  max = seen ? std::max(max, v) : v;
  seen = true;
}

void Metrics::Channel::Residual(double v) {
  rmin = count > 0 ? std::min(rmin, v) : v;
  rmax = count > 0 ? std::max(rmax, v) : v;
  ++count;
  const double delta = v - mean;
  mean += delta / count;
  m2 += delta * (v - mean);
}

Metrics::Metrics(const mjModel* m, double settle) : settle_(settle), dt_(m->opt.timestep) {
  crane_.adr = SensorAdr(m, Role::kCraneTip);
  payload_.adr = SensorAdr(m, Role::kPayload);
  swing_adr_ = {SensorAdr(m, Role::kCraneTipX), SensorAdr(m, Role::kCraneTipY),
                SensorAdr(m, Role::kPayloadX), SensorAdr(m, Role::kPayloadY)};
  contacts_adr_ = SensorAdr(m, Role::kPayloadContacts);
  contact_force_adr_ = SensorAdr(m, Role::kPayloadContactForce);
  int piston_id = -1;
  piston_pos_.adr = SensorAdr(m, Role::kPistonPos, &piston_id);
  piston_vel_.adr = SensorAdr(m, Role::kPistonVel);
  int tension_id = -1;
  tension_.adr = SensorAdr(m, Role::kTension, &tension_id);

  if (piston_id >= 0 && m->sensor_objtype[piston_id] == mjOBJ_JOINT) {
    const int j = m->sensor_objid[piston_id];
    if (m->jnt_limited[j]) {
      has_stroke_ = true;
      stroke_min_ = m->jnt_range[2 * j];
      stroke_max_ = m->jnt_range[2 * j + 1];
    }
    rod_weight_ = m->body_mass[m->jnt_bodyid[j]] * mju_norm3(m->opt.gravity);
  }
  fault_adr_ = RoleColumn(m, Role::kFault).adr;
  ReadBounds(m);
  ReadCapacity(m);
  velocity_ring_.assign(std::max(1L, std::lround(kAccelerationWindow / dt_)), 0.0);
  // Static tension: weight of the body that the rope's last site hangs, from the model's masses.
  if (tension_id >= 0 && m->sensor_type[tension_id] == mjSENS_PLUGIN) {
    const char* tendon_name = mj_getPluginConfig(m, m->sensor_plugin[tension_id], "tendon");
    const int tendon = tendon_name ? mj_name2id(m, mjOBJ_TENDON, tendon_name) : -1;
    if (tendon >= 0 && m->tendon_num[tendon] > 0) {
      const int last = m->tendon_adr[tendon] + m->tendon_num[tendon] - 1;
      if (m->wrap_type[last] == mjWRAP_SITE) {
        const int body = m->site_bodyid[m->wrap_objid[last]];
        static_tension_ = m->body_subtreemass[body] * mju_norm3(m->opt.gravity);
      }
    }
  }
  if (tension_id >= 0) ReadRope(m, tension_id);
  snap_adr_ = tension_.adr;
  const Column water_static = FindColumn(m, "static_tension");
  if (water_static.sensor >= 0 && payload_tension_.adr >= 0) {
    snap_adr_ = payload_tension_.adr;
    snap_static_adr_ = water_static.adr;
  }
}

// A rope with mass starts in static equilibrium: its tension at reset is the static one; its MBL
// is in its config (derived from the diameter by default).
void Metrics::ReadRope(const mjModel* m, int sensor) {
  if (m->sensor_type[sensor] != mjSENS_PLUGIN) return;
  const int instance = m->sensor_plugin[sensor];
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[instance]);
  if (p && std::string(p->name) == "ahc.cable") {
    mbl_ = RopeParams::From(plugin::ReadConfig(m, instance, RopeParams::Specs(), "ahc.cable")).mbl;
    return;
  }
  if (!p || std::string(p->name) != "ahc.rope") return;
  mjData* d = mj_makeData(m);
  if (!d) return;
  mj_forward(m, d);
  static_tension_ = d->sensordata[tension_.adr];
  mj_deleteData(d);
  mbl_ = WireRopeParams::From(plugin::ReadConfig(m, instance, WireRopeParams::Specs(), "ahc.rope"))
             .mbl;
  payload_tension_.adr = FindColumn(m, "payload_tension").adr;
  paid_out_adr_ = FindColumn(m, "paid_out").adr;
}

void Metrics::ReadBounds(const mjModel* m) {
  const int i = FirstInstance(m, "ahc.controller");
  if (i < 0) return;
  const ParamSet set = plugin::ReadConfig(m, i, ControllerParams::Specs(), "ahc.controller");
  if (set.Text("kind") == "off") return;
  position_min_ = set.Real("position_min");
  position_max_ = set.Real("position_max");
  velocity_min_ = set.Real("velocity_min");
  velocity_max_ = set.Real("velocity_max");
  position_bound_ = std::max(std::abs(position_min_), position_max_);
  velocity_bound_ = std::max(std::abs(velocity_min_), velocity_max_);
  acceleration_bound_ = set.Real("acceleration_max");
}

void Metrics::ReadCapacity(const mjModel* m) {
  const int i = FirstInstance(m, "ahc.cylinder");
  if (i < 0) return;
  const ParamSet cyl = plugin::ReadConfig(m, i, CylinderParams::Specs(), "ahc.cylinder");
  const ParamSet fric = plugin::ReadConfig(m, i, LuGreParams::Specs(), "ahc.cylinder");
  const CylinderParams p = CylinderParams::From(cyl, fric);
  // What the cylinder can hold with the valve in control: cap chamber at supply, rod chamber at
  // tank. Above it the valve has lost the rod (the load pushes oil back toward the supply until
  // the cap relief opens, at relief_capacity_).
  capacity_ = p.cap_area() * p.supply_pressure - p.rod_area() * p.tank_pressure;
  relief_capacity_ = p.cap_area() * p.relief_pressure - p.rod_area() * p.tank_pressure;
  relief_pressure_ = p.relief_pressure;
  p_cap_adr_ = RoleAddress(m, Role::kCapPressure);
  p_rod_adr_ = FindColumn(m, "p_rod").adr;
}

void Metrics::Add(double t, const mjtNum* sensordata) {
  const bool residual = t >= settle_;
  auto sample = [&](Channel& c) {
    if (c.adr < 0) return;
    const double v = sensordata[c.adr];
    c.Extremes(v);
    if (residual) c.Residual(v);
  };
  sample(crane_);
  // metrics.ideal: the heave at each multiple of ideal_dt_ (the first step at or after it).
  if (ideal_dt_ > 0 && crane_.adr >= 0 &&
      static_cast<double>(ideal_w_.size()) * ideal_dt_ <= t + 1e-9) {
    ideal_w_.push_back(sensordata[crane_.adr]);
  }
  if (fault_adr_ >= 0 && fault_time_ < 0 && sensordata[fault_adr_] > 0) {
    fault_code_ = static_cast<int>(sensordata[fault_adr_]);
    fault_time_ = t;
  }
  if (paid_out_adr_ >= 0) {
    paid_out_ = sensordata[paid_out_adr_];
    if (samples_ == 0) paid_out_start_ = paid_out_;
  }
  if (payload_.adr >= 0) {
    // About its descent: a winch's pay-out is not heave.
    const double z = sensordata[payload_.adr] + (paid_out_adr_ >= 0 ? paid_out_ - paid_out_start_ : 0);
    payload_.Extremes(z);
    if (residual) payload_.Residual(z);
  }
  AddSwingAndContacts(t, sensordata);
  sample(payload_tension_);
  sample(piston_pos_);
  sample(piston_vel_);
  sample(tension_);
  if (piston_pos_.adr >= 0) {
    const double x = sensordata[piston_pos_.adr];
    if (has_stroke_) {
      const bool on = x <= stroke_min_ + kStopTolerance || x >= stroke_max_ - kStopTolerance;
      if (on && !on_stop_) {
        ++endstop_hits_;
        hit_times_.push_back(t);
        // A hit the sea forced: during an overload, or within 2 s after one ended.
        if (overload_ || (last_overload_end_ >= 0 && t - last_overload_end_ <= 2.0)) {
          ++hits_after_overload_;
        }
      }
      on_stop_ = on;
    }
    if (position_bound_ > 0 && (x < position_min_ || x > position_max_)) {
      time_beyond_position_ += dt_;
    }
  }
  if (piston_vel_.adr >= 0) {
    const double v = sensordata[piston_vel_.adr];
    if (velocity_bound_ > 0 && (v < velocity_min_ || v > velocity_max_)) {
      time_beyond_velocity_ += dt_;
    }
    // Mean acceleration over the last window: (v(t) - v(t - window)) / window.
    const long n = static_cast<long>(velocity_ring_.size());
    double& slot = velocity_ring_[samples_ % n];
    if (samples_ >= n) {
      const double a = (v - slot) / (n * dt_);
      acceleration_max_ = std::max(acceleration_max_, std::abs(a));
      if (acceleration_bound_ > 0 && std::abs(a) > acceleration_bound_) {
        time_beyond_acceleration_ += dt_;
      }
    }
    slot = v;
  }
  ++samples_;
  if (residual && tension_.adr >= 0) {
    rainflow_.Add(sensordata[tension_.adr]);
    residual_time_ += dt_;
  }
  if (snap_adr_ >= 0 && static_tension_ > 0) {
    snaps_.Add(sensordata[snap_adr_],
               snap_static_adr_ >= 0 ? sensordata[snap_static_adr_] : static_tension_);
  }
  if (tension_.adr >= 0 && static_tension_ > 0) {
    const double tension = sensordata[tension_.adr];
    if (capacity_ > 0) {
      // The rope pulls the rod down with 2T (two falls) plus its weight; beyond what the cylinder
      // holds with its cap at supply, or while a chamber stands at its relief (lowering an
      // overrunning load drives the cap there well below that force: the reliefs, not the valve,
      // then move the rod).
      const bool relief = relief_pressure_ > 0 &&
                          ((p_cap_adr_ >= 0 && sensordata[p_cap_adr_] >= relief_pressure_) ||
                           (p_rod_adr_ >= 0 && sensordata[p_rod_adr_] >= relief_pressure_));
      const bool over = 2 * tension + rod_weight_ > capacity_ || relief;
      if (over && !overload_) {
        ++overload_events_;
        overload_times_.push_back(t);
      }
      if (!over && overload_) last_overload_end_ = t;
      overload_ = over;
    }
  }
}

void Metrics::AddSwingAndContacts(double t, const mjtNum* sensordata) {
  if (std::all_of(swing_adr_.begin(), swing_adr_.end(), [](int a) { return a >= 0; })) {
    // Horizontal offset from below the sheave (both from their reference pose), from t = 0.
    const double dx = sensordata[swing_adr_[2]] - sensordata[swing_adr_[0]];
    const double dy = sensordata[swing_adr_[3]] - sensordata[swing_adr_[1]];
    swing_max_ = std::max(swing_max_, std::hypot(dx, dy));
    has_swing_ = true;
    if (t >= settle_) {
      swing_x_.Residual(dx);
      swing_y_.Residual(dy);
    }
  }
  if (contacts_adr_ >= 0) {
    const bool touching = sensordata[contacts_adr_] > 0;
    if (touching && !in_contact_) ++impacts_;
    if (touching) contact_time_ += dt_;
    in_contact_ = touching;
  }
  if (contact_force_adr_ >= 0) {
    contact_force_max_ = std::max(contact_force_max_, mju_norm3(sensordata + contact_force_adr_));
  }
}

void Metrics::RecordIdeal(double dt, double duration) {
  ideal_dt_ = dt;
  ideal_w_.reserve(static_cast<size_t>(duration / dt) + 2);
}

// The offline optimum of this run's own heave with the controller's bounds, and the share of it
// the run reached (heave_reduction / ideal_reduction); null without a heave or a controller.
void Metrics::FinishIdeal(nlohmann::json* j) const {
  (*j)["ideal_reduction"] = nullptr;
  (*j)["ideal_ratio"] = nullptr;
  if (ideal_w_.size() < 4 || position_bound_ <= 0 || velocity_bound_ <= 0 ||
      acceleration_bound_ <= 0) {
    return;
  }
  IdealBounds b;
  b.position_min = position_min_, b.position_max = position_max_;
  b.velocity_min = velocity_min_, b.velocity_max = velocity_max_;
  b.acceleration_max = acceleration_bound_;
  const size_t first = static_cast<size_t>(std::ceil(settle_ / ideal_dt_ - 1e-9));
  if (first + 2 >= ideal_w_.size()) return;
  try {
    const IdealResult r = IdealTracking(ideal_w_, ideal_dt_, b);
    const double ideal = HeaveReduction(ideal_w_, r.x, first);
    (*j)["ideal_reduction"] = ideal;
    const nlohmann::json& run = (*j)["heave_reduction"];
    if (run.is_number() && ideal > 0) (*j)["ideal_ratio"] = run.get<double>() / ideal;
  } catch (const std::runtime_error& e) {
    (*j)["ideal_error"] = e.what();  // the solver's failure, named; the run's figures stand
  }
}

nlohmann::json Metrics::Finish() const {
  nlohmann::json j;
  const bool vessel = crane_.adr >= 0 && crane_.count > 0;
  const bool payload = payload_.adr >= 0 && payload_.count > 0;
  const double vessel_rms = crane_.StdDev();
  const double payload_rms = payload_.StdDev();
  j["vessel_heave_rms"] = OrNull(vessel, vessel_rms);
  j["payload_heave_rms"] = OrNull(payload, payload_rms);
  j["heave_reduction"] = OrNull(vessel && payload && vessel_rms > 0,
                                vessel_rms > 0 ? 1.0 - payload_rms / vessel_rms : 0.0);
  j["payload_heave_peak"] = OrNull(payload, payload_.Peak());
  j["payload_swing_max"] = OrNull(has_swing_, swing_max_);
  const double swing_rms = std::hypot(swing_x_.StdDev(), swing_y_.StdDev());
  j["payload_swing_rms"] = OrNull(has_swing_ && swing_x_.count > 0, swing_rms);
  j["payload_impacts"] = contacts_adr_ >= 0 ? nlohmann::json(impacts_) : nlohmann::json();
  j["payload_contact_time"] = OrNull(contacts_adr_ >= 0, contact_time_);
  j["payload_contact_force_max"] = OrNull(contact_force_adr_ >= 0, contact_force_max_);

  auto extremes = [&](const Channel& c, const char* lo, const char* hi) {
    j[lo] = OrNull(c.seen, c.min);
    j[hi] = OrNull(c.seen, c.max);
  };
  extremes(piston_pos_, "piston_position_min", "piston_position_max");
  extremes(piston_vel_, "piston_velocity_min", "piston_velocity_max");
  const bool accel = piston_vel_.adr >= 0 && samples_ > static_cast<long>(velocity_ring_.size());
  j["piston_acceleration_max"] = OrNull(accel, acceleration_max_);
  // Bounds belong to the controller (ahc.controller); without one there are none.
  j["position_bound"] = OrNull(position_bound_ > 0, position_bound_);
  j["velocity_bound"] = OrNull(velocity_bound_ > 0, velocity_bound_);
  j["acceleration_bound"] = OrNull(acceleration_bound_ > 0, acceleration_bound_);
  j["time_beyond_position_bound"] = OrNull(position_bound_ > 0, time_beyond_position_);
  j["time_beyond_velocity_bound"] = OrNull(velocity_bound_ > 0, time_beyond_velocity_);
  j["time_beyond_acceleration_bound"] = OrNull(acceleration_bound_ > 0, time_beyond_acceleration_);
  j["endstop_hits"] = has_stroke_ && piston_pos_.adr >= 0 ? nlohmann::json(endstop_hits_)
                                                          : nlohmann::json();
  j["endstop_hit_times"] = hit_times_;
  extremes(tension_, "cable_tension_min", "cable_tension_max");
  const bool tension = tension_.adr >= 0 && tension_.count > 0;
  j["cable_tension_mean"] = OrNull(tension, tension_.mean);
  j["cable_tension_static"] = OrNull(static_tension_ > 0, static_tension_);
  extremes(payload_tension_, "payload_tension_min", "payload_tension_max");
  j["rope_length_final"] = OrNull(paid_out_adr_ >= 0 && samples_ > 0, paid_out_);
  j["mbl_utilisation"] = OrNull(mbl_ > 0 && tension_.seen, tension_.max / mbl_);
  j["dynamic_amplification"] =
      OrNull(tension_.seen && static_tension_ > 0, tension_.max / static_tension_);
  const bool snaps = tension_.seen && static_tension_ > 0;
  SnapCounter counted = snaps_;
  counted.Finish();
  j["slack_events"] = snaps ? nlohmann::json(counted.slack_events()) : nlohmann::json();
  j["snap_events"] = snaps ? nlohmann::json(counted.snap_peaks().size()) : nlohmann::json();
  j["snap_peak_tensions"] = counted.snap_peaks();
  double snap_max = 0;
  for (double p : counted.snap_peaks()) snap_max = std::max(snap_max, p);
  j["snap_tension_max"] = OrNull(!counted.snap_peaks().empty(), snap_max);
  j["tension_std"] = OrNull(tension, tension_.StdDev());
  // Damage-equivalent ranges over N_eq = 1 cycle per second of the residual window.
  RainflowCounter rf = rainflow_;
  rf.Finish();
  const bool fatigue = tension && residual_time_ > 0;
  j["tension_del_m3"] = OrNull(fatigue, rf.Equivalent(0, residual_time_));
  j["tension_del_m5"] = OrNull(fatigue, rf.Equivalent(1, residual_time_));
  j["cylinder_capacity"] = OrNull(capacity_ > 0, capacity_);
  j["cylinder_relief_capacity"] = OrNull(relief_capacity_ > 0, relief_capacity_);
  const bool overload = tension_.seen && static_tension_ > 0 && capacity_ > 0;
  j["overload_events"] = overload ? nlohmann::json(overload_events_) : nlohmann::json();
  j["overload_times"] = overload_times_;
  j["endstop_hits_after_overload"] = overload ? nlohmann::json(hits_after_overload_)
                                              : nlohmann::json();
  j["endstop_hits_within_capacity"] =
      overload && has_stroke_ && piston_pos_.adr >= 0
          ? nlohmann::json(endstop_hits_ - hits_after_overload_) : nlohmann::json();
  j["fault"] = fault_adr_ >= 0 ? nlohmann::json(FaultName(fault_code_)) : nlohmann::json();
  j["fault_detected_time"] = OrNull(fault_time_ >= 0, fault_time_);
  j["samples"] = crane_.count;
  if (ideal_dt_ > 0) FinishIdeal(&j);
  return j;
}

}  // namespace ahc::app
