// ahc.winch: the storage winch that pays out or hauls in the ahc.rope it names
// (src/core/rope/winch.h).
//
// Contract
//   <extension><plugin plugin="ahc.winch"><instance name=...>: the winch table of
//     plugin/README.md (speed, start, stop_length, acceleration) and `rope`, the ahc.rope
//     instance it feeds. Declared before that rope (MuJoCo advances plugins in declaration
//     order; the rope steps with the length the winch has just advanced to). One winch per rope.
//   No capabilities. advance: the paid-out length, its rate and acceleration, speed tracking
//     with the acceleration limit and constant braking to rest at the stop.
//   Output channel: its state, read by the rope through WinchState::Fields() (ReadState()).
//   plugin_state (3): paid_out [m], rate [m/s], acceleration [m/s^2] (over the last step); reset
//     to the rope's derived paid-out length, at rest. Refused by name: a speed without a stop_length, a stop behind the direction of
//     travel, a stop_length whose static top tension is above the rope's MBL.
#ifndef AHC_PLUGIN_WINCH_WINCH_H_
#define AHC_PLUGIN_WINCH_WINCH_H_

#include <memory>

#include <mujoco/mujoco.h>

#include "src/core/rope/winch.h"

namespace ahc::plugin {

class WinchPlugin {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<WinchPlugin> Create(const mjModel* m, int instance);  // throws
  // The ahc.rope instance that winch `instance` names (throws ConfigError).
  static int RopeOf(const mjModel* m, int instance);
  static WinchState ReadState(const mjModel* m, const mjData* d, int instance);

  void Reset(mjtNum* state) const { winch_.Initial().Save(state); }
  void Compute(const mjModel*, mjData*, int, int) const {}
  void Advance(const mjModel* m, mjData* d, int instance) const;

 private:
  explicit WinchPlugin(Winch winch) : winch_(std::move(winch)) {}
  Winch winch_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_WINCH_WINCH_H_
