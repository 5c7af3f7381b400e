#include "plugin/hydraulics/cylinder.h"

#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cylinder";

std::vector<const char*> Attributes() {
  std::vector<const char*> names = AttributeNames(CylinderParams::Specs());
  for (const char* n : AttributeNames(LuGreParams::Specs())) names.push_back(n);
  return names;
}

void StoreState(const CylinderState& s, mjtNum* out) {
  out[0] = s.p_cap;
  out[1] = s.p_rod;
  out[2] = s.spool;
  out[3] = s.spool_rate;
  out[4] = s.bristle;
}

}  // namespace

std::unique_ptr<CylinderActuator> CylinderActuator::Create(const mjModel* m, int instance) {
  const ParamSet cyl = ReadConfig(m, instance, CylinderParams::Specs(), kName);
  const ParamSet fric = ReadConfig(m, instance, LuGreParams::Specs(), kName);
  const CylinderParams params = CylinderParams::From(cyl, fric);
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
  Cylinder cylinder(params, m->jnt_range[2 * joint], m->jnt_range[2 * joint + 1],
                    m->opt.timestep);
  return std::unique_ptr<CylinderActuator>(
      new CylinderActuator(std::move(cylinder), actuator, m->jnt_qposadr[joint],
                           m->jnt_dofadr[joint], ctrl, m->actuator_outadr[actuator]));
}

void CylinderActuator::Reset(mjtNum* plugin_state) const {
  StoreState(cylinder_.InitialState(), plugin_state);
}

CylinderState CylinderActuator::State(const mjModel* m, const mjData* d, int instance) const {
  const mjtNum* s = d->plugin_state + m->plugin_stateadr[instance];
  return {s[0], s[1], s[2], s[3], s[4]};
}

double CylinderActuator::Command(const mjData* d) const { return d->ctrl[ctrl_adr_]; }
double CylinderActuator::Velocity(const mjData* d) const { return d->qvel[dof_adr_]; }

void CylinderActuator::Compute(const mjModel* m, mjData* d, int instance, int) const {
  d->actuator_force[out_adr_] = cylinder_.Force(State(m, d, instance), Velocity(d));
}

void CylinderActuator::Advance(const mjModel* m, mjData* d, int instance) const {
  const CylinderInput in{d->qpos[qpos_adr_], d->qvel[dof_adr_], d->ctrl[ctrl_adr_]};
  StoreState(cylinder_.Step(State(m, d, instance), in),
             d->plugin_state + m->plugin_stateadr[instance]);
}

void CylinderActuator::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags |= mjPLUGIN_ACTUATOR;
  static const std::vector<const char*> attributes = Attributes();
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<CylinderActuator>(&plugin);
  plugin.nstate = +[](const mjModel*, int) { return kStateSize; };
  plugin.reset = +[](const mjModel*, mjtNum* state, void* data, int) {
    reinterpret_cast<const CylinderActuator*>(data)->Reset(state);
  };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    InstanceOf<CylinderActuator>(d, instance).Advance(m, d, instance);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
