#include "plugin/vessel/vessel.h"

#include <cstdint>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.vessel";

std::vector<const char*> Attributes() {
  std::vector<const char*> names = AttributeNames(SeaStateParams::Specs());
  for (const char* n : AttributeNames(kVesselMapping)) names.push_back(n);
  return names;
}

}  // namespace

std::unique_ptr<Vessel> Vessel::Create(const mjModel* m, int instance) {
  const ParamSet sea_set = ReadConfig(m, instance, SeaStateParams::Specs(), kName);
  const ParamSet map_set = ReadConfig(m, instance, kVesselMapping, kName);
  SeaState sea(SeaStateParams::From(sea_set));
  const std::string joint_attr = std::string(kName) + " attribute 'joint'";
  const int joint = RequireId(m, mjOBJ_JOINT, map_set.Text("joint"), joint_attr);
  if (m->jnt_type[joint] != mjJNT_SLIDE) {
    FailConfig(joint_attr + " = \"" + map_set.Text("joint") + "\": must be a slide joint");
  }
  const mjtNum* axis = m->jnt_axis + 3 * joint;
  if (axis[0] != 0 || axis[1] != 0 || axis[2] != 1 || m->jnt_bodyid[joint] == 0 ||
      m->body_parentid[m->jnt_bodyid[joint]] != 0) {
    FailConfig(joint_attr + " = \"" + map_set.Text("joint") +
               "\": must be a vertical (axis 0 0 1) slide joint of a body in the world");
  }
  const double mass = m->body_subtreemass[m->jnt_bodyid[joint]];
  return std::unique_ptr<Vessel>(
      new Vessel(std::move(sea), m->jnt_qposadr[joint], m->jnt_dofadr[joint], mass));
}

void Vessel::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  const HeaveSample s = sea_.Heave(d->time);
  if (capability & mjPLUGIN_PASSIVE) {
    d->qfrc_passive[dof_adr_] += HeaveDriveForce(subtree_mass_, -m->opt.gravity[2], s.zdd);
  }
  if (capability & mjPLUGIN_SENSOR) {
    for (int j = 0; j < m->nsensor; ++j) {
      if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) {
        d->sensordata[m->sensor_adr[j]] = s.z;
      }
    }
  }
}

void Vessel::Advance(const mjModel* m, mjData* d) const {
  const HeaveSample s = sea_.Heave(d->time);
  d->qpos[qpos_adr_] = s.z;
  d->qvel[dof_adr_] = s.zd;
}

void Vessel::RegisterPlugin() {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags |= mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR;
  plugin.needstage = mjSTAGE_POS;
  static const std::vector<const char*> attributes = Attributes();
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  plugin.nstate = +[](const mjModel*, int) { return 0; };
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  plugin.init = +[](const mjModel* m, mjData* d, int instance) {
    try {
      d->plugin_data[instance] = reinterpret_cast<uintptr_t>(Create(m, instance).release());
      return 0;
    } catch (const ConfigError& e) {
      mju_warning("%s", e.what());
      return -1;
    }
  };
  plugin.destroy = +[](mjData* d, int instance) {
    delete reinterpret_cast<Vessel*>(d->plugin_data[instance]);
    d->plugin_data[instance] = 0;
  };
  plugin.reset = +[](const mjModel*, mjtNum*, void*, int) {};
  plugin.compute = +[](const mjModel* m, mjData* d, int instance, int capability) {
    reinterpret_cast<const Vessel*>(d->plugin_data[instance])->Compute(m, d, instance, capability);
  };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    reinterpret_cast<const Vessel*>(d->plugin_data[instance])->Advance(m, d);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
