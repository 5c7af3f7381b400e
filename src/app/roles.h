// The signals the app logs, scores and draws, found in the model by role, not by a hard-wired
// sensor name: the sensor named for the role, or the one a custom text names,
//   <custom><text name="ahc.role.payload_z" data="hook_heave"/></custom>
// so that a scene with other names (a full-scale vessel, a renamed copy) works unchanged.
#ifndef AHC_APP_ROLES_H_
#define AHC_APP_ROLES_H_

#include <span>

#include <mujoco/mujoco.h>

namespace ahc::app {

enum class Role {
  kCraneTip, kPayload, kPistonPos, kPistonVel, kTension,  // scored: required by ahc run
  kValveCmd, kCapPressure, kCtrlMode, kHeaveMeasured, kHeavePred,  // drawn where present
};

struct RoleSpec {
  Role role;
  const char* name;  // the default sensor name, and the custom text's suffix
  bool scored;       // the metrics need it: a scene without it is refused by ahc run
  const char* meaning;
};
std::span<const RoleSpec> Roles();

// The sensor id that plays the role, or -1 where the model has none. A custom text that names
// a sensor the model lacks is refused (ConfigError naming the text and the sensor).
int RoleSensor(const mjModel* m, Role role);
// Its first sensordata address, or -1.
int RoleAddress(const mjModel* m, Role role);
// Refuses a model that lacks a scored role, naming every missing one and how to declare it.
void RequireScoredRoles(const mjModel* m, const char* model_name);

}  // namespace ahc::app

#endif  // AHC_APP_ROLES_H_
