// The attribute tables of every plugin in libahc_plugin.so: the core's physical parameter tables
// plus each plugin's mapping attributes (which MuJoCo object it acts on). MuJoCo-free, so the
// command line (`ahc params`) and the README generator read the same declarations.
#ifndef AHC_PLUGIN_ATTRIBUTES_H_
#define AHC_PLUGIN_ATTRIBUTES_H_

#include <iterator>
#include <span>
#include <string_view>
#include <vector>

#include "src/core/base/params.h"
#include "src/core/control/controller.h"
#include "src/core/control/faults.h"
#include "src/core/hydraulics/friction.h"
#include "src/core/hydraulics/hydraulics.h"
#include "src/core/rope/cable.h"
#include "src/core/rope/winch.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sea/vessel_motion.h"
#include "src/core/sea/water.h"
#include "src/core/sensing/predictor.h"

namespace ahc::plugin {

inline constexpr ParamSpec kVesselMapping[] = {
    Text("joint", "vessel_heave",
         "the vessel's joint: a vertical slide joint (motion heave) or a free joint (heave or "
         "six_dof) of a body in the world"),
};
inline constexpr ParamSpec kCableMapping[] = {
    Text("tendon", "cable", "the spatial tendon along which the rope runs"),
};

inline constexpr ParamSpec kRopeMapping[] = {
    Text("tendon", "rope_air", "the spatial tendon of the in-air part, ending where the rope "
         "leaves the last sheave (the exit point)"),
    Text("hook", "hook", "the site on the payload where the rope ends"),
};
inline constexpr ParamSpec kWinchMapping[] = {
    Text("rope", "rope", "the ahc.rope instance it pays out"),
};
inline constexpr ParamSpec kWaterMapping[] = {
    Text("sea", "", "the ahc.vessel instance whose sea state is the free surface (its waves, "
         "same seed and ramp); empty: still water"),
    Text("payload", "", "the body in the water (a free joint, its centre of mass at its "
         "frame origin, which is the centre of its height); empty: none"),
};
// A sensor value a plugin declares: its column name, unit and meaning.
struct NamedQuantity {
  const char* name;
  const char* unit;
  const char* meaning;
};
// The ahc.water sensor's values, in order (the app's column names).
inline constexpr NamedQuantity kWaterQuantities[] = {
    {"water_elevation", "m", "wave elevation above the payload's centre"},
    {"submerged", "1", "the payload's submerged fraction of its height"},
    {"buoyancy", "N", "the payload's buoyancy"},
    {"hydro_force", "N", "vertical force the water applies (added-mass reaction included)"},
    {"slam_force", "N", "slamming force while the bottom enters"},
    {"static_tension", "N", "the payload's weight in water now, (m - rho V s) g"},
    {"water_velocity_z", "m/s", "vertical particle velocity of the waves at the payload's centre "
     "(at the surface while it is above)"},
    {"water_acceleration_z", "m/s^2", "vertical particle acceleration of the waves there"},
};
// The ahc.rope sensor's values, in order (the app's column names).
inline constexpr NamedQuantity kRopeQuantities[] = {
    {"cable_tension", "N", "rope tension at the sheave (what the pulley carries)"},
    {"payload_tension", "N", "rope tension at the hook"},
    {"paid_out", "m", "paid-out unstretched rope length"},
};

// Figures a plugin derives at load that are no attribute (ahc params lists them under
// "derived", from ahc_derived_attributes).
inline constexpr NamedQuantity kDerivedQuantities[] = {
    {"swing_period", "s",
     "the payload's swing on its rope under the exit point, at rest (src/core/rope/pendulum.h: the "
     "compound pendulum of rope and payload body; with rope mass, Rayleigh's estimate)"},
    {"rocking_period", "s", "the payload body rocking on its hook (compound pendulum's 2nd mode)"},
};

inline constexpr ParamSpec kCylinderMapping[] = {
    Text("controller", "", "ahc.controller instance that closes the loop (empty: open loop)"),
};
inline constexpr ParamSpec kControllerMapping[] = {
    Text("heave_joint", "vessel_heave",
         "an ahc.vessel's joint: a slide joint's position, velocity, acceleration are the "
         "crane-tip heave w; a free joint's six motions give the heave of crane_tip_site "
         "(empty: 0)"),
    Text("tension_sensor", "cable_tension", "sensor of the measured rope tension (empty: 0)"),
    Choice("heave_source", "joint", "joint|mru",
           "joint: the true heave of heave_joint; mru: the MRU model (delay, noise) + predictor"),
    Choice("prediction", "on", "on|off",
           "mru: SMOPA predicts one MRU delay ahead (off: the delayed estimate is used)"),
    Text("crane_tip_site", "crane_tip",
         "six-DOF vessel (heave_joint free): the site whose heave is compensated, best where the "
         "rope leaves the sheave for the payload; its position in the vessel frame at load is "
         "the controller's nominal geometry"),
};
inline constexpr ParamSpec kHeaveSensorAttributes[] = {
    Choice("quantity", "z", "x|y|z|roll|pitch",
           "x, y, z: the site's displacement from its reference pose along the world axes [m]; "
           "roll, pitch: its frame's Z-Y-X angles from its reference orientation [rad]"),
};
inline constexpr ParamSpec kCylinderSensorAttributes[] = {
    Text("actuator", "cylinder", "the ahc.cylinder actuator to read"),
};

// What one ahc.cylinder_sensor gives, in its output order: the only list of the quantities (the
// sensor's compute, the app's column names and the README read it).
enum class CylinderQuantity { kPCap, kPRod, kValveCmd, kSpool, kCylinderForce, kFrictionForce,
                              kCtrlMode, kFrictionEst, kPositionRef, kVelocityRef, kHeaveInput,
                              kHeaveMeasured, kHeavePred, kFault, kValveGainEst };
struct QuantitySpec {
  CylinderQuantity id;
  const char* name;
  const char* unit;
  const char* meaning;
};
inline constexpr QuantitySpec kCylinderQuantities[] = {
    {CylinderQuantity::kPCap, "p_cap", "Pa", "cap-chamber pressure (state at the step's start)"},
    {CylinderQuantity::kPRod, "p_rod", "Pa", "rod-chamber pressure"},
    {CylinderQuantity::kValveCmd, "valve_cmd", "1", "the valve command u in force, [-1, 1]"},
    {CylinderQuantity::kSpool, "spool", "1", "the spool position x_v"},
    {CylinderQuantity::kCylinderForce, "cylinder_force", "N", "A_cap p_cap - A_rod p_rod"},
    {CylinderQuantity::kFrictionForce, "friction_force", "N",
     "the LuGre force (opposes the rod's motion; plant truth)"},
    {CylinderQuantity::kCtrlMode, "ctrl_mode", "1",
     "controller mode: 0 tracking, +-1 position bound, +-2 velocity bound, 3 off; after a fault "
     "4 stopping, 5 holding, 6 locked (NaN: open loop)"},
    {CylinderQuantity::kFrictionEst, "friction_est", "N", "the observer's friction estimate"},
    {CylinderQuantity::kPositionRef, "position_ref", "m", "the position reference x_d"},
    {CylinderQuantity::kVelocityRef, "velocity_ref", "m/s", "phi2, the velocity the law asks for"},
    {CylinderQuantity::kHeaveInput, "heave_input", "m", "the heave w the controller was given"},
    {CylinderQuantity::kHeaveMeasured, "heave_measured", "m",
     "the MRU output, delayed and noisy (heave_source = joint: heave_input)"},
    {CylinderQuantity::kHeavePred, "heave_pred", "m",
     "SMOPA's prediction one delay ahead (heave_source = joint: heave_input)"},
    {CylinderQuantity::kFault, "fault", "1",
     "detected fault: 0 none, 1 supply lost, 2 valve stuck, 3 MRU frozen, 4 MRU lost, "
     "5 tension sensor lost, 6 control lost, 7 valve gain off (src/core/control/faults.h)"},
    {CylinderQuantity::kValveGainEst, "valve_gain_est", "1",
     "the controller's estimate of the valve's flow gain against its nominal valve "
     "(src/core/control/valve_gain.h)"},
};
inline constexpr int kCylinderQuantityCount = std::size(kCylinderQuantities);
// The quantities the controller gives (NaN on a cylinder without one: open loop).
constexpr bool FromController(CylinderQuantity q) { return q >= CylinderQuantity::kCtrlMode; }

struct PluginAttributes {
  std::string_view plugin;                           // registered name
  std::string_view summary;                          // one line
  std::vector<std::span<const ParamSpec>> tables;    // physical tables first, then mapping
};

inline std::vector<PluginAttributes> AllPluginAttributes() {
  return {
      {"ahc.vessel", "prescribed vessel motion from the sea state: heave (regular, JONSWAP + RAO, "
       "file) or six DOF from an RAO table",
       {SeaStateParams::Specs(), VesselMotionParams::Specs(), kVesselMapping}},
      {"ahc.cable", "tension-only elastic hoisting rope along a spatial tendon",
       {RopeParams::Specs(), kCableMapping}},
      {"ahc.rope", "wire rope with mass: lumped nodes below the sheave, a tendon above it",
       {WireRopeParams::Specs(), kRopeMapping}},
      {"ahc.water", "sea water on the payload (DNV-RP-H103) and the ropes: buoyancy, added mass, "
       "drag, slamming, the waves' kinematics",
       {WaterParams::Specs(), PayloadHydroParams::Specs(), kWaterMapping}},
      {"ahc.winch", "storage winch: pays the rope out or hauls it in, acceleration-limited",
       {WinchParams::Specs(), kWinchMapping}},
      {"ahc.cylinder", "servo valve + differential cylinder + LuGre rod friction (the plant)",
       {CylinderParams::Specs(), LuGreParams::Specs(), PlantFaultParams::Specs(),
        kCylinderMapping}},
      {"ahc.controller", "state-constrained VS controller: its own nominal model, gains, bounds",
       {ControllerParams::Specs(), kControllerMapping, MruParams::Specs(),
        RemoteHeaveParams::Specs(),
        PredictorParams::Specs(), FaultDetectionParams::Specs(), SensorFaultParams::Specs()}},
      {"ahc.cylinder_sensor", "sensor: every quantity of an ahc.cylinder actuator and its controller",
       {kCylinderSensorAttributes}},
      {"ahc.heave", "sensor: displacement of a site from its reference pose, or its roll and pitch",
       {kHeaveSensorAttributes}},
  };
}

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_ATTRIBUTES_H_
