// Shared helpers of the tests that step MuJoCo.
#ifndef AHC_TESTS_MUJOCO_TEST_UTIL_H_
#define AHC_TESTS_MUJOCO_TEST_UTIL_H_

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "src/app/model.h"
#include "src/app/roles.h"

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

// Runs `steps` steps from a fresh mjData, again after mj_resetData, and in two threads at once on
// fresh mjData of the same model; *identical says whether all four trajectories (qpos,
// sensordata, plugin_state) are bit-identical. Returns the first and leaves the data's state in
// *last_sensor (its sensordata at the end) if given.
inline std::vector<double> ResetAndParallel(const mjModel* m, int steps, bool* identical,
                                            std::vector<double>* last_sensor = nullptr) {
  mjData* d = mj_makeData(m);
  const std::vector<double> first = Trajectory(m, d, steps, true);
  if (last_sensor) last_sensor->assign(d->sensordata, d->sensordata + m->nsensordata);
  mj_resetData(m, d);
  const std::vector<double> again = Trajectory(m, d, steps, true);
  mj_deleteData(d);
  std::vector<double> parallel[2];
  std::thread threads[2];
  for (int i = 0; i < 2; ++i) {
    threads[i] = std::thread([&, i] {
      mjData* di = mj_makeData(m);
      parallel[i] = Trajectory(m, di, steps, true);
      mj_deleteData(di);
    });
  }
  for (std::thread& t : threads) t.join();
  // Bit for bit (a NaN, such as an MRU dropout's sample, equals itself here).
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  *identical = same(first, again) && same(parallel[0], first) && same(parallel[1], first);
  return first;
}

// The sensordata address of a logged column (a sensor's name, or a cylinder quantity's).
inline int SignalAdr(const mjModel* m, const char* name) {
  const int adr = app::FindColumn(m, name).adr;
  EXPECT_GE(adr, 0) << name;
  return adr < 0 ? 0 : adr;
}

// Compiles MJCF text and makes its data; returns MuJoCo's error ("" if it loads).
inline std::string XmlLoadError(const std::string& xml) {
  app::LoadPlugins();
  char error[2048] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (!spec) return error;
  mjModel* m = mj_compile(spec, nullptr);
  std::string msg = m ? "" : mjs_getError(spec);
  if (m) {
    mjData* d = mj_makeData(m);
    if (!d) msg = "mj_makeData failed";
    mj_deleteData(d);
  }
  mj_deleteModel(m);
  mj_deleteSpec(spec);
  return msg;
}

}  // namespace ahc::testing

#endif  // AHC_TESTS_MUJOCO_TEST_UTIL_H_
