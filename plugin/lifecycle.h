// The mjpPlugin callbacks every ahc plugin shares: init builds the instance object from config
// (T::Create, which throws ConfigError on bad config -> init fails with the message), destroy
// frees it, compute forwards to T::Compute. Instances hold config only, no state.
#ifndef AHC_PLUGIN_LIFECYCLE_H_
#define AHC_PLUGIN_LIFECYCLE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

#include "plugin/config.h"
#include "src/core/base/params.h"

namespace ahc::plugin {

bool InReferenceScratch();  // plugin/cable/cable.h: inside the load-time scratch mjData

// What init leaves in plugin_data: the instance and the timestep it was built for (the hydraulics'
// integration, the control period in steps and the stability checks all depend on it).
template <typename T>
struct Held {
  std::unique_ptr<T> instance;
  double timestep = 0;
};

template <typename T>
const T& InstanceOf(const mjData* d, int instance) {
  return *reinterpret_cast<const Held<T>*>(d->plugin_data[instance])->instance;
}

// A timestep changed after load (m->opt.timestep set from Python or the viewer) is refused through
// mju_error, by plugin and both values, instead of stepping the plant on the old one silently.
void RefuseTimestepChange(const mjModel* m, int instance, double load_timestep);

template <typename T>
const T& CheckedInstance(const mjModel* m, const mjData* d, int instance) {
  const Held<T>& held = *reinterpret_cast<const Held<T>*>(d->plugin_data[instance]);
  if (m->opt.timestep != held.timestep) RefuseTimestepChange(m, instance, held.timestep);
  return *held.instance;
}

template <typename T>
void BindLifecycle(mjpPlugin* plugin) {
  plugin->nstate = +[](const mjModel*, int) { return 0; };
  plugin->init = +[](const mjModel* m, mjData* d, int instance) {
    try {
      auto held = std::make_unique<Held<T>>();
      held->instance = T::Create(m, instance);
      held->timestep = m->opt.timestep;
      d->plugin_data[instance] = reinterpret_cast<uintptr_t>(held.release());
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
    delete reinterpret_cast<Held<T>*>(d->plugin_data[instance]);
    d->plugin_data[instance] = 0;
  };
  plugin->reset = +[](const mjModel*, mjtNum*, void*, int) {};  // (data is null if left out)
  plugin->compute = +[](const mjModel* m, mjData* d, int instance, int capability) {
    if (!d->plugin_data[instance]) return;  // left out in the reference-pose scratch
    CheckedInstance<T>(m, d, instance).Compute(m, d, instance, capability);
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
    if (data) reinterpret_cast<const Held<T>*>(data)->instance->Reset(state);
  };
}
template <typename T>
void BindAdvance(mjpPlugin* plugin) {
  plugin->advance = +[](const mjModel* m, mjData* d, int instance) {
    if (d->plugin_data[instance]) CheckedInstance<T>(m, d, instance).Advance(m, d, instance);
  };
}

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_LIFECYCLE_H_
