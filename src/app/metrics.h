// Run metrics (design note section 6), accumulated at every model step for t >= settle.
#ifndef AHC_APP_METRICS_H_
#define AHC_APP_METRICS_H_

#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

namespace ahc::app {

class Metrics {
 public:
  // Resolves the named sensors and the payload weight from m. Missing sensors give null metrics.
  Metrics(const mjModel* m, double settle);

  // sensordata of the state at time t.
  void Add(double t, const mjtNum* sensordata);
  // All metric keys; time keys are filled by the caller.
  nlohmann::json Finish() const;

 private:
  struct Channel {
    int adr = -1;
    std::vector<double> values;
  };
  void Sample(Channel& c, const mjtNum* sensordata);
  void ReadBounds(const mjModel* m);  // from the ahc.controller block, if any

  double settle_;
  Channel crane_, payload_, piston_pos_, piston_vel_, tension_;
  double stroke_min_ = 0, stroke_max_ = 0;
  bool has_stroke_ = false;
  double static_tension_ = -1;
  double position_bound_ = -1, velocity_bound_ = -1;
  int endstop_hits_ = 0, slack_events_ = 0;
  bool on_stop_ = false, slack_ = false;
};

}  // namespace ahc::app

#endif  // AHC_APP_METRICS_H_
