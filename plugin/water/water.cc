#include "plugin/water/water.h"

#include <cmath>
#include <iterator>
#include <string>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"
#include "plugin/vessel/vessel.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.water";

bool Is(const mjModel* m, int instance, const char* name) {
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[instance]);
  return p && std::string(p->name) == name;
}

}  // namespace

RopeWater WaterSetup::ForRope(double mu) const {
  if (!present()) return {};
  RopeWater out = RopeWater::In(water.density, g, mu);
  out.current = current;
  return out;
}

double WaterSetup::StillSubmerged(double centre_z) const {
  if (!present() || payload_body < 0) return 0.0;
  return ahc::StillSubmerged(payload, centre_z);
}

WaterSetup Water::Of(const mjModel* m) {
  WaterSetup w;
  for (int i = 0; i < m->nplugin; ++i) {
    if (!Is(m, i, kName)) continue;
    if (w.instance >= 0) {
      FailConfig(std::string(kName) + ": more than one instance (\"" +
                 (mj_id2name(m, mjOBJ_PLUGIN, w.instance) ?: "?") + "\" and \"" +
                 (mj_id2name(m, mjOBJ_PLUGIN, i) ?: "?") + "\"); a model has one sea");
    }
    w.instance = i;
  }
  if (w.instance < 0) return w;
  const int i = w.instance;
  w.water = WaterParams::From(ReadConfig(m, i, WaterParams::Specs(), kName));
  w.payload = PayloadHydroParams::From(ReadConfig(m, i, PayloadHydroParams::Specs(), kName));
  const ParamSet map = ReadConfig(m, i, kWaterMapping, kName);
  w.g = mju_norm3(m->opt.gravity);
  if (!(w.g > 0)) FailConfig(std::string(kName) + ": needs gravity (buoyancy)");
  if (m->opt.gravity[0] != 0 || m->opt.gravity[1] != 0) {
    FailConfig(std::string(kName) + ": gravity must point along -z (z is up, 0 at mean sea level)");
  }
  if (!map.Text("payload").empty()) {
    w.payload_body = RequireId(m, mjOBJ_BODY, map.Text("payload"),
                               std::string(kName) + " attribute 'payload'");
  }
  double heading = 0, ramp = 0;  // without a sea: world axes, no start-up ramp
  if (!map.Text("sea").empty()) {
    const std::string attr = std::string(kName) + " attribute 'sea'";
    const int sea = RequireId(m, mjOBJ_PLUGIN, map.Text("sea"), attr);
    if (!Is(m, sea, "ahc.vessel")) {
      FailConfig(attr + " = \"" + map.Text("sea") + "\": not an ahc.vessel instance");
    }
    const VesselSea surface = Vessel::SeaOf(m, sea);
    w.waves = WaveField(surface.components, w.water.depth, w.g, surface.ramp, surface.frame);
    heading = surface.heading;
    ramp = surface.ramp;
  }
  w.current = w.water.Current(heading, ramp);
  return w;
}

std::unique_ptr<Water> Water::Create(const mjModel* m, int instance) {
  WaterSetup setup = Of(m);
  int dof = -1;
  double mass = 0;
  const std::string attr = std::string(kName) + " attribute 'payload'";
  if (setup.payload_body >= 0) {
    const int b = setup.payload_body;
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    const std::string quoted = std::string(" = \"") + (name ? name : "?") + "\"";
    if (m->body_jntnum[b] != 1 || m->jnt_type[m->body_jntadr[b]] != mjJNT_FREE) {
      FailConfig(attr + quoted + ": must be a body on one free joint");
    }
    if (mju_norm3(m->body_ipos + 3 * b) > 1e-9) {
      FailConfig(attr + quoted + ": its centre of mass must be at its frame origin (the centre "
                 "of its height); <inertial pos> is " +
                 FormatNumber(mju_norm3(m->body_ipos + 3 * b)) + " m off");
    }
    if (m->body_subtreemass[b] != m->body_mass[b]) {
      FailConfig(attr + quoted + ": must have no child bodies (its mass moves as one)");
    }
    dof = m->jnt_dofadr[m->body_jntadr[b]];
    mass = m->body_mass[b];
    // Above the seabed, where the water has a depth.
    if (setup.water.depth > 0 && !InReferenceScratch()) {
      const ReferencePose ref(m);
      const double bottom = ref.data()->xpos[3 * b + 2] - 0.5 * setup.payload.height;
      if (bottom < -setup.water.depth) {
        FailConfig(std::string(kName) + " attribute water_depth = " +
                   FormatNumber(setup.water.depth) + " m: the payload" + quoted.substr(2) +
                   " hangs with its bottom " + FormatNumber(std::round(-bottom * 100) / 100) +
                   " m down, below the seabed; the depth must be at least that");
      }
    }
  }
  // The ropes and cables must have applied their forces before this plugin computes.
  for (int i = instance + 1; i < m->nplugin; ++i) {
    if (Is(m, i, "ahc.rope") || Is(m, i, "ahc.cable")) {
      FailConfig(std::string(kName) + ": must be declared after the " +
                 mjp_getPluginAtSlot(m->plugin[i])->name + " instance \"" +
                 (mj_id2name(m, mjOBJ_PLUGIN, i) ?: "?") + "\" (the added mass acts on the "
                 "sum of the other forces, and MuJoCo computes plugins in declaration order)");
    }
  }
  return std::unique_ptr<Water>(new Water(std::move(setup), dof, mass));
}

void Water::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  if (capability & mjPLUGIN_PASSIVE) {
    last_ = Report();
    if (dof_ >= 0) {
      const int b = setup_.payload_body;
      const Vec3 centre(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      const Vec3 velocity(d->qvel[dof_], d->qvel[dof_ + 1], d->qvel[dof_ + 2]);
      const WaveField::Phases& phases =
          setup_.waves.Prepare(centre.x(), centre.y(), d->time, &phases_);
      const PayloadLoads loads =
          PayloadHydrodynamics(setup_.payload, setup_.water.density, setup_.g, setup_.waves,
                               phases, centre, velocity, setup_.current);
      const WaterKinematics k = setup_.waves.At(phases, centre.x(), centre.y(), centre.z());
      last_.w = k.w;
      last_.w_dot = k.w_dot;
      // Every other force on the payload's translation (a free joint's first three dofs are
      // world-frame forces at the frame origin, the centre of mass here).
      Vec3 other;
      for (int k = 0; k < 3; ++k) {
        other(k) = d->qfrc_passive[dof_ + k] + d->qfrc_applied[dof_ + k] +
                   d->xfrc_applied[6 * b + k] + mass_ * m->opt.gravity[k];
      }
      const Vec3 f = AddedMassForce(mass_, loads, other);
      mjtNum force[3] = {f.x(), f.y(), f.z()}, torque[3] = {0, 0, 0};
      mj_applyFT(m, d, force, torque, d->xpos + 3 * b, b, d->qfrc_passive);
      last_.eta = loads.eta;
      last_.submerged = loads.submerged;
      last_.buoyancy = loads.buoyancy;
      last_.force = f.z();
      last_.slam = loads.slam;
      last_.static_tension = mass_ * setup_.g - loads.buoyancy;
    }
  }
  if (capability & mjPLUGIN_SENSOR) {
    const double values[] = {last_.eta,   last_.submerged,      last_.buoyancy, last_.force,
                             last_.slam,  last_.static_tension, last_.w,        last_.w_dot};
    static_assert(std::size(values) == std::size(kWaterQuantities));
    for (int j = 0; j < m->nsensor; ++j) {
      if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) {
        for (int k = 0; k < static_cast<int>(std::size(values)); ++k) {
          d->sensordata[m->sensor_adr[j] + k] = values[k];
        }
      }
    }
  }
}

void Water::Visualize(const mjModel* m, const mjData* d, mjvScene* scn) const {
  static constexpr float kRgba[4] = {0.08f, 0.30f, 0.40f, 0.55f};
  const double cx = setup_.payload_body >= 0 ? d->xpos[3 * setup_.payload_body] : 0.0;
  const double cy = setup_.payload_body >= 0 ? d->xpos[3 * setup_.payload_body + 1] : 0.0;
  const double thickness = 0.02, reach = 400, span = 400;
  // Strips across the primary waves' travel (dx, dy), from edge to edge, each tilted to join its
  // neighbours: a piecewise-linear surface along the travel through the payload.
  const double dx = std::cos(setup_.waves.direction()), dy = std::sin(setup_.waves.direction());
  const WaveField::Phases& phases = setup_.waves.Prepare(cx, cy, d->time, &drawn_);
  auto eta_at = [&](double s) { return setup_.waves.Elevation(phases, cx + s * dx, cy + s * dy); };
  double s = -reach, eta0 = eta_at(s);
  while (s < reach && scn->ngeom < scn->maxgeom) {
    const double off = std::abs(s);
    const double w = off < 25 ? 0.5 : off < 100 ? 5.0 : 20.0;
    const double eta1 = eta_at(s + w);
    const double len = std::hypot(w, eta1 - eta0), c = w / len, sn = (eta1 - eta0) / len;
    mjvGeom* g = scn->geoms + scn->ngeom;
    const mjtNum size[3] = {0.5 * len, span, thickness};
    // Box axes: x along the travel up the slope, y along the crest, z their normal; the top face
    // on the line between the edges.
    const mjtNum mat[9] = {c * dx, -dy, -sn * dx, c * dy, dx, -sn * dy, sn, 0, c};
    const double mid = s + 0.5 * w;
    const mjtNum pos[3] = {cx + mid * dx + sn * dx * thickness, cy + mid * dy + sn * dy * thickness,
                           0.5 * (eta0 + eta1) - c * thickness};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, mat, kRgba);
    g->category = mjCAT_DECOR;
    ++scn->ngeom;
    s += w;
    eta0 = eta1;
  }
  (void)m;
}

void Water::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<Water>(kName, mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR, mjSTAGE_VEL);
  plugin.visualize = +[](const mjModel* m, mjData* d, const mjvOption*, mjvScene* scn,
                         int instance) {
    if (d->plugin_data[instance]) InstanceOf<Water>(d, instance).Visualize(m, d, scn);
  };
  plugin.nsensordata = +[](const mjModel*, int, int) {
    return static_cast<int>(std::size(kWaterQuantities));
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
