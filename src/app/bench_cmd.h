// `ahc bench`: the figures of a run's cost, measured in one process and interleaved (so drift
// in the machine's speed hits every figure alike). A benchmark that prints; never a pass/fail.
#ifndef AHC_APP_BENCH_CMD_H_
#define AHC_APP_BENCH_CMD_H_

#include <string>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "src/app/model.h"

namespace ahc::app {

struct BenchOptions {
  int rounds = 10;           // interleaved rounds of each step figure
  int steps = 5000;          // steps per round and kind
  int frames = 12;           // frames per round and quality
  bool demo = true;          // also run the demo scenario end to end (about 40 s)
  std::string demo_scenario;  // default: DataDir()/models/scenarios/default.yaml
  bool progress = true;      // a line on stderr per stage
};

// The shipped scene with every plugin replaced by MuJoCo's own elements: the vessel on a position
// servo, the cylinder as a motor, the rope as the tendon's own spring, MuJoCo sensors for the
// plugin ones. The same bodies, joints, tendon and solver: the baseline of the plugin overhead.
ModelPtr LoadBareScene(const std::string& scene);

// Keys: bare_step_us, scene_step_us, jonswap_step_us, mru_step_us (the MRU + SMOPA on the
// irregular sea), overhead_ratio (scene / bare), jonswap_ratio and mru_ratio (each / scene),
// render_fps_fast, render_fps_high (one canvas, 640x360, drawing and read-back), and
// demo_realtime_factor (simulated / wall time of the demo scenario with frames and video),
// demo_wall_s, plus the machine.
nlohmann::json RunBench(const BenchOptions& options);

// The human-readable table of RunBench's figures.
std::string FormatBench(const nlohmann::json& j);

}  // namespace ahc::app

#endif  // AHC_APP_BENCH_CMD_H_
