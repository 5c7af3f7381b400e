// The attribute tables of every plugin in libahc_plugin.so: the core's physical parameter tables
// plus each plugin's mapping attributes (which MuJoCo object it acts on). MuJoCo-free, so the
// command line (`ahc params`) and the README generator read the same declarations.
#ifndef AHC_PLUGIN_ATTRIBUTES_H_
#define AHC_PLUGIN_ATTRIBUTES_H_

#include <span>
#include <string_view>
#include <vector>

#include "src/core/cable.h"
#include "src/core/controller.h"
#include "src/core/friction.h"
#include "src/core/hydraulics.h"
#include "src/core/params.h"
#include "src/core/predictor.h"
#include "src/core/sea_state.h"

namespace ahc::plugin {

inline constexpr ParamSpec kVesselMapping[] = {
    Text("joint", "vessel_heave", "the vessel's vertical slide joint"),
};
inline constexpr ParamSpec kCableMapping[] = {
    Text("tendon", "cable", "the spatial tendon along which the rope runs"),
};

inline constexpr ParamSpec kCylinderMapping[] = {
    Text("controller", "", "ahc.controller instance that closes the loop (empty: open loop)"),
};
inline constexpr ParamSpec kControllerMapping[] = {
    Text("heave_joint", "vessel_heave",
         "slide joint whose position, velocity, acceleration are the crane-tip heave w (empty: 0)"),
    Text("tension_sensor", "cable_tension", "sensor of the measured rope tension (empty: 0)"),
    Choice("heave_source", "joint", "joint|mru",
           "joint: the true heave of heave_joint; mru: the MRU model (delay, noise) + predictor"),
    Choice("prediction", "on", "on|off",
           "mru: SMOPA predicts one MRU delay ahead (off: the delayed estimate is used)"),
};
inline constexpr ParamSpec kCylinderSensorAttributes[] = {
    Text("actuator", "cylinder", "the ahc.cylinder actuator to read"),
    Choice("quantity", "p_cap",
           "p_cap|p_rod|valve_cmd|spool|cylinder_force|friction_force|ctrl_mode|friction_est|"
           "position_ref|velocity_ref|heave_input|heave_measured|heave_pred",
           "what to measure (see plugin/hydraulics/cylinder_sensor.h)"),
};

struct PluginAttributes {
  std::string_view plugin;                           // registered name
  std::string_view summary;                          // one line
  std::vector<std::span<const ParamSpec>> tables;    // physical tables first, then mapping
};

inline std::vector<PluginAttributes> AllPluginAttributes() {
  return {
      {"ahc.vessel", "prescribed vessel heave from the sea state (regular, JONSWAP + RAO, file)",
       {SeaStateParams::Specs(), kVesselMapping}},
      {"ahc.cable", "tension-only elastic hoisting rope along a spatial tendon",
       {RopeParams::Specs(), kCableMapping}},
      {"ahc.cylinder", "servo valve + differential cylinder + LuGre rod friction (the plant)",
       {CylinderParams::Specs(), LuGreParams::Specs(), kCylinderMapping}},
      {"ahc.controller", "state-constrained VS controller: its own nominal model, gains, bounds",
       {ControllerParams::Specs(), kControllerMapping, MruParams::Specs(),
        PredictorParams::Specs()}},
      {"ahc.cylinder_sensor", "sensor: one quantity of an ahc.cylinder actuator",
       {kCylinderSensorAttributes}},
      {"ahc.heave", "sensor: vertical displacement of a site from its reference pose", {}},
  };
}

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_ATTRIBUTES_H_
