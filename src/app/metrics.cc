#include "src/app/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "src/core/controller.h"
#include "src/core/params.h"

namespace ahc::app {
namespace {

// A rod within this distance of a range end is on the mechanical stop.
constexpr double kStopTolerance = 0.5e-3;  // [m]
// DNV's slack criterion: tension below 10% of the static tension.
constexpr double kSlackFraction = 0.1;

int SensorAdr(const mjModel* m, const char* name, int* id = nullptr) {
  const int s = mj_name2id(m, mjOBJ_SENSOR, name);
  if (id) *id = s;
  return s < 0 ? -1 : m->sensor_adr[s];
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double Rms(const std::vector<double>& v) {
  const double mu = Mean(v);
  double s = 0;
  for (double x : v) s += (x - mu) * (x - mu);
  return v.empty() ? 0 : std::sqrt(s / v.size());
}

nlohmann::json OrNull(bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

Metrics::Metrics(const mjModel* m, double settle) : settle_(settle) {
  crane_.adr = SensorAdr(m, "crane_tip_z");
  payload_.adr = SensorAdr(m, "payload_z");
  int piston_id = -1;
  piston_pos_.adr = SensorAdr(m, "piston_pos", &piston_id);
  piston_vel_.adr = SensorAdr(m, "piston_vel");
  int tension_id = -1;
  tension_.adr = SensorAdr(m, "cable_tension", &tension_id);

  if (piston_id >= 0 && m->sensor_objtype[piston_id] == mjOBJ_JOINT) {
    const int j = m->sensor_objid[piston_id];
    if (m->jnt_limited[j]) {
      has_stroke_ = true;
      stroke_min_ = m->jnt_range[2 * j];
      stroke_max_ = m->jnt_range[2 * j + 1];
    }
  }
  ReadBounds(m);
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
}

void Metrics::ReadBounds(const mjModel* m) {
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (!p || std::string(p->name) != "ahc.controller") continue;
    ParamSet set(ControllerParams::Specs(), "ahc.controller attribute ");
    for (const ParamSpec& spec : ControllerParams::Specs()) {
      const char* v = mj_getPluginConfig(m, i, std::string(spec.name).c_str());
      if (v && *v) set.Set(spec.name, v);
    }
    if (set.Text("kind") == "off") return;
    position_bound_ = std::max(std::abs(set.Real("position_min")), set.Real("position_max"));
    velocity_bound_ = std::max(std::abs(set.Real("velocity_min")), set.Real("velocity_max"));
    return;
  }
}

void Metrics::Sample(Channel& c, const mjtNum* sensordata) {
  if (c.adr >= 0) c.values.push_back(sensordata[c.adr]);
}

void Metrics::Add(double t, const mjtNum* sensordata) {
  if (t < settle_) return;
  Sample(crane_, sensordata);
  Sample(payload_, sensordata);
  Sample(piston_pos_, sensordata);
  Sample(piston_vel_, sensordata);
  Sample(tension_, sensordata);
  if (has_stroke_ && piston_pos_.adr >= 0) {
    const double x = sensordata[piston_pos_.adr];
    const bool on = x <= stroke_min_ + kStopTolerance || x >= stroke_max_ - kStopTolerance;
    if (on && !on_stop_) ++endstop_hits_;
    on_stop_ = on;
  }
  if (tension_.adr >= 0 && static_tension_ > 0) {
    const bool slack = sensordata[tension_.adr] < kSlackFraction * static_tension_;
    if (slack && !slack_) ++slack_events_;
    slack_ = slack;
  }
}

nlohmann::json Metrics::Finish() const {
  nlohmann::json j;
  const bool vessel = crane_.adr >= 0 && !crane_.values.empty();
  const bool payload = payload_.adr >= 0 && !payload_.values.empty();
  const double vessel_rms = vessel ? Rms(crane_.values) : 0;
  const double payload_rms = payload ? Rms(payload_.values) : 0;
  j["vessel_heave_rms"] = OrNull(vessel, vessel_rms);
  j["payload_heave_rms"] = OrNull(payload, payload_rms);
  j["heave_reduction"] = OrNull(vessel && payload && vessel_rms > 0,
                                vessel_rms > 0 ? 1.0 - payload_rms / vessel_rms : 0.0);
  double peak = 0;
  if (payload) {
    const double mu = Mean(payload_.values);
    for (double z : payload_.values) peak = std::max(peak, std::abs(z - mu));
  }
  j["payload_heave_peak"] = OrNull(payload, peak);

  auto minmax = [&](const Channel& c, const char* lo, const char* hi) {
    const bool ok = c.adr >= 0 && !c.values.empty();
    auto [mn, mx] = ok ? std::minmax_element(c.values.begin(), c.values.end())
                       : std::make_pair(c.values.end(), c.values.end());
    j[lo] = ok ? nlohmann::json(*mn) : nlohmann::json();
    j[hi] = ok ? nlohmann::json(*mx) : nlohmann::json();
  };
  minmax(piston_pos_, "piston_position_min", "piston_position_max");
  minmax(piston_vel_, "piston_velocity_min", "piston_velocity_max");
  // Bounds belong to the controller (ahc.controller); without one there are none.
  j["position_bound"] = OrNull(position_bound_ > 0, position_bound_);
  j["velocity_bound"] = OrNull(velocity_bound_ > 0, velocity_bound_);
  j["endstop_hits"] = has_stroke_ && piston_pos_.adr >= 0 ? nlohmann::json(endstop_hits_)
                                                          : nlohmann::json();
  minmax(tension_, "cable_tension_min", "cable_tension_max");
  const bool tension = tension_.adr >= 0 && !tension_.values.empty();
  j["cable_tension_mean"] = OrNull(tension, Mean(tension_.values));
  j["cable_tension_static"] = OrNull(static_tension_ > 0, static_tension_);
  j["dynamic_amplification"] =
      OrNull(tension && static_tension_ > 0,
             tension ? *std::max_element(tension_.values.begin(), tension_.values.end()) /
                           static_tension_
                     : 0.0);
  j["slack_events"] = tension && static_tension_ > 0 ? nlohmann::json(slack_events_)
                                                  : nlohmann::json();
  j["samples"] = crane_.values.size();
  return j;
}

}  // namespace ahc::app
