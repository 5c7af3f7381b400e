#include "plugin/cable/rope.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"
#include "plugin/water/water.h"
#include "plugin/winch/winch.h"
#include "src/core/rope/pendulum.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.rope";
constexpr float kRopeRgba[4] = {0.12f, 0.12f, 0.12f, 1.0f};

Vec3 ToVec(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }

// Linear velocity of a site (world frame) from the step's kinematics.
// After the nodes' state: the exit point's and the hook's velocities at the last step's start
// and whether they are set (0 after a reset): the ends' accelerations over the step.
constexpr int kEndsState = 7;

Vec3 SiteVelocity(const mjModel* m, const mjData* d, int site) {
  mjtNum v[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, site, v, 0);
  return Vec3(v[3], v[4], v[5]);
}

// A site's velocity from qvel through its Jacobian at the kinematics now: in advance, where qvel
// is already the step's new one and the kinematics still the old (jac: 3 nv scratch).
Vec3 SiteVelocityFromQvel(const mjModel* m, const mjData* d, int site, mjtNum* jac) {
  mj_jacSite(m, d, jac, nullptr, site);
  mjtNum v[3];
  mju_mulMatVec(v, jac, d->qvel, 3, m->nv);
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace

std::vector<std::pair<std::string, double>> Rope::Derived(const mjModel* m, int instance) {
  const ParamSet given = ReadConfig(m, instance, WireRopeParams::Specs(), kName);
  const WireRopeParams p = WireRopeParams::From(given);
  std::vector<std::pair<std::string, double>> out;
  if (given.Real("ea") == 0) out.emplace_back("ea", p.ea);
  if (given.Real("mass_per_length") == 0) out.emplace_back("mass_per_length", p.mass_per_length);
  if (given.Real("mbl") == 0) out.emplace_back("mbl", p.mbl);
  // The payload's swing on the hanging rope (src/core/rope/pendulum.h), weights in the water it hangs
  // in, the payload's heave added mass standing in for its sway added mass.
  const WireRopeStatics st = Statics(m, instance);
  const double rope_weight = st.mass_per_length * st.g - st.water.buoyancy;
  out.emplace_back("swing_period",
                   HeavyRopeSwingPeriod(st.length, rope_weight, st.mass_per_length,
                                        st.payload_weight, st.payload_mass + st.added_mass));
  return out;
}

WireRopeStatics Rope::Statics(const mjModel* m, int instance) {
  WireRopeStatics st;
  st.params = WireRopeParams::From(ReadConfig(m, instance, WireRopeParams::Specs(), kName));
  const ParamSet map = ReadConfig(m, instance, kRopeMapping, kName);
  const std::string tattr = std::string(kName) + " attribute 'tendon'";
  st.tendon = RequireId(m, mjOBJ_TENDON, map.Text("tendon"), tattr);
  if (m->tendon_stiffness[st.tendon] != 0 || m->tendon_damping[st.tendon] != 0) {
    FailConfig(tattr + " = \"" + map.Text("tendon") + "\": the tendon has stiffness or damping "
               "of its own; set both to 0, the rope force comes from this plugin");
  }
  const int last = m->tendon_adr[st.tendon] + m->tendon_num[st.tendon] - 1;
  if (m->wrap_type[last] != mjWRAP_SITE) {
    FailConfig(tattr + " = \"" + map.Text("tendon") + "\": must end at a site (where the rope "
               "leaves the last sheave)");
  }
  st.exit_site = m->wrap_objid[last];
  st.hook_site =
      RequireId(m, mjOBJ_SITE, map.Text("hook"), std::string(kName) + " attribute 'hook'");
  const Vec3 gravity = ToVec(m->opt.gravity);
  st.g = gravity.norm();
  st.payload_mass = m->body_subtreemass[m->site_bodyid[st.hook_site]];
  st.payload_weight = st.payload_mass * st.g;
  st.mass_per_length = st.params.mass_per_length;
  st.mbl = st.params.mbl;
  if (!(st.g > 0)) FailConfig(std::string(kName) + ": needs gravity (the rope hangs)");
  const ReferencePose ref(m);
  st.top = ToVec(ref.data()->site_xpos + 3 * st.exit_site);
  st.hook = ToVec(ref.data()->site_xpos + 3 * st.hook_site);
  st.air_length = ref.data()->ten_length[st.tendon];
  const Vec3 span = st.hook - st.top;
  const double down = span.dot(gravity / st.g);
  const double off = (span - down * gravity / st.g).norm();
  if (!(down > 0) || off > 0.01 * down) {
    FailConfig(std::string(kName) + " attribute 'hook' = \"" + map.Text("hook") + "\": the hook "
               "must hang below the exit point (site \"" +
               std::string(mj_id2name(m, mjOBJ_SITE, st.exit_site) ?: "?") + "\"), within 1 % of "
               "the vertical; it is " + FormatNumber(down) + " m below and " + FormatNumber(off) +
               " m to the side");
  }
  // In water: the payload's weight in water at the reference pose, and its added mass there.
  const WaterSetup water = Water::Of(m);
  const int hook_body = m->site_bodyid[st.hook_site];
  st.water = water.ForRope(st.mass_per_length);
  if (water.present() && water.payload_body == hook_body) {
    const double s = water.StillSubmerged(ref.data()->xpos[3 * hook_body + 2]);
    st.payload_weight -= water.water.density * st.g * water.payload.volume * s;
    st.added_mass = s * water.payload.FullAddedMass(water.water.density);
    if (!(st.payload_weight > 0)) {
      FailConfig("ahc.water attribute volume = " + FormatNumber(water.payload.volume) +
                 " m^3: the payload (" + FormatNumber(st.payload_mass) + " kg) floats: it "
                 "displaces " + FormatNumber(std::round(water.water.density *
                                                        water.payload.volume * s)) +
                 " kg of water where it hangs, so no rope holds it; the volume must be below " +
                 FormatNumber(std::floor(1e3 * st.payload_mass / water.water.density) / 1e3) +
                 " m^3");
    }
  }
  st.length =
      WireRope::LengthForDistance(st.params, st.top, st.hook, st.payload_weight, gravity, st.water);
  const WireRope rope(st.params, st.length, st.payload_mass, gravity, st.water);
  st.sheave_tension = rope.Static(st.top, span.normalized(), st.payload_weight).sheave_tension;
  const double top_tension = st.payload_mass * st.g + st.mass_per_length * st.length * st.g;
  if (top_tension > st.mbl) {
    FailConfig(std::string(kName) + ": the static top tension " +
               FormatNumber(std::round(top_tension)) + " N (payload " +
               FormatNumber(st.payload_mass) + " kg, " +
               FormatNumber(std::round(st.length * 1e3) / 1e3) + " m of rope at " +
               FormatNumber(std::round(st.mass_per_length * 1e4) / 1e4) +
               " kg/m) is above the rope's MBL " +
               FormatNumber(std::round(st.mbl)) + " N");
  }
  return st;
}

std::unique_ptr<Rope> Rope::Create(const mjModel* m, int instance) {
  Wiring w;
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (!p || std::string(p->name) != "ahc.winch" || WinchPlugin::RopeOf(m, i) != instance) {
      continue;
    }
    if (w.winch >= 0) FailConfig(std::string(kName) + ": more than one ahc.winch feeds it");
    w.winch = i;
  }
  if (InReferenceScratch()) {
    // The scratch only needs kinematics: a placeholder chain (no statics to derive).
    const WireRopeParams p =
        WireRopeParams::From(ReadConfig(m, instance, WireRopeParams::Specs(), kName));
    const ParamSet map = ReadConfig(m, instance, kRopeMapping, kName);
    w.tendon = RequireId(m, mjOBJ_TENDON, map.Text("tendon"), "ahc.rope attribute 'tendon'");
    const int last = m->tendon_adr[w.tendon] + m->tendon_num[w.tendon] - 1;
    w.exit_site = m->wrap_objid[last];
    w.hook_site = RequireId(m, mjOBJ_SITE, map.Text("hook"), "ahc.rope attribute 'hook'");
    w.exit_body = m->site_bodyid[w.exit_site];
    w.hook_body = m->site_bodyid[w.hook_site];
    WireRope rope(p, 1.0, 1.0, Vec3(0, 0, -1));
    return std::unique_ptr<Rope>(new Rope(std::move(rope), w, 1.0,
                                          std::vector<double>(6 * (p.segments - 1), 0.0), {}));
  }
  const WireRopeStatics st = Statics(m, instance);
  w.tendon = st.tendon;
  w.exit_site = st.exit_site;
  w.hook_site = st.hook_site;
  w.exit_body = m->site_bodyid[st.exit_site];
  w.hook_body = m->site_bodyid[st.hook_site];
  WireRope rope(st.params, st.length, st.payload_mass, ToVec(m->opt.gravity),
                st.water);
  {
    // The nodes step implicitly; the bottom segment's force on the hook body does not: its
    // spring (EA / segment length, strain-rate damping) on the body's inverse mass along the rope
    // (vertical at rest) must be stable at the model timestep.
    const ReferencePose ref(m);
    std::vector<mjtNum> jac(3 * m->nv);
    mj_jacSite(m, ref.data(), jac.data(), nullptr, w.hook_site);
    const Vec3 down = ToVec(m->opt.gravity).normalized();
    std::vector<mjtNum> row(m->nv);
    for (int j = 0; j < m->nv; ++j) {
      row[j] = down.x() * jac[j] + down.y() * jac[m->nv + j] + down.z() * jac[2 * m->nv + j];
    }
    const double k = rope.params().ea / rope.segment_length();
    CheckExplicitTimestep(
        m, std::string(kName) + "'s bottom segment (EA / " +
               FormatNumber(std::round(rope.segment_length() * 1e3) / 1e3) +
               " m) on the hook body \"" +
               (mj_id2name(m, mjOBJ_BODY, w.hook_body) ?: "?") + "\"",
        k, k * rope.damping_time(), ref.InverseMass(m, row.data()),
        "Use fewer segments (rope.segments), a smaller timestep, or a softer rope (rope.ea).");
  }
  std::vector<double> initial(rope.StateSize() + kEndsState, 0.0);
  const double air_l0 =
      rope.StaticState(st.top, st.hook, st.payload_weight, st.air_length, initial.data());
  WaveField waves = st.water.buoyancy > 0 ? Water::Of(m).waves : WaveField();
  std::unique_ptr<Rope> out(
      new Rope(std::move(rope), w, air_l0, std::move(initial), std::move(waves)));
  out->jac_.assign(3 * m->nv, 0.0);
  return out;
}

void Rope::Reset(mjtNum* state) const { std::copy(initial_.begin(), initial_.end(), state); }

double Rope::EndWet(const Vec3& p, const WaveField::Phases& phases) const {
  // z: the end piece's centre (it reaches half a segment from its end).
  if (rope_.water().buoyancy <= 0) return 0.0;
  const double half = 0.5 * rope_.segment_length();
  if (p.z() - 0.5 * half > waves_.crest()) return 0.0;
  if (waves_.Deep(p.z() + 0.5 * half)) return 1.0;
  return WetFraction(p.z(), waves_.Elevation(phases, p.x(), p.y()), half);
}

RopeEnds Rope::Ends(const mjModel* m, const mjData* d, double t) const {
  RopeEnds e;
  e.top = ToVec(d->site_xpos + 3 * w_.exit_site);
  e.top_velocity = SiteVelocity(m, d, w_.exit_site);
  e.air_length = d->ten_length[w_.tendon];
  e.air_rate = d->ten_velocity[w_.tendon];
  e.hook = ToVec(d->site_xpos + 3 * w_.hook_site);
  e.hook_velocity = SiteVelocity(m, d, w_.hook_site);
  if (w_.winch >= 0) {
    const WinchState winch = WinchPlugin::ReadState(m, d, w_.winch);
    e.paid_out = winch.paid_out;
    e.paid_out_rate = winch.rate;
    e.paid_out_acceleration = winch.acceleration;
  }
  if (rope_.water().buoyancy > 0) {
    const WaveField::Phases& phases = waves_.Prepare(e.top.x(), e.top.y(), t, &phases_);
    // The end pieces' centres, along the straight line between the ends.
    const Vec3 span = e.hook - e.top;
    const Vec3 in = span.norm() > 0 ? Vec3(span.normalized()) : Vec3::Zero();
    const Vec3 top_piece = rope_.EndPieceCentre(e.top, in);
    const Vec3 hook_piece = rope_.EndPieceCentre(e.hook, -in);
    e.top_wet = EndWet(top_piece, phases);
    e.hook_wet = EndWet(hook_piece, phases);
  }
  return e;
}

void Rope::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  const mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  RopeEnds e = Ends(m, d, d->time);
  const mjtNum* last = state + rope_.StateSize();  // the ends' velocities a step ago
  if (last[6] != 0) {
    const double dt = m->opt.timestep;
    e.top_acceleration = (e.top_velocity - Vec3(last[0], last[1], last[2])) / dt;
    e.hook_acceleration = (e.hook_velocity - Vec3(last[3], last[4], last[5])) / dt;
  }
  const RopeForces f = rope_.Forces(state, e, air_l0_);
  if (capability & mjPLUGIN_PASSIVE) {
    const int adr = m->ten_J_rowadr[w_.tendon];
    for (int k = 0; k < m->ten_J_rownnz[w_.tendon]; ++k) {
      d->qfrc_passive[m->ten_J_colind[adr + k]] -= f.sheave_tension * d->ten_J[adr + k];
    }
    mjtNum force[3], torque[3] = {0, 0, 0}, point[3];
    // The top segment pulls the exit point toward node 1; its upper half hangs there.
    for (int k = 0; k < 3; ++k) {
      force[k] = f.top_tension * f.top_direction(k) + f.top_piece(k);
      point[k] = e.top(k);
    }
    mj_applyFT(m, d, force, torque, point, w_.exit_body, d->qfrc_passive);
    // The bottom segment and its lower half (weight and inertia) on the payload, at the hook.
    for (int k = 0; k < 3; ++k) {
      force[k] = f.bottom_tension * f.bottom_direction(k) + f.hook_piece(k);
      point[k] = e.hook(k);
    }
    mj_applyFT(m, d, force, torque, point, w_.hook_body, d->qfrc_passive);
  }
  if (capability & mjPLUGIN_SENSOR) {
    for (int j = 0; j < m->nsensor; ++j) {
      if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) {
        d->sensordata[m->sensor_adr[j]] = f.sheave_tension;
        d->sensordata[m->sensor_adr[j] + 1] = f.hook_tension;
        d->sensordata[m->sensor_adr[j] + 2] = e.paid_out > 0 ? e.paid_out : rope_.length();
      }
    }
  }
}

void Rope::Advance(const mjModel* m, mjData* d, int instance) const {
  // d->time is already t + dt here; the ends (site kinematics) are still those at t.
  const double t = d->time - m->opt.timestep;
  double* state = d->plugin_state + m->plugin_stateadr[instance];
  RopeEnds e = Ends(m, d, t);
  const Vec3 top_now = e.top_velocity, hook_now = e.hook_velocity;  // at t, for the next compute
  // The ends move over the step with their new velocities (MuJoCo's semi-implicit Euler: q(t +
  // dt) = q(t) + dt qvel(t + dt)), so the end segments act with the ends where they arrive; with
  // the old ones the bottom segment pulled the payload one step late, an apparent extra mass
  // (EA / l)(dt^2 + tau dt) that grew as the segments were refined.
  e.top_velocity = SiteVelocityFromQvel(m, d, w_.exit_site, jac_.data());
  e.hook_velocity = SiteVelocityFromQvel(m, d, w_.hook_site, jac_.data());
  const int adr = m->ten_J_rowadr[w_.tendon];
  e.air_rate = 0;
  for (int k = 0; k < m->ten_J_rownnz[w_.tendon]; ++k) {
    e.air_rate += d->ten_J[adr + k] * d->qvel[m->ten_J_colind[adr + k]];
  }
  if (!external_.empty()) {
    rope_.WaterLoads(state, e, waves_, waves_.Prepare(e.top.x(), e.top.y(), t, &phases_),
                     external_, damping_, added_mass_);
  }
  rope_.Step(state, e, air_l0_, m->opt.timestep, external_, damping_, &ws_, added_mass_);
  double* last = state + rope_.StateSize();
  for (int k = 0; k < 3; ++k) {
    last[k] = top_now(k);
    last[3 + k] = hook_now(k);
  }
  last[6] = 1;
}

void Rope::Visualize(const mjModel* m, const mjData* d, mjvScene* scn, int instance) const {
  const mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  const int n = rope_.nodes();
  const double width = 0.5 * std::max(rope_.params().diameter, 0.02);
  Vec3 prev = ToVec(d->site_xpos + 3 * w_.exit_site);
  for (int i = 0; i <= n && scn->ngeom < scn->maxgeom; ++i) {
    const Vec3 next = i < n ? ToVec(state + 3 * i) : ToVec(d->site_xpos + 3 * w_.hook_site);
    mjvGeom* g = scn->geoms + scn->ngeom;
    mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kRopeRgba);
    mjv_connector(g, mjGEOM_CAPSULE, width, prev.data(), next.data());
    g->category = mjCAT_DECOR;
    ++scn->ngeom;
    prev = next;
  }
}

void Rope::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<Rope>(kName, mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR, mjSTAGE_VEL);
  plugin.nstate = +[](const mjModel* m, int instance) {
    try {
      const WireRopeParams p =
          WireRopeParams::From(ReadConfig(m, instance, WireRopeParams::Specs(), kName));
      return 6 * (p.segments - 1) + kEndsState;
    } catch (const ConfigError&) {
      return 0;  // init reports the error
    }
  };
  BindReset<Rope>(&plugin);
  plugin.nsensordata = +[](const mjModel*, int, int) {
    return static_cast<int>(std::size(kRopeQuantities));
  };
  BindAdvance<Rope>(&plugin);
  plugin.visualize = +[](const mjModel* m, mjData* d, const mjvOption*, mjvScene* scn,
                         int instance) {
    if (d->plugin_data[instance]) InstanceOf<Rope>(d, instance).Visualize(m, d, scn, instance);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
