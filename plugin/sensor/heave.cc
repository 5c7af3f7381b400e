#include "plugin/sensor/heave.h"

#include <cstdint>
#include <string>

#include "plugin/lifecycle.h"
#include "src/core/params.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.heave";

// World z of a site with every joint at qpos0: compose the body frames up to the world.
double ReferenceZ(const mjModel* m, int site) {
  mjtNum pos[3];
  mju_copy3(pos, m->site_pos + 3 * site);
  for (int b = m->site_bodyid[site]; b > 0; b = m->body_parentid[b]) {
    mjtNum rotated[3];
    mju_rotVecQuat(rotated, pos, m->body_quat + 4 * b);
    mju_add3(pos, rotated, m->body_pos + 3 * b);
  }
  return pos[2];
}

}  // namespace

std::unique_ptr<HeaveSensor> HeaveSensor::Create(const mjModel* m, int instance) {
  std::vector<Output> outputs;
  for (int j = 0; j < m->nsensor; ++j) {
    if (m->sensor_type[j] != mjSENS_PLUGIN || m->sensor_plugin[j] != instance) continue;
    if (m->sensor_objtype[j] != mjOBJ_SITE || m->sensor_objid[j] < 0) {
      const char* name = mj_id2name(m, mjOBJ_SENSOR, j);
      FailConfig(std::string(kName) + " sensor \"" + (name ? name : "?") +
                 "\": objtype must be \"site\" with an objname");
    }
    outputs.push_back({m->sensor_adr[j], m->sensor_objid[j], ReferenceZ(m, m->sensor_objid[j])});
  }
  return std::unique_ptr<HeaveSensor>(new HeaveSensor(std::move(outputs)));
}

void HeaveSensor::Compute(const mjModel* m, mjData* d, int, int) const {
  for (const Output& o : outputs_) {
    d->sensordata[o.sensor_adr] = d->site_xpos[3 * o.site + 2] - o.z_ref;
  }
}

void HeaveSensor::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<HeaveSensor>(kName, mjPLUGIN_SENSOR, mjSTAGE_POS);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
