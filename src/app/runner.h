// `ahc run`: one headless scenario run -> timeseries.csv, metrics.json, frames/*.png, run.mp4,
// report.html:
// the case engine (case.h) with the run folder's sinks.
#ifndef AHC_APP_RUNNER_H_
#define AHC_APP_RUNNER_H_

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "src/app/case.h"
#include "src/app/model.h"
#include "src/app/scenario.h"

namespace ahc::app {

struct RunOptions {
  bool render = true;     // AND-ed with the scenario's render.enabled
  bool progress = false;  // progress bar on stderr
  bool video = true;      // run.mp4 when ffmpeg is on PATH
  // The command line as typed, for metrics.json (empty: not run from the command line).
  std::string command_line;
  // report.html (scripts/report.py, with the .venv's matplotlib): figures, metrics, provenance
  // and the video in one page. Off for library runs (campaign cases, the bench).
  bool report = false;
  // A run that writes only its data: no frames, no progress, no video.
  static RunOptions DataOnly() { return {false, false, false, ""}; }
  // The same with frames.
  static RunOptions Frames() { return {true, false, false, ""}; }
};

struct RunResult {
  nlohmann::json metrics;
  int frames = 0;
};

// Runs the scenario and writes its outputs into out_dir (created). Throws ConfigError on bad
// input; nothing in out_dir is half-written on a config error found before stepping.
RunResult RunScenario(const Scenario& s, const std::string& out_dir, const RunOptions& options);

}  // namespace ahc::app

#endif  // AHC_APP_RUNNER_H_
