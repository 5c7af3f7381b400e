#include "src/app/monitor.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/app/model.h"
#include "src/core/base/params.h"
#include "src/core/rope/wire_rope.h"

namespace ahc::app {
namespace {

std::string Name(const mjModel* m, mjtObj type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n && *n ? n : "#" + std::to_string(id);
}

// The sensors of plugin instance i, first value of each.
std::vector<int> InstanceSensors(const mjModel* m, int i) {
  std::vector<int> adr;
  for (int s = 0; s < m->nsensor; ++s) {
    if (m->sensor_type[s] == mjSENS_PLUGIN && m->sensor_plugin[s] == i) {
      adr.push_back(m->sensor_adr[s]);
    }
  }
  return adr;
}

int TendonSite(const mjModel* m, int tendon, int k) {
  const int adr = m->tendon_adr[tendon] + k;
  return m->wrap_type[adr] == mjWRAP_SITE ? m->wrap_objid[adr] : -1;
}

}  // namespace

void CheckSimulationWarnings(const mjModel* m, const mjData* d, double t) {
  struct Kind {
    int warning;
    const char* what;
    mjtObj obj;
  };
  static constexpr Kind kKinds[] = {{mjWARN_BADQPOS, "position (qpos)", mjOBJ_JOINT},
                                    {mjWARN_BADQVEL, "velocity (qvel)", mjOBJ_DOF},
                                    {mjWARN_BADQACC, "acceleration (qacc)", mjOBJ_DOF},
                                    {mjWARN_BADCTRL, "control (ctrl)", mjOBJ_ACTUATOR}};
  for (const Kind& k : kKinds) {
    if (d->warning[k.warning].number == 0) continue;
    const int index = d->warning[k.warning].lastinfo;
    std::string name = "index " + std::to_string(index);
    if (k.obj == mjOBJ_DOF && index >= 0 && index < m->nv) {
      const char* j = mj_id2name(m, mjOBJ_JOINT, m->dof_jntid[index]);
      name = std::string("joint \"") + (j ? j : "?") + "\" (dof " + std::to_string(index) + ")";
    } else if (k.obj == mjOBJ_ACTUATOR && index >= 0 && index < m->nu) {
      const char* a = mj_id2name(m, mjOBJ_ACTUATOR, index);
      name = std::string("actuator \"") + (a ? a : "?") + "\"";
    }
    Failure f;
    f.quantity = std::string(k.what) + " at " + name;
    f.time = t;
    f.value = std::nan("");
    f.limit = std::nan("");
    f.message = "simulation diverged at t = " + FormatNumber(t) + " s: MuJoCo found a NaN, Inf " +
                "or huge " + k.what + " at " + name + " and reset the state (the model's " +
                "timestep or an input is out of hand)";
    throw SimulationError(f);
  }
}

void MonitoredStep(const mjModel* m, mjData* d, Monitor* monitor) {
  const double t = d->time;
  monitor->Before(d);
  mj_step(m, d);
  CheckSimulationWarnings(m, d, t);
  monitor->After(m, d, t);
}

nlohmann::json FailureJson(const Failure& f) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"quantity", f.quantity}, {"time", f.time},       {"value", number(f.value)},
          {"limit", number(f.limit)}, {"unit", f.unit}, {"message", f.message}};
}

Monitor::Monitor(const mjModel* m, const ValidityParams& p) : p_(p), dt_(m->opt.timestep) {
  qpos_.assign(m->nq, 0.0);
  qvel_.assign(m->nv, 0.0);
  mean_velocity_.assign(m->nv, 0.0);
  hung_force_.assign(m->nv, 0.0);
  jac_.assign(6 * m->nv, 0.0);
  ReadRopes(m);
  // The bodies hung off the vessel: outside the kinematic tree of the ahc.vessel's joint.
  int vessel_root = -1;
  for (int i = 0; i < m->nplugin && vessel_root < 0; ++i) {
    const mjpPlugin* pl = mjp_getPluginAtSlot(m->plugin[i]);
    if (!pl || std::string(pl->name) != "ahc.vessel") continue;
    const ParamSet map = plugin::ReadConfig(m, i, plugin::kVesselMapping, "ahc.vessel");
    const int j = mj_name2id(m, mjOBJ_JOINT, map.Text("joint").c_str());
    if (j >= 0) vessel_root = m->body_rootid[m->jnt_bodyid[j]];
  }
  hung_dof_.assign(m->nv, false);
  const double g = mju_norm3(m->opt.gravity);
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] == vessel_root || m->body_mass[b] <= 0) continue;
    bodies_.push_back(b);
    hung_weight_ += m->body_mass[b] * g;
    for (int k = 0; k < m->body_dofnum[b]; ++k) hung_dof_[m->body_dofadr[b] + k] = true;
  }
  for (int a = 0; a < m->nactuator && rod_joint_ < 0; ++a) {
    const int inst = m->actuator_plugin[a];
    const mjpPlugin* pl = inst >= 0 ? mjp_getPluginAtSlot(m->plugin[inst]) : nullptr;
    if (pl && std::string(pl->name) == "ahc.cylinder" && m->actuator_trntype[a] == mjTRN_JOINT) {
      rod_joint_ = m->actuator_trnid[2 * a];
    }
  }
}

void Monitor::ReadRopes(const mjModel* m) {
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* pl = mjp_getPluginAtSlot(m->plugin[i]);
    const std::string name = pl ? pl->name : "";
    Rope r;
    if (name == "ahc.cable") {
      r.massless = true;
      r.cable = RopeParams::From(plugin::ReadConfig(m, i, RopeParams::Specs(), "ahc.cable"));
      if (r.cable.derived_length()) {
        r.cable.unstretched_length = DerivedAttributes(m, i).at("unstretched_length");
      }
      r.ea = r.cable.ea;
      r.mbl = r.cable.mbl;
      r.length = r.cable.unstretched_length;
      const ParamSet map = plugin::ReadConfig(m, i, plugin::kCableMapping, "ahc.cable");
      r.tendon = mj_name2id(m, mjOBJ_TENDON, map.Text("tendon").c_str());
      if (r.tendon < 0) continue;
      r.start_site = TendonSite(m, r.tendon, 0);
      r.hook_site = TendonSite(m, r.tendon, m->tendon_num[r.tendon] - 1);
      r.tension_adr = InstanceSensors(m, i);
    } else if (name == "ahc.rope") {
      const WireRopeParams w =
          WireRopeParams::From(plugin::ReadConfig(m, i, WireRopeParams::Specs(), "ahc.rope"));
      r.ea = w.ea;
      r.mbl = w.mbl;
      const ParamSet map = plugin::ReadConfig(m, i, plugin::kRopeMapping, "ahc.rope");
      r.tendon = mj_name2id(m, mjOBJ_TENDON, map.Text("tendon").c_str());
      if (r.tendon < 0) continue;
      r.start_site = TendonSite(m, r.tendon, m->tendon_num[r.tendon] - 1);  // the exit point
      r.hook_site = mj_name2id(m, mjOBJ_SITE, map.Text("hook").c_str());
      // Its sensor: cable_tension, payload_tension, paid_out (plugin::kRopeQuantities).
      for (int adr : InstanceSensors(m, i)) {
        r.tension_adr.insert(r.tension_adr.end(), {adr, adr + 1});
        r.paid_out_adr = adr + 2;
      }
    } else {
      continue;
    }
    ropes_.push_back(r);
  }
}

void Monitor::Before(const mjData* d) {
  std::copy(d->qpos, d->qpos + qpos_.size(), qpos_.begin());
  std::copy(d->qvel, d->qvel + qvel_.size(), qvel_.begin());
}

void Monitor::After(const mjModel* m, const mjData* d, double t) {
  CheckRopes(m, d, t);
  CheckRod(m, t);
  CheckEnergy(m, d, t);
  ++steps_;
}

void Monitor::Fail(std::string quantity, std::string unit, double t, double value, double limit,
                   const std::string& why) const {
  Failure f;
  f.quantity = std::move(quantity);
  f.unit = std::move(unit);
  f.time = t;
  f.value = value;
  f.limit = limit;
  f.message = "the run left what the scene can physically do: " + f.quantity + " = " +
              FormatFigure(value, 6) + " " + f.unit + " at t = " + FormatNumber(t) +
              " s, beyond its limit " + FormatFigure(limit, 6) + " " + f.unit + ": " + why;
  throw SimulationError(f);
}

void Monitor::CheckRopes(const mjModel* m, const mjData* d, double t) {
  for (Rope& r : ropes_) {
    CheckReach(m, d, t, r);
    const double length = d->ten_length[r.tendon], rate = d->ten_velocity[r.tendon];
    if (steps_ > 0) {
      const double change = length - r.last_length;
      const double expected = 0.5 * (rate + r.last_rate) * dt_;
      path_jump_max_ = std::max(path_jump_max_, std::abs(change - expected));
      if (std::abs(change - expected) > p_.path_jump) {
        Fail("rope path length change in one step (tendon \"" +
                 Name(m, mjOBJ_TENDON, r.tendon) + "\")",
             "m", t, change, p_.path_jump,
             "its rate accounts for " + FormatFigure(expected) + " m: the tendon's path jumped "
             "(a wrap changed side or left its sheave) or what it runs between jumped, so it no "
             "longer follows a rope");
      }
    }
    r.last_length = length;
    r.last_rate = rate;
    for (int adr : r.tension_adr) {
      const double tension = d->sensordata[adr];
      tension_ratio_max_ = std::max(tension_ratio_max_, tension / r.mbl);
      if (tension > p_.tension_fraction * r.mbl) {
        Fail("rope tension (tendon \"" + Name(m, mjOBJ_TENDON, r.tendon) + "\")", "N", t,
             tension, p_.tension_fraction * r.mbl,
             "above the rope's minimum breaking load (" + FormatFigure(r.mbl) +
                 " N): the rope would have broken");
      }
    }
  }
}

void Monitor::CheckReach(const mjModel* m, const mjData* d, double t, Rope& r) {
  // (A rope with mass and no sensor of its own gives no paid-out length to measure against.)
  if (r.start_site < 0 || r.hook_site < 0 || (!r.massless && r.paid_out_adr < 0)) return;
  mjtNum gap[3];
  mju_sub3(gap, d->site_xpos + 3 * r.hook_site, d->site_xpos + 3 * r.start_site);
  const double distance = mju_norm3(gap);
  // A massless rope from its anchor: its whole length. One with mass from the exit point: the
  // paid-out length and what the in-air part can give up (all its length beyond the path it
  // takes now), all of it stretched to the breaking load.
  double paid = r.length, reach = r.length * (1 + r.mbl / r.ea);
  if (!r.massless) {
    const double air = d->ten_length[r.tendon];
    if (r.air_l0 < 0) r.air_l0 = air / (1 + d->sensordata[r.tension_adr[0]] / r.ea);
    paid = d->sensordata[r.paid_out_adr] + r.air_l0;
    reach = paid * (1 + r.mbl / r.ea) - air;
  }
  reach_ratio_max_ = std::max(reach_ratio_max_, distance / reach);
  if (distance <= reach) return;
  Fail("payload distance from the rope's start (site \"" + Name(m, mjOBJ_SITE, r.start_site) +
           "\" to \"" + Name(m, mjOBJ_SITE, r.hook_site) + "\")",
       "m", t, distance, reach,
       "farther than the rope (" + FormatFigure(paid) + " m unstretched, less the path it takes "
       "on deck) reaches stretched to its breaking load");
}

void Monitor::CheckRod(const mjModel* m, double t) {
  if (rod_joint_ < 0 || !m->jnt_limited[rod_joint_]) return;
  const double q = qpos_[m->jnt_qposadr[rod_joint_]];
  const double lo = m->jnt_range[2 * rod_joint_], hi = m->jnt_range[2 * rod_joint_ + 1];
  const double over = std::max({lo - q, q - hi, 0.0});
  overtravel_max_ = std::max(overtravel_max_, over);
  if (over > p_.endstop_overtravel) {
    Fail("rod position past its end stop (joint \"" + Name(m, mjOBJ_JOINT, rod_joint_) + "\")",
         "m", t, q, q > hi ? hi + p_.endstop_overtravel : lo - p_.endstop_overtravel,
         "the stop's range is [" + FormatNumber(lo) + ", " + FormatNumber(hi) +
             "] m; no force the cylinder and the rope can give pushes the rod this far into it");
  }
}

Monitor::Energy Monitor::HungEnergy(const mjModel* m, const mjData* d) const {
  Energy e;
  for (int b : bodies_) {
    mjtNum v[6];  // rotation, translation at the centre of mass, world axes
    mj_objectVelocity(m, d, mjOBJ_BODY, b, v, 0);
    const mjtNum* r = d->ximat + 9 * b;
    const mjtNum* inertia = m->body_inertia + 3 * b;
    double spin = 0;  // omega^T R diag(I) R^T omega
    for (int k = 0; k < 3; ++k) {
      const double wk = r[k] * v[0] + r[3 + k] * v[1] + r[6 + k] * v[2];
      spin += inertia[k] * wk * wk;
    }
    e.kinetic += 0.5 * (m->body_mass[b] * mju_dot3(v + 3, v + 3) + spin);
    e.potential -= m->body_mass[b] * mju_dot3(m->opt.gravity, d->xipos + 3 * b);
  }
  for (const Rope& r : ropes_) {
    const double stretch = d->ten_length[r.tendon] - r.cable.unstretched_length;
    if (r.massless && stretch > 0) e.elastic += 0.5 * r.cable.stiffness() * stretch * stretch;
  }
  return e;
}

// The work put into the hung bodies and the massless ropes over the step from t: through each
// massless rope, its tension times the length the vessel's side (the pulley, the sheaves, the
// winch) lengthens it by; every other force on the hung bodies (water, contacts, a rope with
// mass, applied forces) times their displacement. Each force of the step on the step's mean
// velocity (v(t) + v(t + dt)) / 2: exactly what semi-implicit Euler gives the kinetic energy, so
// a contact's impulse is booked as it acts. Gravity is in the energy.
double Monitor::StepWork(const mjModel* m, const mjData* d) {
  for (int i = 0; i < m->nv; ++i) {
    mean_velocity_[i] = 0.5 * (qvel_[i] + d->qvel[i]);
    hung_force_[i] = hung_dof_[i] ? d->qfrc_passive[i] + d->qfrc_actuator[i] +
                                        d->qfrc_applied[i] + d->qfrc_constraint[i]
                                  : 0.0;
  }
  double work = 0;
  for (const Rope& r : ropes_) {
    if (!r.massless) continue;
    const double tension =
        RopeTension(r.cable, d->ten_length[r.tendon], d->ten_velocity[r.tendon]);
    const int adr = m->ten_J_rowadr[r.tendon];
    double vessel_rate = 0;  // dL/dt from the vessel's dofs
    for (int k = 0; k < m->ten_J_rownnz[r.tendon]; ++k) {
      const int dof = m->ten_J_colind[adr + k];
      if (hung_dof_[dof]) {
        hung_force_[dof] += tension * d->ten_J[adr + k];  // the plugin's -T J, taken out
      } else {
        vessel_rate += d->ten_J[adr + k] * mean_velocity_[dof];
      }
    }
    work += tension * vessel_rate * dt_;
  }
  for (int b : bodies_) {  // forces applied at the centre of mass (xfrc_applied), rarely any
    const mjtNum* f = d->xfrc_applied + 6 * b;
    if (mju_norm(f, 6) == 0) continue;
    mj_jacBodyCom(m, d, jac_.data(), jac_.data() + 3 * m->nv, b);
    for (int i = 0; i < m->nv; ++i) {
      for (int k = 0; k < 3; ++k) {
        hung_force_[i] += jac_[k * m->nv + i] * f[k] + jac_[(3 + k) * m->nv + i] * f[3 + k];
      }
    }
  }
  for (int i = 0; i < m->nv; ++i) work += hung_force_[i] * mean_velocity_[i] * dt_;
  return work;
}

void Monitor::CheckEnergy(const mjModel* m, const mjData* d, double t) {
  if (bodies_.empty()) return;
  const Energy e = HungEnergy(m, d);
  audit_.Add(e.kinetic + e.potential + e.elastic, StepWork(m, d));
  energy_scale_ = std::max(energy_scale_, e.kinetic + e.elastic);
  const double limit = Tolerance();
  energy_ratio_max_ = std::max(energy_ratio_max_, audit_.excess() / limit);
  if (audit_.excess() > limit) {
    Fail("energy of the bodies hung off the vessel beyond the work put in", "J", t,
         audit_.excess(), limit,
         "energy from nowhere: the integration is unstable (a rope, a contact or a force too "
         "stiff for the timestep " + FormatNumber(dt_) + " s)");
  }
}

double Monitor::Tolerance() const {
  return std::max(p_.energy_fraction * energy_scale_, p_.energy_floor_height * hung_weight_);
}

nlohmann::json Monitor::Summary() const {
  return {{"monitor_energy_excess_max", audit_.excess_max()},
          {"monitor_energy_tolerance", bodies_.empty() ? 0.0 : Tolerance()},
          {"monitor_energy_ratio_max", energy_ratio_max_},
          {"monitor_path_jump_max", path_jump_max_},
          {"monitor_tension_ratio_max", tension_ratio_max_},
          {"monitor_reach_ratio_max", reach_ratio_max_},
          {"monitor_endstop_overtravel_max", overtravel_max_}};
}

}  // namespace ahc::app
