// The mjpPlugin callbacks every ahc plugin shares: init builds the instance object from config
// (T::Create, which throws ConfigError on bad config -> init fails with the message), destroy
// frees it, compute forwards to T::Compute. Instances hold config only, no state.
#ifndef AHC_PLUGIN_LIFECYCLE_H_
#define AHC_PLUGIN_LIFECYCLE_H_

#include <cstdint>

#include <mujoco/mujoco.h>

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

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_LIFECYCLE_H_
