// Strict reading of plugin config attributes into a core ParamSet.
#ifndef AHC_PLUGIN_CONFIG_H_
#define AHC_PLUGIN_CONFIG_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/base/params.h"

namespace ahc::plugin {

// Reads every attribute of `specs` that the model gives; absent ones keep their defaults.
// Throws ConfigError naming "<plugin> attribute '<name>'", the value and the allowed range.
ParamSet ReadConfig(const mjModel* m, int instance, std::span<const ParamSpec> specs,
                    const std::string& plugin_name);

// Id of the named object, or ConfigError naming the attribute.
int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& what);

// Whether an empty value of `plugin`'s attribute `key` is its declared default (a text whose
// default is "", such as the cylinder's `controller`: open loop). Any other empty value is refused
// by the loaders (ahc, ahc_mujoco), since MuJoCo compiles it as the default, silently.
bool EmptyMeansDefault(std::string_view plugin, std::string_view key);

// The attribute names of specs, for mjpPlugin::attributes (pointers into the static tables).
std::vector<const char*> AttributeNames(std::span<const ParamSpec> specs);
// All attribute names of a registered plugin, from its tables in plugin/attributes.h.
std::vector<const char*> PluginAttributeNames(std::string_view plugin);

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_CONFIG_H_
