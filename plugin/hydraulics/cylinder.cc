#include "plugin/hydraulics/cylinder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/cable/rope.h"
#include "plugin/config.h"
#include "plugin/control/controller.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cylinder";

std::string ActuatorName(const mjModel* m, int actuator) {
  return std::string(kName) + " actuator \"" + (mj_id2name(m, mjOBJ_ACTUATOR, actuator) ?: "?") +
         "\"";
}

}  // namespace

RodStatics CylinderActuator::Statics(const mjModel* m, int joint) {
  const ReferencePose ref(m);
  const mjData* d = ref.data();
  RodStatics st;
  const int body = m->jnt_bodyid[joint], dof = m->jnt_dofadr[joint];
  st.rod_mass = m->body_subtreemass[body];
  // Each rope over the rod: its static tension there, the mass it reflects to the rod, and (the
  // first) its axial mode.
  auto rod_ratio = [&](int tendon) {
    const int adr = m->ten_J_rowadr[tendon];
    for (int k = 0; k < m->ten_J_rownnz[tendon]; ++k) {
      if (m->ten_J_colind[adr + k] == dof) return d->ten_J[adr + k];
    }
    return 0.0;
  };
  auto add = [&](double j, double tension, double hung, double reflected, AxialMode mode) {
    st.force += tension * j;
    st.reflected += j * j * reflected;
    if (st.ratio == 0) {
      st.ratio = j;
      st.payload_mass = hung;
      st.rope_period = mode.period;
      st.rope_damping_ratio = mode.damping_ratio;
    }
  };
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (p && std::string(p->name) == "ahc.cable") {
      const RopeStatics rope = Cable::Statics(m, d, i);
      const double j = rod_ratio(rope.tendon);
      if (j == 0) continue;
      const double hung = m->body_subtreemass[rope.hung_body];
      add(j, rope.tension, hung, hung,
          RopeAxialMode(rope.rope.stiffness(), rope.rope.damping, hung));
    } else if (p && std::string(p->name) == "ahc.rope") {
      // The rope with mass: the tension at the sheave carries the payload and the rope; the mass
      // that moves with the payload; its fundamental axial mode.
      const WireRopeStatics rope = Rope::Statics(m, i);
      const double j = rod_ratio(rope.tendon);
      if (j == 0) continue;
      // In water: the weights in water; the payload's added mass moves with it in the rope's
      // mode, but stays out of the rod's nominal mass: behind the rope's compliance the rod
      // does not carry it (with m_a >> m the mode is far slower than the rod's loop).
      const double rope_mass = rope.mass_per_length * rope.length;
      const double moving = rope.payload_mass + rope.added_mass;
      const double omega =
          RopeFundamental(rope.params.ea, rope.mass_per_length, rope.length, moving);
      add(j, rope.sheave_tension, rope.payload_mass,
          RopeCarriedMass(rope.payload_mass, rope_mass),
          AxialMode{2 * std::numbers::pi / omega, rope.params.damping_ratio});
    }
  }
  // The rod's own weight along the joint axis (kinematics at qpos0 are in d).
  st.force -= st.rod_mass * mju_dot3(m->opt.gravity, d->xaxis + 3 * joint);
  return st;
}

namespace {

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
  msg += bore > 0 ? ", or bore_diameter >= " + FormatFigure(bore, 6) + " m"
                  : " (no larger bore helps with this valve: its flow at v_up limits it; a "
                    "larger valve_rated_flow is needed too)";
  FailConfig(msg);
}

}  // namespace

CylinderWiring CylinderActuator::Wire(const mjModel* m, int instance) {
  CylinderWiring w;
  for (int i = 0; i < m->nactuator; ++i) {
    if (m->actuator_plugin[i] != instance) continue;
    if (w.actuator >= 0) FailConfig(std::string(kName) + ": one actuator per instance");
    w.actuator = i;
  }
  if (w.actuator < 0) FailConfig(std::string(kName) + ": no <actuator><plugin> uses this instance");
  const std::string what = ActuatorName(m, w.actuator);
  w.joint = m->actuator_trnid[2 * w.actuator];
  if (m->actuator_trntype[w.actuator] != mjTRN_JOINT || m->jnt_type[w.joint] != mjJNT_SLIDE) {
    FailConfig(what + ": must act on a slide joint (the rod)");
  }
  if (!m->jnt_limited[w.joint]) {
    FailConfig(what + ": the rod joint needs a range (its mechanical stroke, the end stops)");
  }
  if (m->actuator_gear[6 * w.actuator] != 1) {
    FailConfig(what + ": gear must be 1 (force in N on the rod)");
  }
  if (m->actuator_actnum[w.actuator] != 0) {
    FailConfig(what + ": actdim must be 0 (the plant state lives in plugin_state)");
  }
  w.ctrl = m->actuator_ctrladr[w.actuator];
  w.out = m->actuator_outadr[w.actuator];
  if (!m->actuator_ctrllimited[w.ctrl] || m->actuator_ctrlrange[2 * w.ctrl] < -1 ||
      m->actuator_ctrlrange[2 * w.ctrl + 1] > 1) {
    FailConfig(what + ": ctrlrange must lie within [-1, 1] (the valve command)");
  }
  const ParamSet map = ReadConfig(m, instance, kCylinderMapping, kName);
  if (const std::string& name = map.Text("controller"); !name.empty()) {
    const std::string attr = std::string(kName) + " attribute 'controller'";
    w.controller = RequireId(m, mjOBJ_PLUGIN, name, attr);
    const mjpPlugin* cp = mjp_getPluginAtSlot(m->plugin[w.controller]);
    if (!cp || std::string(cp->name) != "ahc.controller") {
      FailConfig(attr + " = \"" + name + "\": not an ahc.controller instance");
    }
    w.closed_loop = ControllerBlock::Parse(m, w.controller).kind != ControllerKind::kOff;
  }
  return w;
}

Cylinder CylinderActuator::PlantModel(const mjModel* m, int instance) {
  const ParamSet cyl = ReadConfig(m, instance, CylinderParams::Specs(), kName);
  const ParamSet fric = ReadConfig(m, instance, LuGreParams::Specs(), kName);
  const int joint = Wire(m, instance).joint;
  return Cylinder(CylinderParams::From(cyl, fric), m->jnt_range[2 * joint],
                  m->jnt_range[2 * joint + 1], m->opt.timestep);
}

namespace {
// The cap pressure that holds the rod's static load (never below cavitation).
double HoldingCapPressure(const CylinderParams& params, const RodStatics& statics) {
  return std::max(params.cavitation_pressure, params.StaticCapPressure(statics.force));
}
}  // namespace

std::vector<std::pair<std::string, double>> CylinderActuator::Derived(const mjModel* m,
                                                                      int instance) {
  const CylinderParams params =
      CylinderParams::From(ReadConfig(m, instance, CylinderParams::Specs(), kName),
                           ReadConfig(m, instance, LuGreParams::Specs(), kName));
  if (params.initial_cap_pressure != 0) return {};
  const RodStatics statics = Statics(m, Wire(m, instance).joint);
  return {{"initial_cap_pressure", HoldingCapPressure(params, statics)}};
}

std::unique_ptr<CylinderActuator> CylinderActuator::Create(const mjModel* m, int instance) {
  const ParamSet cyl = ReadConfig(m, instance, CylinderParams::Specs(), kName);
  const ParamSet fric = ReadConfig(m, instance, LuGreParams::Specs(), kName);
  CylinderParams params = CylinderParams::From(cyl, fric);
  const CylinderWiring w = Wire(m, instance);
  const std::string what = ActuatorName(m, w.actuator);
  // In the reference-pose scratch only the kinematics matter: placeholders for what is derived.
  const bool scratch = InReferenceScratch();
  RodStatics statics;
  if (scratch) {
    statics.force = params.cap_area() * 0.5 * params.supply_pressure;
  } else {
    statics = Statics(m, w.joint);
  }
  if (params.initial_cap_pressure == 0) {
    params.initial_cap_pressure = HoldingCapPressure(params, statics);
  }
  if (!scratch) {
    const double v_up = w.controller >= 0 ? ControllerBlock::Parse(m, w.controller).velocity_max : 0.0;
    CheckCapacity(params, statics, v_up, what);
  }
  if (params.initial_cap_pressure > params.supply_pressure) {
    FailConfig(what + ": holding the static load needs initial_cap_pressure = " +
               FormatNumber(params.initial_cap_pressure) + " Pa, above supply_pressure = " +
               FormatNumber(params.supply_pressure) + " Pa");
  }
  Cylinder cylinder(params, m->jnt_range[2 * w.joint], m->jnt_range[2 * w.joint + 1],
                    m->opt.timestep);
  if (!scratch) {
    // The rod on its oil columns (at mid-stroke, x = 0 on the joint), on the rod joint's inverse
    // mass at the reference pose, against the model timestep.
    const ReferencePose ref(m);
    std::vector<mjtNum> row(m->nv, 0.0);
    row[m->jnt_dofadr[w.joint]] = 1.0;
    CheckExplicitTimestep(m, what + "'s oil columns (beta A^2 / V on the rod)",
                          cylinder.OilColumnStiffness(0.0), 0.0, ref.InverseMass(m, row.data()),
                          "Use a smaller timestep (or a softer oil column: bulk_modulus).");
  }
  const PlantFaultParams fault =
      PlantFaultParams::From(ReadConfig(m, instance, PlantFaultParams::Specs(), kName));
  return std::unique_ptr<CylinderActuator>(new CylinderActuator(
      std::move(cylinder), w, m->jnt_qposadr[w.joint], m->jnt_dofadr[w.joint], fault));
}

void CylinderActuator::Reset(mjtNum* plugin_state) const {
  cylinder_.InitialState().Save(plugin_state);
}

CylinderState CylinderActuator::ReadState(const mjModel* m, const mjData* d, int instance) {
  return CylinderState::Load(d->plugin_state + m->plugin_stateadr[instance]);
}

double CylinderActuator::ValveCommand(const mjModel* m, const mjData* d,
                                      const CylinderWiring& w) {
  if (w.closed_loop) return ControllerBlock::Outputs(m, d, w.controller).u;
  return std::clamp(d->ctrl[w.ctrl], -1.0, 1.0);
}

void CylinderActuator::Compute(const mjModel* m, mjData* d, int instance, int) const {
  d->actuator_force[wiring_.out] = cylinder_.Force(ReadState(m, d, instance), d->qvel[dof_adr_]);
}

void CylinderActuator::Advance(const mjModel* m, mjData* d, int instance) const {
  // The command held over the step just taken; the controller (advanced after this instance)
  // then computes the next one from the new state.
  CylinderInput in{d->qpos[qpos_adr_], d->qvel[dof_adr_], ValveCommand(m, d, wiring_)};
  // The plant's faults at the step's start time, and the blocking valves the controller commands.
  const double t = d->time - m->opt.timestep;
  if (fault_.PumpTripped(t)) in.supply_pressure = SupplyPressure(t);
  in.spool_stuck = fault_.SpoolStuck(t);
  if (wiring_.closed_loop) in.block = ControllerBlock::Outputs(m, d, wiring_.controller).block;
  cylinder_.Step(ReadState(m, d, instance), in)
      .Save(d->plugin_state + m->plugin_stateadr[instance]);
}

double CylinderActuator::SupplyPressure(double t) const {
  const CylinderParams& p = cylinder_.params();
  return fault_.SupplyPressure(t, p.supply_pressure, p.tank_pressure);
}

void CylinderActuator::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<CylinderActuator>(kName, mjPLUGIN_ACTUATOR);
  plugin.nstate = +[](const mjModel*, int) { return kStateSize; };
  BindReset<CylinderActuator>(&plugin);
  BindAdvance<CylinderActuator>(&plugin);
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
