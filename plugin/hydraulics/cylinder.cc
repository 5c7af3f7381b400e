#include "plugin/hydraulics/cylinder.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/control/controller.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cylinder";

void StoreState(const CylinderState& s, mjtNum* out) {
  out[0] = s.p_cap;
  out[1] = s.p_rod;
  out[2] = s.spool;
  out[3] = s.spool_rate;
  out[4] = s.bristle;
}

}  // namespace

namespace {

// The static load on the rod at the reference pose and what it carries.
struct RodStatics {
  double force = 0;         // hydraulic force that holds the rod still [N]
  double rod_mass = 0;      // the rod body's subtree mass [kg]
  double reflected = 0;     // sum (dL/dx)^2 m_payload [kg]
  double payload_mass = 0;  // hung mass [kg] (the first rope over the rod)
  double ratio = 0;         // dL/dx of that rope [1]
  double rope_stiffness = 0, rope_damping = 0;  // EA / L0 [N/m], c [N s/m] of that rope
};

RodStatics ReferenceStatics(const mjModel* m, int joint) {
  const ReferencePose ref(m);
  const mjData* d = ref.data();
  RodStatics st;
  const int body = m->jnt_bodyid[joint], dof = m->jnt_dofadr[joint];
  st.rod_mass = m->body_subtreemass[body];
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (!p || std::string(p->name) != "ahc.cable") continue;
    const RopeStatics rope = Cable::Statics(m, d, i);
    double j = 0;
    const int adr = m->ten_J_rowadr[rope.tendon];
    for (int k = 0; k < m->ten_J_rownnz[rope.tendon]; ++k) {
      if (m->ten_J_colind[adr + k] == dof) j = d->ten_J[adr + k];
    }
    if (j == 0) continue;
    st.force += rope.tension * j;
    const double hung = m->body_subtreemass[rope.hung_body];
    st.reflected += j * j * hung;
    if (st.ratio == 0) {
      st.ratio = j;
      st.payload_mass = hung;
      st.rope_stiffness = rope.rope.stiffness();
      st.rope_damping = rope.rope.damping;
    }
  }
  // The rod's own weight along the joint axis (kinematics at qpos0 are in d).
  st.force -= st.rod_mass * mju_dot3(m->opt.gravity, d->xaxis + 3 * joint);
  return st;
}

// Refuses a load the cylinder cannot hold while raising the rod at v_up with the valve open.
void CheckCapacity(const CylinderParams& p, const RodStatics& st, double v_up,
                   const std::string& what) {
  const double hold = p.MaxHoldForce(v_up);
  const double lower = p.relief_conductance > 0 ? p.MaxLoweringForce() : INFINITY;
  const double max_force = std::min(hold, lower);
  if (st.force <= max_force) return;
  const double g = 9.81;
  std::string msg = what + ": the static load " + FormatNumber(std::round(st.force)) +
                    " N is more than the " + FormatNumber(std::round(max_force)) + " N this " +
                    "cylinder " +
                    (hold <= lower ? "holds while still raising the rod at " + FormatNumber(v_up) +
                                         " m/s"
                                   : "can lower in control (beyond it the cap pressure reaches "
                                     "its relief, " + FormatNumber(p.relief_pressure) + " Pa, "
                                     "while the valve fills the annulus from the supply)") +
                    " (bore " + FormatNumber(p.bore_diameter) + " m, supply " +
                    FormatNumber(p.supply_pressure) + " Pa)";
  if (st.ratio > 0) {
    const double max_payload = (max_force - (st.force - st.ratio * st.payload_mass * g)) /
                               (st.ratio * g);
    msg += "; it can hold a payload of at most " + FormatNumber(std::round(max_payload)) +
           " kg (this one is " + FormatNumber(st.payload_mass) + " kg)";
  }
  // What would do: the supply (holding) or relief (lowering) at this bore, or the bore.
  if (hold <= lower) {
    const double supply = p.HoldingSupplyPressure(st.force, v_up);
    msg += "; it needs supply_pressure >= " + FormatNumber(std::ceil(supply / 1e5) * 1e5) + " Pa";
  } else {
    const double relief = p.LoweringCapPressure(st.force);
    msg += "; it needs relief_pressure >= " + FormatNumber(std::ceil(relief / 1e5) * 1e5) + " Pa";
  }
  const double bore = p.RequiredBore(st.force, v_up);
  msg += bore > 0 ? ", or bore_diameter >= " + FormatNumber(bore) + " m"
                  : " (no larger bore helps with this valve: its flow at v_up limits it; a "
                    "larger valve_rated_flow is needed too)";
  FailConfig(msg);
}

}  // namespace

std::unique_ptr<CylinderActuator> CylinderActuator::Create(const mjModel* m, int instance) {
  const ParamSet cyl = ReadConfig(m, instance, CylinderParams::Specs(), kName);
  const ParamSet fric = ReadConfig(m, instance, LuGreParams::Specs(), kName);
  CylinderParams params = CylinderParams::From(cyl, fric);
  int actuator = -1;
  for (int i = 0; i < m->nactuator; ++i) {
    if (m->actuator_plugin[i] != instance) continue;
    if (actuator >= 0) FailConfig(std::string(kName) + ": one actuator per instance");
    actuator = i;
  }
  if (actuator < 0) FailConfig(std::string(kName) + ": no <actuator><plugin> uses this instance");
  const std::string what = std::string(kName) + " actuator \"" +
                           (mj_id2name(m, mjOBJ_ACTUATOR, actuator) ?: "?") + "\"";
  if (m->actuator_trntype[actuator] != mjTRN_JOINT ||
      m->jnt_type[m->actuator_trnid[2 * actuator]] != mjJNT_SLIDE) {
    FailConfig(what + ": must act on a slide joint (the rod)");
  }
  const int joint = m->actuator_trnid[2 * actuator];
  if (!m->jnt_limited[joint]) {
    FailConfig(what + ": the rod joint needs a range (its mechanical stroke, the end stops)");
  }
  const mjtNum* gear = m->actuator_gear + 6 * m->actuator_outadr[actuator];
  if (gear[0] != 1) FailConfig(what + ": gear must be 1 (force in N on the rod)");
  if (m->actuator_actnum[actuator] != 0) {
    FailConfig(what + ": actdim must be 0 (the plant state lives in plugin_state)");
  }
  const int ctrl = m->actuator_ctrladr[actuator];
  if (!m->actuator_ctrllimited[ctrl] || m->actuator_ctrlrange[2 * ctrl] < -1 ||
      m->actuator_ctrlrange[2 * ctrl + 1] > 1) {
    FailConfig(what + ": ctrlrange must lie within [-1, 1] (the valve command)");
  }
  const double x_min = m->jnt_range[2 * joint], x_max = m->jnt_range[2 * joint + 1];
  // In the reference-pose scratch only the kinematics matter: placeholders for what is derived.
  const bool scratch = InReferenceScratch();
  RodStatics statics;
  if (scratch) {
    statics.rod_mass = statics.reflected = 1.0;
    statics.force = params.cap_area() * 0.5 * params.supply_pressure;
  } else {
    statics = ReferenceStatics(m, joint);
  }
  if (params.initial_cap_pressure == 0) {
    params.initial_cap_pressure =
        std::max(params.cavitation_pressure, params.StaticCapPressure(statics.force));
  }

  std::optional<Loop> loop;
  const ParamSet map = ReadConfig(m, instance, kCylinderMapping, kName);
  if (const std::string& name = map.Text("controller"); !name.empty()) {
    const std::string attr = std::string(kName) + " attribute 'controller'";
    const int ci = RequireId(m, mjOBJ_PLUGIN, name, attr);
    const mjpPlugin* cp = mjp_getPluginAtSlot(m->plugin[ci]);
    if (!cp || std::string(cp->name) != "ahc.controller") {
      FailConfig(attr + " = \"" + name + "\": not an ahc.controller instance");
    }
    ControllerParams cparams = ControllerBlock::Parse(m, ci);
    if (cparams.rod_mass == 0) cparams.rod_mass = statics.rod_mass;
    if (cparams.mass == 0) cparams.mass = statics.rod_mass + statics.reflected;
    if (cparams.rope_period == 0 && statics.rope_stiffness > 0) {
      // The payload's axial mode on its rope (the rod, position-controlled, is its base).
      const AxialMode mode =
          RopeAxialMode(statics.rope_stiffness, statics.rope_damping, statics.payload_mass);
      cparams.rope_period = mode.period;
      cparams.rope_damping_ratio = mode.damping_ratio;
    }
    const double n = cparams.control_period / m->opt.timestep;
    if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 1) {
      FailConfig("ahc.controller attribute control_period = " +
                 FormatNumber(cparams.control_period) + " s: must be a multiple of the model " +
                 "timestep " + FormatNumber(m->opt.timestep) + " s");
    }
    Loop l{VsController(cparams, x_min, x_max), ci, std::lround(n), -1, -1, -1, {}, 0, nullptr,
           nullptr, nullptr};
    if (cparams.plans()) l.planner = std::make_shared<ReferencePlanner>(cparams.PlannerConfig());
    const ParamSet cmap = ReadConfig(m, ci, kControllerMapping, "ahc.controller");
    if (!cmap.Text("heave_joint").empty()) {
      const int hj = RequireId(m, mjOBJ_JOINT, cmap.Text("heave_joint"),
                               "ahc.controller attribute 'heave_joint'");
      l.heave_qpos = m->jnt_qposadr[hj];
      l.heave_dof = m->jnt_dofadr[hj];
    }
    if (!cmap.Text("tension_sensor").empty()) {
      const int ts = RequireId(m, mjOBJ_SENSOR, cmap.Text("tension_sensor"),
                               "ahc.controller attribute 'tension_sensor'");
      l.tension_adr = m->sensor_adr[ts];
    }
    l.mru = ControllerBlock::Layout(m, ci);
    if (l.mru.enabled) {
      if (l.heave_qpos < 0) {
        FailConfig("ahc.controller attribute heave_source = mru: needs a heave_joint to measure");
      }
      const double n_mru = 1.0 / (l.mru.mru.sample_rate * m->opt.timestep);
      l.mru_period_steps = std::lround(n_mru);
      if (std::abs(n_mru - l.mru_period_steps) > 1e-6 * n_mru || l.mru_period_steps < 1 ||
          l.mru_period_steps % l.period_steps != 0) {
        FailConfig("ahc.controller attribute mru_sample_rate = " +
                   FormatNumber(l.mru.mru.sample_rate) + " Hz: its period must be a multiple of "
                   "the control period " + FormatNumber(cparams.control_period) + " s");
      }
      if (cparams.plans() && l.mru.predictor.horizon > 0) {
        // SMOPA forecasts the heave over the planner's horizon (its modes run on).
        l.mru.predictor.forecast_step = cparams.planner.step;
        l.forecast = std::make_shared<std::vector<double>>(cparams.planner.steps);
      }
      l.predictor = std::make_shared<SmopaPredictor>(l.mru.predictor);
    }
    loop = std::move(l);
  }
  if (!scratch) CheckCapacity(params, statics, loop ? loop->law.params().velocity_max : 0.0, what);
  if (params.initial_cap_pressure > params.supply_pressure) {
    FailConfig(what + ": holding the static load needs initial_cap_pressure = " +
               FormatNumber(params.initial_cap_pressure) + " Pa, above supply_pressure = " +
               FormatNumber(params.supply_pressure) + " Pa");
  }
  Cylinder cylinder(params, x_min, x_max, m->opt.timestep);
  return std::unique_ptr<CylinderActuator>(
      new CylinderActuator(std::move(cylinder), m->jnt_qposadr[joint], m->jnt_dofadr[joint], ctrl,
                           m->actuator_outadr[actuator], std::move(loop)));
}

void CylinderActuator::Reset(mjtNum* plugin_state) const {
  StoreState(cylinder_.InitialState(), plugin_state);
}

CylinderState CylinderActuator::State(const mjModel* m, const mjData* d, int instance) const {
  const mjtNum* s = d->plugin_state + m->plugin_stateadr[instance];
  return {s[0], s[1], s[2], s[3], s[4]};
}

double CylinderActuator::Command(const mjModel* m, const mjData* d) const {
  if (loop_ && loop_->law.params().kind != ControllerKind::kOff) {
    return d->plugin_state[m->plugin_stateadr[loop_->instance] + ControllerBlock::kU];
  }
  return std::clamp(d->ctrl[ctrl_adr_], -1.0, 1.0);
}

double CylinderActuator::ControllerValue(const mjModel* m, const mjData* d, int slot) const {
  if (!loop_) return std::nan("");
  return d->plugin_state[m->plugin_stateadr[loop_->instance] + slot];
}

double CylinderActuator::MruValue(const mjModel* m, const mjData* d, int slot) const {
  if (!loop_) return std::nan("");
  // Without the MRU model the controller measures the heave ideally: measured = predicted = input.
  if (!loop_->mru.enabled) return ControllerValue(m, d, ControllerBlock::kHeave);
  return d->plugin_state[m->plugin_stateadr[loop_->instance] + ControllerBlock::kStateSize + slot];
}

void CylinderActuator::Tick(const mjModel* m, mjData* d, const CylinderState& s,
                            long step) const {
  mjtNum* cs = d->plugin_state + m->plugin_stateadr[loop_->instance];
  ControlInput in;
  in.x = d->qpos[qpos_adr_];
  in.v = d->qvel[dof_adr_];
  in.p_cap = s.p_cap;
  in.p_rod = s.p_rod;
  in.tension = loop_->tension_adr >= 0 ? d->sensordata[loop_->tension_adr] : 0.0;
  if (loop_->heave_qpos >= 0 && !loop_->mru.enabled) {
    in.heave = d->qpos[loop_->heave_qpos];
    in.heave_rate = d->qvel[loop_->heave_dof];
    in.heave_accel = d->qacc[loop_->heave_dof];
  } else if (loop_->mru.enabled) {
    // MRU: sample the true heave into the delay line, read the sample `delay` periods old, add
    // noise and bias; SMOPA predicts it one delay ahead. Between samples, extrapolate.
    const auto& lay = loop_->mru;
    mjtNum* ms = cs + ControllerBlock::kStateSize;
    if (step % loop_->mru_period_steps == 0) {
      const long k = static_cast<long>(ms[ControllerBlock::kMruCount]);
      const double measured =
          lay.mru.Sample(ms + ControllerBlock::kMruLine, lay.delay, k, d->qpos[loop_->heave_qpos],
                         d->time, ms[ControllerBlock::kMruMeasured]);
      double* pstate = ms + ControllerBlock::kMruLine + lay.line;
      loop_->predictor->Load(pstate);
      const Prediction pr = loop_->predictor->Sample(measured);
      loop_->predictor->Save(pstate);
      ms[ControllerBlock::kMruCount] = k + 1;
      ms[ControllerBlock::kMruTime] = d->time;
      ms[ControllerBlock::kMruMeasured] = measured;
      ms[ControllerBlock::kMruPred] = pr.w;
      ms[ControllerBlock::kMruPredRate] = pr.w_rate;
      ms[ControllerBlock::kMruPredAccel] = pr.w_accel;
      ms[ControllerBlock::kMruLocked] = pr.locked ? 1 : 0;
      if (loop_->forecast) {
        loop_->predictor->Forecast(loop_->forecast->data(),
                                   static_cast<int>(loop_->forecast->size()));
        in.forecast = *loop_->forecast;
      }
    }
    in.forecast_expected = loop_->forecast != nullptr;
    const Prediction held{ms[ControllerBlock::kMruPred], ms[ControllerBlock::kMruPredRate],
                          ms[ControllerBlock::kMruPredAccel], ms[ControllerBlock::kMruLocked] > 0};
    const Prediction now = held.Advanced(d->time - ms[ControllerBlock::kMruTime]);
    in.heave = now.w;
    in.heave_rate = now.w_rate;
    in.heave_accel = now.w_accel;
    // Valid once the delay line holds a real sample and, with prediction, SMOPA has locked on.
    const bool filled = ms[ControllerBlock::kMruCount] > lay.delay;
    in.heave_valid = filled && (lay.predictor.horizon <= 0 || held.locked);
    in.heave_measured = true;
  }
  in.enabled = d->ctrl[ctrl_adr_] > -0.5;
  const ControllerState state = ControllerState::Load(cs);
  ControllerState next;
  const ControlOutput out = loop_->law.Update(state, in, &next, loop_->planner.get());
  next.Save(cs);
  cs[ControllerBlock::kU] = out.u;
  cs[ControllerBlock::kMode] = out.mode;
  cs[ControllerBlock::kFrictionEst] = out.friction_est;
  cs[ControllerBlock::kPositionRef] = out.x_ref;
  cs[ControllerBlock::kPhi2] = out.phi2;
  cs[ControllerBlock::kHeave] = in.heave;
}
double CylinderActuator::Velocity(const mjData* d) const { return d->qvel[dof_adr_]; }

void CylinderActuator::Compute(const mjModel* m, mjData* d, int instance, int) const {
  d->actuator_force[out_adr_] = cylinder_.Force(State(m, d, instance), Velocity(d));
}

void CylinderActuator::Advance(const mjModel* m, mjData* d, int instance) const {
  // The command held over the step just taken, then (at a tick) the next one.
  const CylinderInput in{d->qpos[qpos_adr_], d->qvel[dof_adr_], Command(m, d)};
  const CylinderState next = cylinder_.Step(State(m, d, instance), in);
  StoreState(next, d->plugin_state + m->plugin_stateadr[instance]);
  if (loop_) {
    const long step = std::lround(d->time / m->opt.timestep);
    if (step % loop_->period_steps == 0) Tick(m, d, next, step);
  }
}

void CylinderActuator::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags |= mjPLUGIN_ACTUATOR;
  static const std::vector<const char*> attributes = PluginAttributeNames(kName);
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<CylinderActuator>(&plugin);
  plugin.nstate = +[](const mjModel*, int) { return kStateSize; };
  plugin.reset = +[](const mjModel*, mjtNum* state, void* data, int) {
    if (data) reinterpret_cast<const CylinderActuator*>(data)->Reset(state);  // null: left out (scratch)
  };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    InstanceOf<CylinderActuator>(d, instance).Advance(m, d, instance);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
