// SMOPA's identification allocates nothing once the predictor is built, nor does a step of the
// scene through the MRU (issue: speed): every malloc of this process, MuJoCo's included, is
// counted, and Sample() calls or mj_step()s that span identifications (peaks and PEM) must add
// none. Its own executable, because it replaces malloc; not built under ASan,
// which owns malloc there.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "src/app/model.h"
#include "src/core/base/params.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sensing/predictor.h"

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
}

namespace {
std::atomic<long> allocations{0};  // test instrument: allocations since start
}  // namespace

extern "C" {
void* malloc(size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}

namespace ahc {
namespace {

std::vector<double> JonswapHeave(double seconds, double rate) {
  ParamSet set(SeaStateParams::Specs(), "sea.");
  set.Set("kind", "irregular");
  set.Set("hs", "2");
  set.Set("tp", "8");
  set.Set("swell_hs", "1");
  set.Set("swell_tp", "14");
  const SeaState sea(SeaStateParams::From(set));
  std::vector<double> z(static_cast<size_t>(seconds * rate));
  for (size_t i = 0; i < z.size(); ++i) z[i] = sea.Heave(i / rate).z;
  return z;
}

TEST(Allocation, CountingSeesAVectorGrow) {  // the instrument itself works
  const long before = allocations.load();
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(i);  // capacity doubles: about 11 allocations
  const long seen = allocations.load() - before;
  EXPECT_EQ(v[999], 999.0);
  EXPECT_GE(seen, 5);
}

TEST(Allocation, SmopaSamplesAndIdentifiesWithoutAllocating) {
  const std::vector<double> z = JonswapHeave(400, 20);
  for (const char* method : {"peaks", "pem"}) {
    ParamSet set(PredictorParams::Specs(), "");
    set.Set("predictor_identification", method);
    PredictorParams p = PredictorParams::From(set);
    p.horizon = 0.5;
    p.sample_rate = 20;
    SmopaPredictor smopa(p);
    const long before = allocations.load();
    double sink = 0;
    bool locked = false;
    for (size_t i = 0; i < z.size(); ++i) {
      const Prediction w = smopa.Sample(z[i] + 0.002 * GaussianNoise(3, i));
      sink += w.w;
      locked = locked || w.locked;
    }
    const long added = allocations.load() - before;
    // 400 s with a 10 s update interval: dozens of identifications, all in the predictor's own
    // storage.
    std::printf("%s: %ld allocations in %zu samples (%zu mode(s) identified)\n", method, added,
                z.size(), smopa.frequencies().size());
    EXPECT_TRUE(locked) << method;
    EXPECT_TRUE(std::isfinite(sink)) << method;
    EXPECT_EQ(added, 0) << method;
    // Reset() keeps the storage: a second run allocates nothing either.
    smopa.Reset();
    const long again = allocations.load();
    for (size_t i = 0; i < 4000; ++i) sink += smopa.Sample(z[i]).w;
    EXPECT_EQ(allocations.load() - again, 0) << method << " after Reset()";
  }
}

// The plugin path: the controller measures through the MRU (noise on) and predicts with SMOPA on
// the JONSWAP sea; past the 180 s window, 200 s of steps (20 identifications) allocate nothing.
TEST(Allocation, MruSceneStepsWithoutAllocating) {
  const std::string scene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
  app::ModelPtr model = app::LoadModel(
      scene, {{"ahc.vessel", {{"kind", "irregular"}}},
              {"ahc.controller", {{"heave_source", "mru"}, {"mru_delay", "0.5"},
                                  {"mru_noise", "0.002"}}}});
  const mjModel* m = model.get();
  app::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  while (d->time < 200) mj_step(m, d);
  const long before = allocations.load();
  while (d->time < 400) mj_step(m, d);
  const long added = allocations.load() - before;
  std::printf("MRU + SMOPA scene: %ld allocations in 200 s of steps\n", added);
  EXPECT_TRUE(std::isfinite(d->qpos[0]));
  EXPECT_EQ(added, 0);
}

}  // namespace
}  // namespace ahc
