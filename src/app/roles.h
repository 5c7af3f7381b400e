// The signals the app logs, scores and draws, found in the model by role, not by a hard-wired
// sensor name: the column (below) named for the role, or the one a custom text names,
//   <custom><text name="ahc.role.payload_z" data="hook_heave"/></custom>
// so that a scene with other names (a full-scale vessel, a renamed copy) works unchanged.
// Columns: one per value of every named sensor, named for the sensor (name_k for a vector
// sensor), except an ahc.cylinder_sensor's, named for its quantities (plugin/attributes.h),
// prefixed "SENSOR." where the model has more than one.
#ifndef AHC_APP_ROLES_H_
#define AHC_APP_ROLES_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

namespace ahc::app {

enum class Role {
  kCraneTip, kPayload, kPistonPos, kPistonVel, kTension,  // scored: required by ahc run
  kValveCmd, kCapPressure, kCtrlMode, kHeaveMeasured, kHeavePred,  // drawn where present
  kPayloadTension, kPaidOut, kFault,
  kCraneTipX, kCraneTipY, kPayloadX, kPayloadY,  // the payload's swing, where present
  kPayloadContacts, kPayloadContactForce,  // the payload's contacts with the vessel, where present
};

struct RoleSpec {
  Role role;
  const char* name;  // the default sensor name, and the custom text's suffix
  bool scored;       // the metrics need it: a scene without it is refused by ahc run
  const char* meaning;
};
std::span<const RoleSpec> Roles();

struct Column {
  std::string name;
  int sensor = -1;  // sensor id
  int adr = -1;     // sensordata address
};
std::vector<Column> Columns(const mjModel* m);
// A column's unit (SI, "" where unknown) and meaning: a plugin's declared quantity, else by the
// MuJoCo sensor type (a slide joint in m, a hinge in rad), with the role's meaning where it plays
// one. Written to DIR/columns.json by ahc run.
struct ColumnInfo {
  std::string unit, meaning;
};
ColumnInfo DescribeColumn(const mjModel* m, const Column& c);
// The column of that name, or one with sensor -1.
Column FindColumn(const mjModel* m, std::string_view name);

// The column that plays the role (sensor -1 where the model has none). A custom text that names
// a column the model lacks is refused (ConfigError naming the text and the column).
Column RoleColumn(const mjModel* m, Role role);
int RoleSensor(const mjModel* m, Role role);   // its sensor id, or -1
int RoleAddress(const mjModel* m, Role role);  // its sensordata address, or -1
// The first instance of the named plugin in the model, or -1.
int FirstInstance(const mjModel* m, const char* plugin);
// The columns' description (DIR/columns.json of a run, `ahc params MODEL --columns`): each
// column's name, unit, meaning, sensordata address (adr) and the role it plays, with the names
// of a coded column's codes (levels): what Python reads instead of keeping copies.
nlohmann::json ColumnsJson(const mjModel* m, const std::vector<Column>& cols);
// Refuses a model that lacks a scored role, naming every missing one and how to declare it.
void RequireScoredRoles(const mjModel* m, const char* model_name);

}  // namespace ahc::app

#endif  // AHC_APP_ROLES_H_
