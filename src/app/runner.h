// `ahc run`: one headless scenario run -> timeseries.csv, metrics.json, frames/*.png, run.mp4.
#ifndef AHC_APP_RUNNER_H_
#define AHC_APP_RUNNER_H_

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "src/app/model.h"
#include "src/app/scenario.h"

namespace ahc::app {

// The simulation itself failed (MuJoCo reset the state after a NaN, Inf or huge value): the
// message names the time and the quantity. Metrics written up to then would hide it, so none are.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws SimulationError if MuJoCo raised a bad-state warning during the step that ended at t.
void CheckSimulationWarnings(const mjModel* m, const mjData* d, double t);

struct RunOptions {
  bool render = true;     // AND-ed with the scenario's render.enabled
  bool progress = false;  // progress bar on stderr
  bool video = true;      // run.mp4 when ffmpeg is on PATH
  // The command line as typed, for metrics.json (empty: not run from the command line).
  std::string command_line;
  // A run that writes only its data: no frames, no progress, no video.
  static RunOptions DataOnly() { return {false, false, false, ""}; }
  // The same with frames.
  static RunOptions Frames() { return {true, false, false, ""}; }
};

struct RunResult {
  nlohmann::json metrics;
  int frames = 0;
};

// The scenario's sea.* keys as overrides for the ahc.vessel instances.
std::vector<PluginOverride> ScenarioOverrides(const Scenario& s);

// Runs the scenario and writes its outputs into out_dir (created). Throws ConfigError on bad
// input; nothing in out_dir is half-written on a config error found before stepping.
RunResult RunScenario(const Scenario& s, const std::string& out_dir, const RunOptions& options);

}  // namespace ahc::app

#endif  // AHC_APP_RUNNER_H_
