#include "src/app/roles.h"

#include <cstring>
#include <iterator>
#include <string>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/core/base/params.h"
#include "src/core/control/controller.h"
#include "src/core/control/faults.h"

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
    {Role::kFault, "fault", false, "the detected fault (src/core/control/faults.h)"},
    {Role::kCraneTipX, "crane_tip_x", false, "crane-tip displacement along world x [m]"},
    {Role::kCraneTipY, "crane_tip_y", false, "crane-tip displacement along world y [m]"},
    {Role::kPayloadX, "payload_x", false, "payload displacement along world x [m]"},
    {Role::kPayloadY, "payload_y", false, "payload displacement along world y [m]"},
    {Role::kPayloadContacts, "payload_contacts", false,
     "contacts of the payload with the vessel [1] (a MuJoCo contact sensor, data found)"},
    {Role::kPayloadContactForce, "payload_contact_force", false,
     "net contact force on the payload from the vessel [N] (a contact sensor, data force, "
     "reduce netforce: three columns, _0 .. _2)"},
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
    for (const auto& q : plugin::kRopeQuantities) names.push_back(q.name);
  } else if (p && std::strcmp(p->name, "ahc.water") == 0) {
    for (const auto& q : plugin::kWaterQuantities) names.push_back(q.name);
  }
  if (static_cast<int>(names.size()) != m->sensor_dim[sensor]) names.clear();
  return names;
}

// An ahc.cylinder_sensor on a cylinder without a controller (open loop): its controller
// quantities are NaN by construction and are not logged.
bool OpenLoopCylinderSensor(const mjModel* m, int sensor) {
  if (m->sensor_type[sensor] != mjSENS_PLUGIN) return false;
  const int inst = m->sensor_plugin[sensor];
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[inst]);
  if (!p || std::strcmp(p->name, "ahc.cylinder_sensor") != 0) return false;
  const std::string actuator =
      plugin::ReadConfig(m, inst, plugin::kCylinderSensorAttributes, p->name).Text("actuator");
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, actuator.c_str());
  if (a < 0 || m->actuator_plugin[a] < 0) return false;
  return plugin::ReadConfig(m, m->actuator_plugin[a], plugin::kCylinderMapping, "ahc.cylinder")
      .Text("controller")
      .empty();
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
    const bool open_loop = OpenLoopCylinderSensor(m, i) && !quantities.empty();
    for (int k = 0; k < dim; ++k) {
      if (open_loop && plugin::FromController(plugin::kCylinderQuantities[k].id)) continue;
      std::string col = dim == 1 ? std::string(name) : std::string(name) + "_" + std::to_string(k);
      if (!quantities.empty()) {
        col = (same[i] > 1 ? std::string(name) + "." : std::string()) + quantities[k];
      }
      cols.push_back({col, i, m->sensor_adr[i] + k});
    }
  }
  return cols;
}

namespace {

// A plugin sensor's declared quantity k (unit "" where the plugin declares none).
ColumnInfo PluginQuantity(const mjModel* m, int sensor, int k) {
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[m->sensor_plugin[sensor]]);
  const std::string name = p ? p->name : "";
  auto in = [&](const auto& table) -> ColumnInfo {
    if (k >= static_cast<int>(std::size(table))) return {};
    return {table[k].unit, table[k].meaning};
  };
  if (name == "ahc.cylinder_sensor") return in(plugin::kCylinderQuantities);
  if (name == "ahc.rope") return in(plugin::kRopeQuantities);
  if (name == "ahc.water") return in(plugin::kWaterQuantities);
  if (name == "ahc.heave") return {"m", "vertical displacement of the site from its reference"};
  if (name == "ahc.vessel") return {"m", "the sea state's crane-tip heave reference z(t)"};
  return {"", "plugin " + name + " sensor value " + std::to_string(k)};
}

// MuJoCo's own sensors, by type (a joint's unit by its kind).
ColumnInfo MujocoSensor(const mjModel* m, int s, int k) {
  const int type = m->sensor_type[s];
  const bool angular = (type == mjSENS_JOINTPOS || type == mjSENS_JOINTVEL) &&
                       m->sensor_objtype[s] == mjOBJ_JOINT &&
                       m->jnt_type[m->sensor_objid[s]] == mjJNT_HINGE;
  const std::string axis = ", component " + std::to_string(k);
  switch (type) {
    case mjSENS_JOINTPOS: return {angular ? "rad" : "m", "joint position"};
    case mjSENS_JOINTVEL: return {angular ? "rad/s" : "m/s", "joint velocity"};
    case mjSENS_FRAMEPOS: return {"m", "frame position (world)" + axis};
    case mjSENS_FRAMELINVEL: return {"m/s", "frame linear velocity" + axis};
    case mjSENS_FRAMELINACC: return {"m/s^2", "frame linear acceleration" + axis};
    case mjSENS_ACCELEROMETER: return {"m/s^2", "accelerometer" + axis};
    case mjSENS_FORCE: return {"N", "force" + axis};
    case mjSENS_TENDONPOS: return {"m", "tendon length"};
    case mjSENS_TENDONVEL: return {"m/s", "tendon velocity"};
    case mjSENS_ACTUATORFRC: return {"N", "actuator force"};
    case mjSENS_CONTACT: {
      // Its values, field by field of its data bits (found: 1 value, force: 3), per contact.
      const int bits = m->sensor_intprm[mjNSENS * s];
      int first = 0;
      if (bits & (1 << mjCONDATA_FOUND)) {
        if (k == first) return {"1", "contacts found"};
        ++first;
      }
      if ((bits & (1 << mjCONDATA_FORCE)) && k - first >= 0 && k - first < 3) {
        return {"N", "contact force" + std::string(", component ") + std::to_string(k - first)};
      }
      return {"", "contact sensor value " + std::to_string(k)};
    }
    default: return {"", "MuJoCo sensor type " + std::to_string(type)};
  }
}

}  // namespace

ColumnInfo DescribeColumn(const mjModel* m, const Column& c) {
  if (c.sensor < 0) return {};
  const int k = c.adr - m->sensor_adr[c.sensor];
  ColumnInfo info = m->sensor_type[c.sensor] == mjSENS_PLUGIN ? PluginQuantity(m, c.sensor, k)
                                                              : MujocoSensor(m, c.sensor, k);
  // A role's meaning where the column plays one.
  for (const RoleSpec& r : kRoles) {
    if (c.name == r.name) info.meaning = r.meaning;
  }
  return info;
}

Column FindColumn(const mjModel* m, std::string_view name) {
  const std::vector<Column> cols = Columns(m);
  for (const Column& c : cols) {
    if (c.name == name) return c;
  }
  // A vector sensor by its own name: its first column (name_0).
  for (const Column& c : cols) {
    if (c.name == std::string(name) + "_0") return c;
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

int FirstInstance(const mjModel* m, const char* plugin) {
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (p && std::string(p->name) == plugin) return i;
  }
  return -1;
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
  // The heave the metrics score against is the one an ahc.vessel prescribes; without one a
  // vessel on a slide joint falls freely and the run would score that.
  bool vessel = false;
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    vessel = vessel || (p && std::strcmp(p->name, "ahc.vessel") == 0);
  }
  if (!vessel) {
    FailConfig(std::string("model \"") + model_name + "\": has no ahc.vessel, so nothing " +
               "prescribes the vessel's heave (a vessel on a free joint would fall) and there is " +
               "no sea to compensate; add an ahc.vessel instance on the vessel's joint");
  }
  // The payload's heave from a point that cannot move scores a perfect compensation.
  if (const int s = RoleSensor(m, Role::kPayload); s >= 0) {
    const int type = m->sensor_objtype[s], id = m->sensor_objid[s];
    const int body = type == mjOBJ_SITE ? m->site_bodyid[id]
                     : type == mjOBJ_BODY || type == mjOBJ_XBODY ? id : -1;
    if (body >= 0 && m->body_weldid[body] == 0) {
      FailConfig(std::string("model \"") + model_name + "\": the payload_z sensor \"" +
                 (mj_id2name(m, mjOBJ_SENSOR, s) ?: "?") + "\" reads a point fixed to the world "
                 "(body \"" + (mj_id2name(m, mjOBJ_BODY, body) ?: "world") + "\"): it would "
                 "score a still payload; put it on the payload body");
    }
  }
  if (missing.empty()) return;
  FailConfig(std::string("model \"") + model_name + "\": no sensor for the role(s) " + missing +
             " that the metrics need; name a sensor so, or declare <custom><text name=\"" +
             kPrefix + "ROLE\" data=\"SENSOR\"/></custom>");
}

nlohmann::json ColumnsJson(const mjModel* m, const std::vector<Column>& cols) {
  // Each column's unit and meaning, the role it plays (found as the metrics find it: by name or
  // by an ahc.role text), and for a coded column the names of its codes, so that the report
  // reads them here rather than keeping copies.
  std::vector<int> role_adr;  // each role's column, found once
  for (const RoleSpec& r : Roles()) role_adr.push_back(RoleAddress(m, r.role));
  nlohmann::json units = nlohmann::json::array();
  units.push_back({{"name", "time"}, {"unit", "s"}, {"meaning", "simulated time"}});
  for (const Column& c : cols) {
    const ColumnInfo info = DescribeColumn(m, c);
    nlohmann::json entry = {{"name", c.name}, {"unit", info.unit}, {"meaning", info.meaning},
                            {"adr", c.adr}};
    for (size_t i = 0; i < Roles().size(); ++i) {
      const RoleSpec& r = Roles()[i];
      if (c.sensor < 0 || role_adr[i] != c.adr) continue;
      entry["role"] = r.name;
      nlohmann::json levels = nlohmann::json::object();
      if (r.role == Role::kCtrlMode) {
        for (int k = kVelocityLower; k <= kLocking; ++k) {
          levels[std::to_string(k)] = ControllerModeName(k);
        }
      } else if (r.role == Role::kFault) {
        for (int k = kNoFault; k <= kValveGainOff; ++k) levels[std::to_string(k)] = FaultName(k);
      }
      if (!levels.empty()) entry["levels"] = levels;
    }
    units.push_back(entry);
  }
  return units;
}

}  // namespace ahc::app
