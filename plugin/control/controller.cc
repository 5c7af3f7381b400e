#include "plugin/control/controller.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/config.h"
#include "plugin/hydraulics/cylinder.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.controller";

constexpr StateField<ControllerOutputs> kOutputFields[] = {
    {"u", &ControllerOutputs::u, 0.0, "1"},
    {"mode_out", &ControllerOutputs::mode, kOffMode, "1"},
    {"friction_est", &ControllerOutputs::friction_est, 0.0, "N"},
    {"position_ref", &ControllerOutputs::position_ref, 0.0, "m"},
    {"phi2_out", &ControllerOutputs::phi2, 0.0, "m/s"},
    {"heave", &ControllerOutputs::heave, 0.0, "m"},
    {"fault", &ControllerOutputs::fault, 0.0, "1"},
    {"block", &ControllerOutputs::block, 1.0, "1"},
    {"valve_gain_out", &ControllerOutputs::valve_gain, 1.0, "1"},
};
static_assert(std::size(kOutputFields) == ControllerLayout::kMru - ControllerLayout::kOutputs);

constexpr StateField<MruSample> kMruFields[] = {
    {"mru_count", &MruSample::count, 0.0, "1"},
    {"mru_time", &MruSample::time, 0.0, "s"},
    {"mru_measured", &MruSample::measured, 0.0, "m"},
    {"mru_pred", &MruSample::pred, 0.0, "m"},
    {"mru_pred_rate", &MruSample::pred_rate, 0.0, "m/s"},
    {"mru_pred_accel", &MruSample::pred_accel, 0.0, "m/s^2"},
    {"mru_locked", &MruSample::locked, 0.0, "1"},
    {"mru_usable", &MruSample::usable, 0.0, "1"},
    {"mru_accepted", &MruSample::accepted, 0.0, "m"},
    {"mru_accepted_time", &MruSample::accepted_time, -1.0, "s"},
};

std::string Attr(const char* name) { return std::string(kName) + " attribute '" + name + "'"; }

// Steps per period; the period must be a whole number of `unit` steps.
long Multiple(double period, double unit, const std::string& what, const std::string& of) {
  const double n = period / unit;
  const long k = std::lround(n);
  if (std::abs(n - k) > 1e-6 * n || k < 1) {
    FailConfig(what + ": must be a multiple of " + of);
  }
  return k;
}

}  // namespace

std::span<const StateField<ControllerOutputs>> ControllerOutputs::Fields() { return kOutputFields; }
std::span<const StateField<MruSample>> MruSample::Fields() { return kMruFields; }

ControllerParams ControllerBlock::Parse(const mjModel* m, int instance) {
  ControllerParams p =
      ControllerParams::From(ReadConfig(m, instance, ControllerParams::Specs(), kName));
  p.faults =
      FaultDetectionParams::From(ReadConfig(m, instance, FaultDetectionParams::Specs(), kName));
  return p;
}

ControllerLayout ControllerLayout::Of(const mjModel* m, int instance) {
  ControllerLayout l;
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  l.mru_enabled = map.Text("heave_source") == "mru";
  l.mru = MruParams::From(ReadConfig(m, instance, MruParams::Specs(), kName));
  l.sensor_faults =
      SensorFaultParams::From(ReadConfig(m, instance, SensorFaultParams::Specs(), kName));
  l.predictor = PredictorParams::From(ReadConfig(m, instance, PredictorParams::Specs(), kName));
  l.predictor.sample_rate = l.mru.sample_rate;
  l.predictor.horizon = map.Text("prediction") == "on" ? l.mru.delay : 0.0;
  const double d = l.mru.delay * l.mru.sample_rate;
  l.delay = static_cast<int>(std::lround(d));
  if (std::abs(d - l.delay) > 1e-6 * std::max(1.0, d)) {
    FailConfig(std::string(kName) + " attribute mru_delay = " + FormatNumber(l.mru.delay) +
               " s: must be a multiple of the MRU sample period " +
               FormatNumber(1.0 / l.mru.sample_rate) + " s");
  }
  if (!l.mru_enabled && l.mru.fault != 0) {
    FailConfig(std::string(kName) + " attribute mru_fault = " +
               ReadConfig(m, instance, MruParams::Specs(), kName).Text("mru_fault") +
               ": the controller's heave_source is joint (the true heave, no MRU to fail); an MRU "
               "fault needs heave_source = mru (in a scenario: give an mru.* key)");
  }
  if (!l.mru_enabled) return l;
  l.line = kMru + static_cast<int>(std::size(kMruFields));
  l.line_size = MruParams::LineSize(l.delay);
  l.smopa = l.line + l.line_size;
  l.smopa_size = SmopaPredictor(l.predictor).StateSize();
  l.size = l.smopa + l.smopa_size;
  return l;
}

ControllerBlock::Wiring ControllerBlock::Wire(const mjModel* m, int instance,
                                              const ControllerParams& p,
                                              const ControllerLayout& layout) {
  Wiring w;
  const char* self = mj_id2name(m, mjOBJ_PLUGIN, instance);
  const std::string what = std::string(kName) + " instance \"" + (self ? self : "?") + "\"";
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* pl = mjp_getPluginAtSlot(m->plugin[i]);
    if (!pl || std::string(pl->name) != "ahc.cylinder") continue;
    const CylinderWiring cw = CylinderActuator::Wire(m, i);
    if (cw.controller != instance) continue;
    if (w.cylinder >= 0) FailConfig(what + ": more than one ahc.cylinder names it");
    w.cylinder = i;
    w.rod_qpos = m->jnt_qposadr[cw.joint];
    w.rod_dof = m->jnt_dofadr[cw.joint];
    w.ctrl = cw.ctrl;
  }
  if (w.cylinder < 0) {
    FailConfig(what + ": no ahc.cylinder names it in its 'controller' attribute");
  }
  if (w.cylinder > instance) {
    FailConfig(what + ": must be declared after the ahc.cylinder instance it commands (MuJoCo "
               "advances plugins in declaration order; the law reads the advanced pressures)");
  }
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  if (!map.Text("heave_joint").empty()) {
    const int hj = RequireId(m, mjOBJ_JOINT, map.Text("heave_joint"), Attr("heave_joint"));
    // The heave the law compensates is the one an ahc.vessel prescribes: any other joint (the
    // rod's, the payload's) would be compensated as if it were the sea.
    std::vector<std::string> driven;
    for (int i = 0; i < m->nplugin; ++i) {
      const mjpPlugin* pl = mjp_getPluginAtSlot(m->plugin[i]);
      if (!pl || std::string(pl->name) != "ahc.vessel") continue;
      driven.push_back(ReadConfig(m, i, kVesselMapping, "ahc.vessel").Text("joint"));
    }
    if (std::find(driven.begin(), driven.end(), map.Text("heave_joint")) == driven.end()) {
      std::string vessels;
      for (const std::string& j : driven) vessels += (vessels.empty() ? "\"" : ", \"") + j + "\"";
      FailConfig(Attr("heave_joint") + " = \"" + map.Text("heave_joint") + "\": no ahc.vessel " +
                 "drives it, so the controller would compensate a heave that is not the " +
                 "vessel's; " +
                 (driven.empty() ? std::string("the model has no ahc.vessel")
                                 : "allowed: the joint an ahc.vessel drives (" + vessels + ")"));
    }
    w.heave_joint = hj;
    w.heave_qpos = m->jnt_qposadr[hj];
    w.heave_dof = m->jnt_dofadr[hj];
    w.heave_free = m->jnt_type[hj] == mjJNT_FREE;
    if (w.heave_free) w.heave_z0 = m->qpos0[w.heave_qpos + 2];
  }
  if (!map.Text("tension_sensor").empty()) {
    const int ts = RequireId(m, mjOBJ_SENSOR, map.Text("tension_sensor"), Attr("tension_sensor"));
    w.tension_adr = m->sensor_adr[ts];
  }
  w.period_steps = Multiple(p.control_period, m->opt.timestep,
                            std::string(kName) + " attribute control_period = " +
                                FormatNumber(p.control_period) + " s",
                            "the model timestep " + FormatNumber(m->opt.timestep) + " s");
  if (layout.mru_enabled) {
    if (w.heave_qpos < 0) {
      FailConfig(std::string(kName) + " attribute heave_source = mru: needs a heave_joint to "
                 "measure");
    }
    w.mru_period_steps = Multiple(1.0 / layout.mru.sample_rate, p.control_period,
                                  std::string(kName) + " attribute mru_sample_rate = " +
                                      FormatNumber(layout.mru.sample_rate) + " Hz: its period",
                                  "the control period " + FormatNumber(p.control_period) + " s") *
                         w.period_steps;
  }
  return w;
}

ControllerParams ControllerBlock::Resolve(const mjModel* m, int instance,
                                          const ControllerLayout& layout, Wiring* wiring) {
  ControllerParams p = Parse(m, instance);
  const Wiring w = Wire(m, instance, p, layout);
  *wiring = w;
  const int joint = CylinderActuator::Wire(m, w.cylinder).joint;
  // In the reference-pose scratch only the kinematics matter: placeholders for what is derived.
  RodStatics st;
  if (InReferenceScratch()) {
    st.rod_mass = st.reflected = 1;
  } else {
    st = CylinderActuator::Statics(m, joint);
  }
  if (p.rod_mass == 0) p.rod_mass = st.rod_mass;
  if (p.mass == 0) p.mass = st.rod_mass + st.reflected;
  if (p.rope_period == 0 && st.rope_period > 0) {
    // The payload's axial mode on its rope (the rod, position-controlled, is its base).
    p.rope_period = st.rope_period;
    p.rope_damping_ratio = st.rope_damping_ratio;
  }
  return p;
}

std::vector<std::pair<std::string, double>> ControllerBlock::Derived(const mjModel* m,
                                                                     int instance) {
  const ControllerParams given = Parse(m, instance);
  Wiring w;
  const ControllerParams p = Resolve(m, instance, ControllerLayout::Of(m, instance), &w);
  std::vector<std::pair<std::string, double>> out;
  if (given.mass == 0) out.emplace_back("nominal_mass", p.mass);
  if (given.rod_mass == 0) out.emplace_back("nominal_rod_mass", p.rod_mass);
  if (given.rope_period == 0) {
    out.emplace_back("rope_period", p.rope_period);
    out.emplace_back("rope_damping_ratio", p.rope_damping_ratio);
  }
  return out;
}

std::unique_ptr<ControllerBlock> ControllerBlock::Create(const mjModel* m, int instance) {
  const ControllerLayout layout = ControllerLayout::Of(m, instance);
  Wiring w;
  const ControllerParams p = Resolve(m, instance, layout, &w);
  const int joint = CylinderActuator::Wire(m, w.cylinder).joint;
  const double x_min = m->jnt_range[2 * joint], x_max = m->jnt_range[2 * joint + 1];
  Geometry g = Locate(m, instance, w, layout.mru_enabled);
  return std::unique_ptr<ControllerBlock>(
      new ControllerBlock(VsController(p, x_min, x_max), w, layout, g));
}

ControllerBlock::Geometry ControllerBlock::Locate(const mjModel* m, int instance,
                                                  const Wiring& w, bool mru) {
  Geometry g;
  g.remote = RemoteHeaveParams::From(ReadConfig(m, instance, RemoteHeaveParams::Specs(), kName));
  if (!w.heave_free) return g;
  const int vessel = m->jnt_bodyid[w.heave_joint];
  const ParamSet map = ReadConfig(m, instance, kControllerMapping, kName);
  const int site = RequireId(m, mjOBJ_SITE, map.Text("crane_tip_site"), Attr("crane_tip_site"));
  // The site in the vessel frame at qpos0: the body frames composed up to the vessel's.
  mjtNum pos[3];
  mju_copy3(pos, m->site_pos + 3 * site);
  int b = m->site_bodyid[site];
  for (; b != vessel && b > 0; b = m->body_parentid[b]) {
    mjtNum rotated[3];
    mju_rotVecQuat(rotated, pos, m->body_quat + 4 * b);
    mju_add3(pos, rotated, m->body_pos + 3 * b);
  }
  if (b != vessel) {
    FailConfig(Attr("crane_tip_site") + " = \"" + map.Text("crane_tip_site") +
               "\": not on the vessel (the body of heave_joint, \"" +
               mj_id2name(m, mjOBJ_BODY, vessel) + "\", or a body below it)");
  }
  for (int i = 0; i < 3; ++i) {
    g.tip[i] = pos[i] + g.remote.lever_error[i];
    g.lever[i] = g.tip[i] - g.remote.mru_position[i];
  }
  // The MRU (where the controller measures through one) is mounted on the vessel: inside one of
  // its body's geoms.
  if (!mru) return g;
  const std::array<double, 3>& r = g.remote.mru_position;
  bool inside = false;
  for (int k = 0; k < m->ngeom && !inside; ++k) {
    if (m->geom_bodyid[k] != vessel) continue;
    mjtNum rel[3] = {r[0] - m->geom_pos[3 * k], r[1] - m->geom_pos[3 * k + 1],
                     r[2] - m->geom_pos[3 * k + 2]};
    mjtNum local[3], inverse[4];
    mju_negQuat(inverse, m->geom_quat + 4 * k);
    mju_rotVecQuat(local, rel, inverse);
    const mjtNum* box = m->geom_aabb + 6 * k;
    inside = true;
    for (int i = 0; i < 3; ++i) {
      inside = inside && std::abs(local[i] - box[i]) <= box[3 + i] + 1e-9;
    }
  }
  if (!inside) {
    FailConfig(std::string(kName) + " attributes mru_x, mru_y, mru_z = (" + FormatNumber(r[0]) +
               ", " + FormatNumber(r[1]) + ", " + FormatNumber(r[2]) +
               ") m: outside the vessel (inside none of the geoms of body \"" +
               mj_id2name(m, mjOBJ_BODY, vessel) + "\"); allowed: a point of the hull or the "
               "deck, in the vessel frame");
  }
  return g;
}

namespace {

// The vessel's rotation from its free joint's quaternion.
Rotation VesselRotation(const mjtNum* quat) {
  mjtNum rot[9];
  mju_quat2Mat(rot, quat);
  Rotation r;
  for (int i = 0; i < 9; ++i) r.m[i / 3][i % 3] = rot[i];
  return r;
}

std::array<double, 3> Vec3(const mjtNum* v) { return {v[0], v[1], v[2]}; }

}  // namespace

double ControllerBlock::MruInput(const mjData* d, long k) const {
  const mjtNum* q = d->qpos + wiring_.heave_qpos;
  if (!wiring_.heave_free) return q[0];
  const Rotation rot = VesselRotation(q + 3);
  constexpr std::array<double, 3> kZero{};
  const double heave = PointHeave(rot, q[2] - wiring_.heave_z0, kZero, kZero, kZero, kZero,
                                  geometry_.remote.mru_position).z;
  if (!geometry_.remote.remote) return heave;
  double roll, pitch;
  RollPitch(rot, &roll, &pitch);
  const double sigma = geometry_.remote.angle_noise;
  if (sigma > 0) {
    // Its own stream: the heave's noise is drawn from (seed, k) in MruParams::Output.
    const uint64_t seed = layout_.mru.seed ^ 0x9e3779b97f4a7c15ull;
    roll += sigma * GaussianNoise(seed, 2 * static_cast<uint64_t>(k));
    pitch += sigma * GaussianNoise(seed, 2 * static_cast<uint64_t>(k) + 1);
  }
  return RemoteHeave(heave, roll, pitch, geometry_.lever);
}

void ControllerBlock::TipHeave(const mjData* d, ControlInput* in) const {
  const mjtNum* q = d->qpos + wiring_.heave_qpos;
  const mjtNum* v = d->qvel + wiring_.heave_dof;
  const mjtNum* a = d->qacc + wiring_.heave_dof;
  const std::array<double, 3> tip =
      geometry_.remote.remote ? geometry_.tip : std::array<double, 3>{0, 0, 0};
  const HeaveSample s = PointHeave(VesselRotation(q + 3), q[2] - wiring_.heave_z0, Vec3(v),
                                   Vec3(a), Vec3(v + 3), Vec3(a + 3), tip);
  in->heave = s.z;
  in->heave_rate = s.zd;
  in->heave_accel = s.zdd;
}

ControllerBlock::ControllerBlock(VsController law, Wiring wiring, ControllerLayout layout,
                                 Geometry geometry)
    : law_(std::move(law)), wiring_(wiring), layout_(std::move(layout)),
      geometry_(geometry) {
  const ControllerParams& p = law_.params();
  if (p.plans()) planner_ = std::make_shared<ReferencePlanner>(p.PlannerConfig());
  if (!layout_.mru_enabled) return;
  if (p.plans() && layout_.predictor.horizon > 0) {
    // SMOPA forecasts the heave over the planner's horizon (its modes run on).
    layout_.predictor.forecast_step = p.planner.step;
    forecast_ = std::make_shared<std::vector<double>>(p.planner.steps);
  }
  predictor_ = std::make_shared<SmopaPredictor>(layout_.predictor);
  predictor_initial_.resize(predictor_->StateSize());
  SmopaPredictor(layout_.predictor).Save(predictor_initial_.data());
}

void ControllerBlock::Reset(mjtNum* state) const {
  ControllerState::Initial().Save(state + ControllerLayout::kLaw);
  SaveFields(ControllerOutputs::Fields(), InitialFields(ControllerOutputs::Fields()),
             state + ControllerLayout::kOutputs);
  if (!layout_.mru_enabled) return;
  SaveFields(MruSample::Fields(), InitialFields(MruSample::Fields()), state + ControllerLayout::kMru);
  std::fill_n(state + layout_.line, layout_.line_size, 0.0);
  std::copy(predictor_initial_.begin(), predictor_initial_.end(), state + layout_.smopa);
}

ControllerOutputs ControllerBlock::Outputs(const mjModel* m, const mjData* d, int instance) {
  return LoadFields(ControllerOutputs::Fields(),
                    d->plugin_state + m->plugin_stateadr[instance] + ControllerLayout::kOutputs);
}

MruSample ControllerBlock::Mru(const mjModel* m, const mjData* d, int instance) {
  if (m->plugin_statenum[instance] > ControllerLayout::kMru) {
    return LoadFields(MruSample::Fields(),
                      d->plugin_state + m->plugin_stateadr[instance] + ControllerLayout::kMru);
  }
  const double w = Outputs(m, d, instance).heave;
  MruSample ideal;
  ideal.measured = ideal.pred = w;
  return ideal;
}

void ControllerBlock::SampleMru(const mjModel*, mjData* d, mjtNum* state, long step,
                                ControlInput* in) const {
  // MRU: sample the true heave into the delay line, read the sample `delay` periods old, add
  // noise and bias; SMOPA predicts it one delay ahead. Between samples, extrapolate.
  MruSample s = LoadFields(MruSample::Fields(), state + ControllerLayout::kMru);
  if (step % wiring_.mru_period_steps == 0) {
    const long k = static_cast<long>(s.count);
    const double measured = layout_.mru.Sample(state + layout_.line, layout_.delay, k,
                                               MruInput(d, k), d->time, s.measured);
    // The receiver's checks (src/core/control/faults.h): a NaN sample (dropout) and a spike (a step from
    // the last accepted sample faster than fault_mru_max_rate) do not reach SMOPA, which coasts.
    const double since = s.accepted_time < 0 ? INFINITY : d->time - s.accepted_time;
    const FaultDetectionParams& f = law_.params().faults;
    const bool accepted = std::isfinite(measured) && !f.MruSpike(measured, s.accepted, since);
    s.count = static_cast<double>(k + 1);
    s.measured = measured;
    if (accepted) {
      double* smopa = state + layout_.smopa;
      predictor_->Load(smopa);
      const Prediction pr = predictor_->Sample(measured);
      predictor_->Save(smopa);
      in->heave_raw_period = s.accepted_time < 0 ? 1.0 / layout_.mru.sample_rate : since;
      s = {s.count, d->time, measured, pr.w, pr.w_rate, pr.w_accel, pr.locked ? 1.0 : 0.0,
           pr.usable ? 1.0 : 0.0, measured, d->time};
    } else {
      // SMOPA keeps its time base through the gap, and its coast is the heave estimate there
      // (the law's fault handling decides whether to ride a dropout through on it).
      double* smopa = state + layout_.smopa;
      predictor_->Load(smopa);
      const Prediction pr = predictor_->Coast();
      predictor_->Save(smopa);
      s.time = d->time;
      s.pred = pr.w;
      s.pred_rate = pr.w_rate;
      s.pred_accel = pr.w_accel;
      s.locked = pr.locked ? 1.0 : 0.0;
      s.usable = pr.usable ? 1.0 : 0.0;
    }
    in->heave_raw_new = accepted || !std::isfinite(measured);
    in->heave_raw = measured;
    if (!std::isfinite(measured)) in->heave_raw_period = 1.0 / layout_.mru.sample_rate;
    SaveFields(MruSample::Fields(), s, state + ControllerLayout::kMru);
    if (forecast_ && s.locked > 0) {  // accepted or coasted: the planner waits for it
      predictor_->Forecast(forecast_->data(), static_cast<int>(forecast_->size()));
      in->forecast = *forecast_;
    }
  }
  // Before SMOPA locks on, its starting model predicts H ahead but not the horizon: the planner
  // extrapolates one harmonic at the heave's mean frequency instead.
  in->forecast_expected = forecast_ != nullptr && s.locked > 0;
  const Prediction held{s.pred, s.pred_rate, s.pred_accel, s.locked > 0, s.usable > 0};
  const Prediction now = held.Advanced(d->time - s.time);
  in->heave = now.w;
  in->heave_rate = now.w_rate;
  in->heave_accel = now.w_accel;
  // Valid once the delay line holds a real sample and, with prediction, SMOPA's is usable.
  const bool filled = s.count > layout_.delay;
  in->heave_valid = filled && (layout_.predictor.horizon <= 0 || held.usable);
  in->heave_can_coast = filled && held.locked;
  in->heave_measured = true;
}

void ControllerBlock::Advance(const mjModel* m, mjData* d, int instance) const {
  const long step = std::lround(d->time / m->opt.timestep);
  if (step % wiring_.period_steps != 0) return;
  mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  const CylinderState cyl = CylinderActuator::ReadState(m, d, wiring_.cylinder);
  ControlInput in;
  in.x = d->qpos[wiring_.rod_qpos];
  in.v = d->qvel[wiring_.rod_dof];
  in.p_cap = cyl.p_cap;
  in.p_rod = cyl.p_rod;
  if (wiring_.tension_adr >= 0) {
    in.tension = layout_.sensor_faults.Tension(d->time, d->sensordata[wiring_.tension_adr]);
    in.tension_measured = true;
  }
  // The supply-line transducer and the spool's LVDT (the plant's own values, as measured).
  in.p_supply = InstanceOf<CylinderActuator>(d, wiring_.cylinder).SupplyPressure(d->time);
  in.spool = cyl.spool;
  if (layout_.mru_enabled) {
    SampleMru(m, d, state, step, &in);
  } else if (wiring_.heave_free) {
    TipHeave(d, &in);
  } else if (wiring_.heave_qpos >= 0) {
    in.heave = d->qpos[wiring_.heave_qpos];
    in.heave_rate = d->qvel[wiring_.heave_dof];
    in.heave_accel = d->qacc[wiring_.heave_dof];
  }
  in.enabled = d->ctrl[wiring_.ctrl] > -0.5;
  ControllerState next;
  const ControlOutput out =
      law_.Update(ControllerState::Load(state + ControllerLayout::kLaw), in, &next, planner_.get());
  next.Save(state + ControllerLayout::kLaw);
  const ControllerOutputs o{out.u,     static_cast<double>(out.mode), out.friction_est,
                            out.x_ref, out.phi2, in.heave, static_cast<double>(out.fault),
                            out.block, out.valve_gain};
  SaveFields(ControllerOutputs::Fields(), o, state + ControllerLayout::kOutputs);
}

void ControllerBlock::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<ControllerBlock>(kName, 0);
  plugin.nstate = +[](const mjModel* m, int instance) {
    try {
      return ControllerLayout::Of(m, instance).size;
    } catch (const ConfigError&) {
      return ControllerLayout::kMru;  // init reports the error
    }
  };
  BindReset<ControllerBlock>(&plugin);
  BindAdvance<ControllerBlock>(&plugin);
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
