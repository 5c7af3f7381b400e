#include "plugin/config.h"

#include <stdexcept>

#include "plugin/attributes.h"

#include <string>
#include <vector>

namespace ahc::plugin {

ParamSet ReadConfig(const mjModel* m, int instance, std::span<const ParamSpec> specs,
                    const std::string& plugin_name) {
  ParamSet set(specs, plugin_name + " attribute ");
  for (const ParamSpec& spec : specs) {
    const std::string name(spec.name);
    const char* value = mj_getPluginConfig(m, instance, name.c_str());
    if (value != nullptr && value[0] != '\0') set.Set(spec.name, value);
  }
  return set;
}

void RefuseTimestepChange(const mjModel* m, int instance, double load_timestep) {
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[instance]);
  const char* name = mj_id2name(m, mjOBJ_PLUGIN, instance);
  mju_error("%s instance \"%s\": the model timestep is now %g s, but the plugins were built for "
            "the %g s it had at load (the hydraulics' integration, the control period in steps "
            "and the stability limits depend on it); a new timestep needs the model compiled "
            "again (Python: a new MjModel, e.g. ahc_mujoco.load_model, or spec.compile())",
            p ? p->name : "ahc plugin", name ? name : "", m->opt.timestep, load_timestep);
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) FailConfig(what + " = \"" + name + "\": no such object in the model");
  return id;
}

std::vector<const char*> AttributeNames(std::span<const ParamSpec> specs) {
  std::vector<const char*> names;
  for (const ParamSpec& s : specs) names.push_back(s.name.data());
  return names;
}

bool EmptyMeansDefault(std::string_view plugin, std::string_view key) {
  for (const PluginAttributes& pa : AllPluginAttributes()) {
    if (pa.plugin != plugin) continue;
    for (const auto& table : pa.tables) {
      for (const ParamSpec& spec : table) {
        if (spec.name == key) {
          return spec.kind == ParamKind::kText && spec.default_text.empty() && !spec.required;
        }
      }
    }
  }
  return false;
}

std::vector<const char*> PluginAttributeNames(std::string_view plugin) {
  for (const PluginAttributes& pa : AllPluginAttributes()) {
    if (pa.plugin != plugin) continue;
    std::vector<const char*> names;
    for (const auto& table : pa.tables) {
      for (const char* n : AttributeNames(table)) names.push_back(n);
    }
    return names;
  }
  throw std::logic_error("no attribute tables declared for " + std::string(plugin));
}

}  // namespace ahc::plugin
