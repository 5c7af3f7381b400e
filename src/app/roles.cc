#include "src/app/roles.h"

#include <cstring>
#include <string>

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

int RoleSensor(const mjModel* m, Role role) {
  const RoleSpec& spec = Spec(role);
  const std::string key = std::string(kPrefix) + spec.name;
  const int text = mj_name2id(m, mjOBJ_TEXT, key.c_str());
  if (text < 0) return mj_name2id(m, mjOBJ_SENSOR, spec.name);
  const char* sensor = m->text_data + m->text_adr[text];
  const int id = mj_name2id(m, mjOBJ_SENSOR, sensor);
  if (id < 0) {
    FailConfig("custom text \"" + key + "\" = \"" + sensor + "\": the model has no sensor of "
               "that name");
  }
  return id;
}

int RoleAddress(const mjModel* m, Role role) {
  const int id = RoleSensor(m, role);
  return id < 0 ? -1 : m->sensor_adr[id];
}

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
