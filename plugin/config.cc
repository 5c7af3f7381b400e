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
