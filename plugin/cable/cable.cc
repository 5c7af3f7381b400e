#include "plugin/cable/cable.h"

#include <cstdint>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.cable";

}  // namespace

std::unique_ptr<Cable> Cable::Create(const mjModel* m, int instance) {
  const ParamSet rope_set = ReadConfig(m, instance, RopeParams::Specs(), kName);
  const ParamSet map_set = ReadConfig(m, instance, kCableMapping, kName);
  const RopeParams rope = RopeParams::From(rope_set);
  const std::string attr = std::string(kName) + " attribute 'tendon'";
  const int tendon = RequireId(m, mjOBJ_TENDON, map_set.Text("tendon"), attr);
  if (m->tendon_stiffness[tendon] != 0 || m->tendon_damping[tendon] != 0) {
    FailConfig(attr + " = \"" + map_set.Text("tendon") +
               "\": the tendon has stiffness or damping of its own; set both to 0, the rope "
               "force comes from this plugin");
  }
  return std::unique_ptr<Cable>(new Cable(rope, tendon));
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
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = kName;
  plugin.capabilityflags |= mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR;
  plugin.needstage = mjSTAGE_VEL;
  static const std::vector<const char*> attributes = PluginAttributeNames(kName);
  plugin.nattribute = attributes.size();
  plugin.attributes = attributes.data();
  BindLifecycle<Cable>(&plugin);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
