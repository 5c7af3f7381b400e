// Shared helpers of the tests that step MuJoCo.
#ifndef AHC_TESTS_MUJOCO_TEST_UTIL_H_
#define AHC_TESTS_MUJOCO_TEST_UTIL_H_

#include <vector>

#include <mujoco/mujoco.h>

namespace ahc::testing {

// Steps d `steps` times and returns qpos and sensordata after each step (and plugin_state when
// asked), for bit-for-bit comparisons of runs.
inline std::vector<double> Trajectory(const mjModel* m, mjData* d, int steps,
                                      bool plugin_state = false) {
  std::vector<double> out;
  for (int i = 0; i < steps; ++i) {
    mj_step(m, d);
    out.insert(out.end(), d->qpos, d->qpos + m->nq);
    out.insert(out.end(), d->sensordata, d->sensordata + m->nsensordata);
    if (plugin_state) out.insert(out.end(), d->plugin_state, d->plugin_state + m->npluginstate);
  }
  return out;
}

}  // namespace ahc::testing

#endif  // AHC_TESTS_MUJOCO_TEST_UTIL_H_
