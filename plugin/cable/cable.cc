#include "plugin/cable/cable.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"
#include "src/core/rope/pendulum.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cable";

thread_local int reference_depth = 0;

}  // namespace

bool InReferenceScratch() { return reference_depth > 0; }

ReferencePose::ReferencePose(const mjModel* m) {
  // No init may fail inside this mj_makeData (BindLifecycle): a failure there is a MuJoCo error,
  // which unwinds by longjmp, past the decrement, and this thread's later loads would all
  // believe they are in the scratch.
  ++reference_depth;
  d_ = mj_makeData(m);  // reset to qpos0
  --reference_depth;
  if (!d_) FailConfig("reference pose: mj_makeData failed");
  mj_kinematics(m, d_);
  mj_comPos(m, d_);
  mj_tendon(m, d_);
  mj_crb(m, d_);  // the mass matrix at the pose, for InverseMass
  mj_factorM(m, d_);
}

ReferencePose::~ReferencePose() { mj_deleteData(d_); }

double ReferencePose::InverseMass(const mjModel* m, const mjtNum* row) const {
  std::vector<mjtNum> x(row, row + m->nv);
  mj_solveM(m, d_, x.data(), row, 1);
  return mju_dot(x.data(), row, m->nv);
}

void CheckExplicitTimestep(const mjModel* m, const std::string& what, double k, double c, double w,
                           const std::string& fix) {
  const double limit = ExplicitStableTimestep(k, c, w);
  const double dt = m->opt.timestep;
  if (dt <= kTimestepMargin * limit) return;
  const double omega = std::sqrt(k * w);
  auto g3 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3g", v);
    return std::string(buf);
  };
  FailConfig("<option timestep> = " + FormatNumber(dt) + " s is too large for " + what + ": " +
             g3(k) + " N/m on an effective mass of " + g3(1 / w) + " kg, damping ratio " +
             g3(c * w / (2 * omega)) + " (" + g3(omega) + " rad/s), stepped explicitly, is " +
             "stable only below " + g3(limit) + " s; allowed: timestep <= " +
             g3(kTimestepMargin * limit) + " s (half that). " + fix);
}

RopeStatics Cable::Statics(const mjModel* m, const mjData* d, int instance) {
  const ParamSet rope_set = ReadConfig(m, instance, RopeParams::Specs(), kName);
  const ParamSet map_set = ReadConfig(m, instance, kCableMapping, kName);
  RopeStatics st;
  st.rope = RopeParams::From(rope_set);
  const std::string attr = std::string(kName) + " attribute 'tendon'";
  st.tendon = RequireId(m, mjOBJ_TENDON, map_set.Text("tendon"), attr);
  if (m->tendon_stiffness[st.tendon] != 0 || m->tendon_damping[st.tendon] != 0) {
    FailConfig(attr + " = \"" + map_set.Text("tendon") +
               "\": the tendon has stiffness or damping of its own; set both to 0, the rope "
               "force comes from this plugin");
  }
  const int last = m->tendon_adr[st.tendon] + m->tendon_num[st.tendon] - 1;
  if (m->wrap_type[last] != mjWRAP_SITE) {
    FailConfig(attr + " = \"" + map_set.Text("tendon") + "\": must end at a site (the hook)");
  }
  st.hung_body = m->site_bodyid[m->wrap_objid[last]];
  st.weight = m->body_subtreemass[st.hung_body] * mju_norm3(m->opt.gravity);
  st.length = d->ten_length[st.tendon];
  const double ea = st.rope.ea;
  if (st.rope.derived_length()) {
    st.rope.unstretched_length = StaticUnstretchedLength(ea, st.length, st.weight);
  } else if (st.rope.unstretched_length < 0.1) {
    FailConfig(std::string(kName) + " attribute 'unstretched_length' = " +
               FormatNumber(st.rope.unstretched_length) + ": must be 0 (derived) or in [0.1, 1e4] m");
  }
  const double l0 = st.rope.unstretched_length;
  st.tension = std::max(0.0, ea * (st.length - l0) / l0);
  if (std::abs(st.tension - st.weight) > 0.5 * st.weight) {
    FailConfig(std::string(kName) + " attribute 'unstretched_length' = " + FormatNumber(l0) +
               " m: at the reference pose the rope (" + FormatNumber(st.length) +
               " m long) would pull " + FormatNumber(st.tension) + " N on a body weighing " +
               FormatNumber(st.weight) + " N; leave the attribute out to derive it (" +
               FormatNumber(StaticUnstretchedLength(ea, st.length, st.weight)) + " m)");
  }
  if (st.tension > st.rope.mbl) {
    FailConfig(std::string(kName) + " attribute 'mbl' = " + FormatNumber(st.rope.mbl) +
               " N: the rope's static tension, " + FormatFigure(st.tension) + " N (the weight " +
               "it holds), is above its breaking load; use a stronger rope or a lighter payload");
  }
  return st;
}

namespace {

// The hung body's swing under the point where the rope leaves the vessel (the path's point
// before the hook) at the reference pose: the longer of its two horizontal axes' modes.
SwingModes HungBodySwing(const mjModel* m, const mjData* ref, const RopeStatics& st) {
  const int last = ref->ten_wrapadr[st.tendon] + ref->ten_wrapnum[st.tendon] - 1;
  const mjtNum* hook = ref->wrap_xpos + 3 * last;
  const mjtNum* exit = ref->wrap_xpos + 3 * (last - 1);
  const int body = st.hung_body;
  mjtNum d[3];
  mju_sub3(d, hook, exit);
  const double l = mju_norm3(d);
  mju_sub3(d, hook, ref->xipos + 3 * body);
  const double a = mju_norm3(d);
  // The body's inertia about the world's x and y axes through its centre: R diag(I) R^T.
  const mjtNum* r = ref->ximat + 9 * body;
  const mjtNum* inertia = m->body_inertia + 3 * body;
  SwingModes longest;
  for (int axis = 0; axis < 2; ++axis) {
    double i_axis = 0;
    for (int k = 0; k < 3; ++k) i_axis += r[3 * axis + k] * r[3 * axis + k] * inertia[k];
    const SwingModes s = CompoundPendulumModes(l, a, m->body_subtreemass[body], i_axis,
                                               mju_norm3(m->opt.gravity));
    if (s.period > longest.period) longest = s;
  }
  return longest;
}

}  // namespace

std::vector<std::pair<std::string, double>> Cable::Derived(const mjModel* m, int instance) {
  const ParamSet given = ReadConfig(m, instance, RopeParams::Specs(), kName);
  const ReferencePose ref(m);
  const RopeStatics st = Statics(m, ref.data(), instance);
  std::vector<std::pair<std::string, double>> out;
  if (RopeParams::From(given).derived_length()) {
    out.emplace_back("unstretched_length", st.rope.unstretched_length);
  }
  if (given.Real("mbl") == 0) out.emplace_back("mbl", st.rope.mbl);
  const SwingModes swing = HungBodySwing(m, ref.data(), st);
  out.emplace_back("swing_period", swing.period);
  out.emplace_back("rocking_period", swing.rocking_period);
  return out;
}

std::unique_ptr<Cable> Cable::Create(const mjModel* m, int instance) {
  if (InReferenceScratch()) {  // the scratch only needs kinematics: no length to derive
    RopeParams rope = RopeParams::From(ReadConfig(m, instance, RopeParams::Specs(), kName));
    if (rope.derived_length()) rope.unstretched_length = 1.0;
    const ParamSet map_set = ReadConfig(m, instance, kCableMapping, kName);
    return std::unique_ptr<Cable>(new Cable(
        rope, RequireId(m, mjOBJ_TENDON, map_set.Text("tendon"), "ahc.cable attribute 'tendon'")));
  }
  const ReferencePose ref(m);
  const RopeStatics st = Statics(m, ref.data(), instance);
  // The rope's axial mode along the tendon (on the AHC's moving pulley, twice the rod's motion,
  // and the payload): J M^-1 J^T of the tendon-length row.
  std::vector<mjtNum> row(m->nv, 0.0);
  const int adr = m->ten_J_rowadr[st.tendon];
  for (int k = 0; k < m->ten_J_rownnz[st.tendon]; ++k) {
    row[m->ten_J_colind[adr + k]] = ref.data()->ten_J[adr + k];
  }
  CheckExplicitTimestep(m, std::string(kName) + "'s rope (EA / L0 along tendon \"" +
                               mj_id2name(m, mjOBJ_TENDON, st.tendon) + "\")",
                        st.rope.ea / st.rope.unstretched_length, st.rope.damping,
                        ref.InverseMass(m, row.data()),
                        "Use a smaller timestep, or a softer (ea) or longer rope.");
  return std::unique_ptr<Cable>(new Cable(st.rope, st.tendon));
}

void Cable::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  const double tension = RopeTension(rope_, d->ten_length[tendon_], d->ten_velocity[tendon_]);
  if (capability & mjPLUGIN_PASSIVE) {
    // Generalized force of a tension along the tendon: -T * J (sparse row of ten_J).
    const int adr = m->ten_J_rowadr[tendon_];
    for (int k = 0; k < m->ten_J_rownnz[tendon_]; ++k) {
      d->qfrc_passive[m->ten_J_colind[adr + k]] -= tension * d->ten_J[adr + k];
    }
  }
  if (capability & mjPLUGIN_SENSOR) {
    for (int j = 0; j < m->nsensor; ++j) {
      if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) {
        d->sensordata[m->sensor_adr[j]] = tension;
      }
    }
  }
}

void Cable::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<Cable>(kName, mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR, mjSTAGE_VEL);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
