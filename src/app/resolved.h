// DIR/scenario.resolved.yaml: every scenario key of a run with the value it ran with, defaults
// included. The run-level keys come from the scenario; the keys the scenario passes to plugins
// (sea.*, payload.*, rope.*, winch.*, controller.*, mru.*) from the model as it ran, so what the
// model supplied is written too. Keys are flat and dotted ("render.fps: 5"), which the scenario
// loader reads back: rerunning the file reruns the run.
#ifndef AHC_APP_RESOLVED_H_
#define AHC_APP_RESOLVED_H_

#include <string>

#include <mujoco/mujoco.h>

#include "src/app/scenario.h"

namespace ahc::app {

// `d` holds the model's state at reset after mj_forward (the rope's derived paid-out length);
// `model` is the file the YAML names (the run folder's model.xml, relative to the YAML).
std::string ResolvedScenarioYaml(const Scenario& s, const mjModel* m, const mjData* d,
                                 const std::string& model);

}  // namespace ahc::app

#endif  // AHC_APP_RESOLVED_H_
