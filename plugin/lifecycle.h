// The mjpPlugin callbacks every ahc plugin shares: init builds the instance object from config
// (T::Create, which throws ConfigError on bad config -> init fails with the message), destroy
// frees it, compute forwards to T::Compute. Instances hold config only, no state.
#ifndef AHC_PLUGIN_LIFECYCLE_H_
#define AHC_PLUGIN_LIFECYCLE_H_

#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

#include "plugin/config.h"
#include "src/core/params.h"

namespace ahc::plugin {

bool InReferenceScratch();  // plugin/cable/cable.h: inside the load-time scratch mjData

template <typename T>
const T& InstanceOf(const mjData* d, int instance) {
  return *reinterpret_cast<const T*>(d->plugin_data[instance]);
}

template <typename T>
void BindLifecycle(mjpPlugin* plugin) {
  plugin->nstate = +[](const mjModel*, int) { return 0; };
  plugin->init = +[](const mjModel* m, mjData* d, int instance) {
    try {
      d->plugin_data[instance] = reinterpret_cast<uintptr_t>(T::Create(m, instance).release());
      return 0;
    } catch (const ConfigError& e) {
      // In the reference-pose scratch (cable.h) the instance is left out instead: failing there
      // would unwind the scratch by longjmp (MuJoCo's errors); the real init refuses it next.
      d->plugin_data[instance] = 0;
      if (InReferenceScratch()) return 0;
      mju_warning("%s", e.what());
      return -1;
    }
  };
  plugin->destroy = +[](mjData* d, int instance) {
    delete reinterpret_cast<T*>(d->plugin_data[instance]);
    d->plugin_data[instance] = 0;
  };
  plugin->reset = +[](const mjModel*, mjtNum*, void*, int) {};  // (data is null if left out)
  plugin->compute = +[](const mjModel* m, mjData* d, int instance, int capability) {
    InstanceOf<T>(d, instance).Compute(m, d, instance, capability);
  };
}

// A plugin description with the shared lifecycle bound: its name, capabilities, the sensor stage
// (where it has one; -1 leaves MuJoCo's default) and its attribute names from the declarations.
template <typename T>
mjpPlugin NewPlugin(const char* name, int capabilities, int needstage = -1) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = name;
  plugin.capabilityflags = capabilities;
  if (needstage >= 0) plugin.needstage = static_cast<mjtStage>(needstage);
  static const std::vector<const char*> attributes = PluginAttributeNames(name);  // one per T
  plugin.nattribute = static_cast<int>(attributes.size());
  plugin.attributes = attributes.empty() ? nullptr : attributes.data();
  BindLifecycle<T>(&plugin);
  return plugin;
}

// reset -> T::Reset(state) and advance -> T::Advance(m, d, instance), skipping an instance left
// out (null data: the reference-pose scratch).
template <typename T>
void BindReset(mjpPlugin* plugin) {
  plugin->reset = +[](const mjModel*, mjtNum* state, void* data, int) {
    if (data) reinterpret_cast<const T*>(data)->Reset(state);
  };
}
template <typename T>
void BindAdvance(mjpPlugin* plugin) {
  plugin->advance = +[](const mjModel* m, mjData* d, int instance) {
    if (d->plugin_data[instance]) InstanceOf<T>(d, instance).Advance(m, d, instance);
  };
}

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_LIFECYCLE_H_
