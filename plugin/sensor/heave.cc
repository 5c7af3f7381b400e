#include "plugin/sensor/heave.h"

#include <cstdint>
#include <string>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"
#include "src/core/base/params.h"
#include "src/core/sea/vessel_motion.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.heave";

// A site's frame with every joint at qpos0: compose the body frames up to the world.
void ReferenceFrame(const mjModel* m, int site, mjtNum pos[3], mjtNum rot[9]) {
  mjtNum quat[4];
  mju_copy3(pos, m->site_pos + 3 * site);
  mju_copy4(quat, m->site_quat + 4 * site);
  for (int b = m->site_bodyid[site]; b > 0; b = m->body_parentid[b]) {
    mjtNum rotated[3], q[4];
    mju_rotVecQuat(rotated, pos, m->body_quat + 4 * b);
    mju_add3(pos, rotated, m->body_pos + 3 * b);
    mju_mulQuat(q, m->body_quat + 4 * b, quat);
    mju_copy4(quat, q);
  }
  mju_quat2Mat(rot, quat);
}

}  // namespace

std::unique_ptr<HeaveSensor> HeaveSensor::Create(const mjModel* m, int instance) {
  const ParamSet set = ReadConfig(m, instance, kHeaveSensorAttributes, kName);
  const std::string& q = set.Text("quantity");
  const int quantity = q == "x" ? 0 : q == "y" ? 1 : q == "z" ? 2 : q == "roll" ? 3 : 4;
  std::vector<Output> outputs;
  for (int j = 0; j < m->nsensor; ++j) {
    if (m->sensor_type[j] != mjSENS_PLUGIN || m->sensor_plugin[j] != instance) continue;
    if (m->sensor_objtype[j] != mjOBJ_SITE || m->sensor_objid[j] < 0) {
      const char* name = mj_id2name(m, mjOBJ_SENSOR, j);
      FailConfig(std::string(kName) + " sensor \"" + (name ? name : "?") +
                 "\": objtype must be \"site\" with an objname");
    }
    Output o{m->sensor_adr[j], m->sensor_objid[j], quantity, {}, {}};
    ReferenceFrame(m, o.site, o.ref, o.ref_rot);
    outputs.push_back(o);
  }
  return std::unique_ptr<HeaveSensor>(new HeaveSensor(std::move(outputs)));
}

void HeaveSensor::Compute(const mjModel* m, mjData* d, int, int) const {
  for (const Output& o : outputs_) {
    if (o.quantity < 3) {
      d->sensordata[o.sensor_adr] = d->site_xpos[3 * o.site + o.quantity] - o.ref[o.quantity];
      continue;
    }
    // R_rel = R ref^T; roll, pitch from its bottom row (src/core/sea/vessel_motion.h).
    const mjtNum* x = d->site_xmat + 9 * o.site;
    Rotation rel;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        rel.m[i][j] = x[3 * i] * o.ref_rot[3 * j] + x[3 * i + 1] * o.ref_rot[3 * j + 1] +
                      x[3 * i + 2] * o.ref_rot[3 * j + 2];
      }
    }
    double roll, pitch;
    RollPitch(rel, &roll, &pitch);
    d->sensordata[o.sensor_adr] = o.quantity == 3 ? roll : pitch;
  }
}

void HeaveSensor::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<HeaveSensor>(kName, mjPLUGIN_SENSOR, mjSTAGE_POS);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
