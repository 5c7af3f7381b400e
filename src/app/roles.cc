#include "src/app/roles.h"

#include <cstring>
#include <string>

#include "plugin/attributes.h"
#include "src/core/params.h"

namespace ahc::app {
namespace {

constexpr char kPrefix[] = "ahc.role.";

constexpr RoleSpec kRoles[] = {
    {Role::kCraneTip, "crane_tip_z", true, "crane-tip heave [m] (the disturbance)"},
    {Role::kPayload, "payload_z", true, "payload heave [m] (the residual)"},
    {Role::kPistonPos, "piston_pos", true, "rod stroke [m] (a jointpos on the rod's slide joint)"},
    {Role::kPistonVel, "piston_vel", true, "rod velocity [m/s]"},
    {Role::kTension, "cable_tension", true, "rope tension [N] (an ahc.cable sensor)"},
    {Role::kValveCmd, "valve_cmd", false, "valve command [-1, 1]"},
    {Role::kCapPressure, "p_cap", false, "cap-side pressure [Pa]"},
    {Role::kCtrlMode, "ctrl_mode", false, "controller mode"},
    {Role::kHeaveMeasured, "heave_measured", false, "MRU heave [m]"},
    {Role::kHeavePred, "heave_pred", false, "predicted heave [m]"},
};

const RoleSpec& Spec(Role role) {
  for (const RoleSpec& s : kRoles) {
    if (s.role == role) return s;
  }
  return kRoles[0];  // unreachable: every Role has a row
}

}  // namespace

std::span<const RoleSpec> Roles() { return kRoles; }

namespace {

bool IsCylinderSensor(const mjModel* m, int sensor) {
  if (m->sensor_type[sensor] != mjSENS_PLUGIN) return false;
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[m->sensor_plugin[sensor]]);
  return p && std::strcmp(p->name, "ahc.cylinder_sensor") == 0 &&
         m->sensor_dim[sensor] == plugin::kCylinderQuantityCount;
}

}  // namespace

std::vector<Column> Columns(const mjModel* m) {
  int cylinder_sensors = 0;
  for (int i = 0; i < m->nsensor; ++i) cylinder_sensors += IsCylinderSensor(m, i);
  std::vector<Column> cols;
  for (int i = 0; i < m->nsensor; ++i) {
    const char* name = mj_id2name(m, mjOBJ_SENSOR, i);
    if (!name || !*name) continue;
    const int dim = m->sensor_dim[i];
    for (int k = 0; k < dim; ++k) {
      std::string col = dim == 1 ? std::string(name) : std::string(name) + "_" + std::to_string(k);
      if (IsCylinderSensor(m, i)) {
        col = std::string(cylinder_sensors > 1 ? std::string(name) + "." : "") +
              plugin::kCylinderQuantities[k].name;
      }
      cols.push_back({col, i, m->sensor_adr[i] + k});
    }
  }
  return cols;
}

Column FindColumn(const mjModel* m, std::string_view name) {
  for (Column& c : Columns(m)) {
    if (c.name == name) return c;
  }
  return {};
}

Column RoleColumn(const mjModel* m, Role role) {
  const RoleSpec& spec = Spec(role);
  const std::string key = std::string(kPrefix) + spec.name;
  const int text = mj_name2id(m, mjOBJ_TEXT, key.c_str());
  if (text < 0) return FindColumn(m, spec.name);
  const char* column = m->text_data + m->text_adr[text];
  const Column c = FindColumn(m, column);
  if (c.sensor < 0) {
    FailConfig("custom text \"" + key + "\" = \"" + column + "\": the model has no sensor (or "
               "cylinder quantity) of that name");
  }
  return c;
}

int RoleSensor(const mjModel* m, Role role) { return RoleColumn(m, role).sensor; }
int RoleAddress(const mjModel* m, Role role) { return RoleColumn(m, role).adr; }

void RequireScoredRoles(const mjModel* m, const char* model_name) {
  std::string missing;
  for (const RoleSpec& s : kRoles) {
    if (s.scored && RoleSensor(m, s.role) < 0) {
      missing += std::string(missing.empty() ? "" : ", ") + s.name;
    }
  }
  if (missing.empty()) return;
  FailConfig(std::string("model \"") + model_name + "\": no sensor for the role(s) " + missing +
             " that the metrics need; name a sensor so, or declare <custom><text name=\"" +
             kPrefix + "ROLE\" data=\"SENSOR\"/></custom>");
}

}  // namespace ahc::app
