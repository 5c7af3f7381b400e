#include "plugin/vessel/vessel.h"

#include <cstdint>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.vessel";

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

HeaveSample Vessel::HeaveAt(const mjModel* m, double t) const {
  if (!stepper_ || stepper_->dt() != m->opt.timestep) {
    stepper_ = std::make_unique<HeaveStepper>(&sea_, m->opt.timestep);
  }
  return stepper_->At(t);
}

void Vessel::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  const HeaveSample s = HeaveAt(m, d->time);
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
  const HeaveSample s = HeaveAt(m, d->time);
  d->qpos[qpos_adr_] = s.z;
  d->qvel[dof_adr_] = s.zd;
}

void Vessel::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<Vessel>(kName, mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR, mjSTAGE_POS);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    InstanceOf<Vessel>(d, instance).Advance(m, d);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
