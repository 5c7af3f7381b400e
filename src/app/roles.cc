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
    {Role::kPayloadTension, "payload_tension", false, "rope tension at the payload [N] (ahc.rope)"},
    {Role::kPaidOut, "paid_out", false, "paid-out rope length [m] (ahc.rope)"},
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

// The names of a plugin sensor's values where its plugin declares them (empty otherwise).
std::vector<std::string> QuantityNames(const mjModel* m, int sensor) {
  std::vector<std::string> names;
  if (m->sensor_type[sensor] != mjSENS_PLUGIN) return names;
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[m->sensor_plugin[sensor]]);
  if (p && std::strcmp(p->name, "ahc.cylinder_sensor") == 0) {
    for (const plugin::QuantitySpec& q : plugin::kCylinderQuantities) names.push_back(q.name);
  } else if (p && std::strcmp(p->name, "ahc.rope") == 0) {
    for (const char* q : plugin::kRopeQuantities) names.push_back(q);
  } else if (p && std::strcmp(p->name, "ahc.water") == 0) {
    for (const char* q : plugin::kWaterQuantities) names.push_back(q);
  }
  if (static_cast<int>(names.size()) != m->sensor_dim[sensor]) names.clear();
  return names;
}

}  // namespace

std::vector<Column> Columns(const mjModel* m) {
  // Sensors with named values: prefixed with the sensor's name where another of the same
  // plugin would give the same names.
  std::vector<int> same(m->nsensor, 0);
  for (int i = 0; i < m->nsensor; ++i) {
    for (int j = 0; j < m->nsensor; ++j) {
      if (!QuantityNames(m, i).empty() && m->sensor_type[j] == mjSENS_PLUGIN &&
          m->sensor_type[i] == mjSENS_PLUGIN &&
          m->plugin[m->sensor_plugin[i]] == m->plugin[m->sensor_plugin[j]]) {
        ++same[i];
      }
    }
  }
  std::vector<Column> cols;
  for (int i = 0; i < m->nsensor; ++i) {
    const char* name = mj_id2name(m, mjOBJ_SENSOR, i);
    if (!name || !*name) continue;
    const int dim = m->sensor_dim[i];
    const std::vector<std::string> quantities = QuantityNames(m, i);
    for (int k = 0; k < dim; ++k) {
      std::string col = dim == 1 ? std::string(name) : std::string(name) + "_" + std::to_string(k);
      if (!quantities.empty()) {
        col = (same[i] > 1 ? std::string(name) + "." : std::string()) + quantities[k];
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
