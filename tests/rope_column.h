// A plain rope column for the rope tests and the benchmark: ahc.rope hung from a fixed (or
// prescribed-heave) exit point with a 4 t payload on a free joint, the payload placed at the
// static stretched length so the plugin derives the paid-out length back.
#ifndef AHC_TESTS_ROPE_COLUMN_H_
#define AHC_TESTS_ROPE_COLUMN_H_

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/model.h"
#include "src/app/roles.h"
#include "src/core/rope/wire_rope.h"

namespace ahc::testing {

inline constexpr double kG = 9.81, kPayload = 4000;

struct Column {
  double length = 100;   // unstretched paid-out length [m]
  int segments = 20;
  double damping_ratio = 0.05;
  double heave_amplitude = 0, heave_period = 8;  // prescribed heave of the exit point
  std::string extra;     // more rope config
  std::string winch;     // ahc.winch config (empty: no winch)
  double top = 0;        // height of the exit point [m] (mean sea level is z = 0)
  // ahc.water config (empty: no water); its payload is the column's payload body.
  std::optional<std::string> water;
  double payload_mass = kPayload;
  std::string payload_inertia = "1813 1813 2667";  // its diaginertia [kg m^2]
  double timestep = 0.001;
};

// The scene text: the exit point 0.01 m below an anchor (the in-air part), the payload hung at
// the static stretched length below it, so the plugin derives `length` back.
inline std::string ColumnXml(const Column& c) {
  WireRopeParams p;
  p.diameter = 0.025;
  p.ea = 0.58 * 110e9 * p.diameter * p.diameter;
  p.mass_per_length = 4160 * p.diameter * p.diameter;
  p.mbl = 1e9;
  p.segments = c.segments;
  const WireRope rope(p, c.length, c.payload_mass, Vec3(0, 0, -kG));
  const double drop = rope.StaticHangingLength(c.payload_mass * kG);
  const bool heave = c.heave_amplitude > 0;
  const std::string water =
      c.water ? "\n    <plugin plugin=\"ahc.water\"><instance name=\"water\">" + *c.water +
                    "</instance></plugin>"
              : "";
  char buf[8192];
  std::snprintf(buf, sizeof(buf), R"(<mujoco model="rope_column">
  <option timestep="%g" integrator="implicitfast" gravity="0 0 -%g">
    <flag contact="disable"/>
  </option>
  <size memory="64M"/>
  <extension>
    %s%s
    <plugin plugin="ahc.rope"><instance name="rope">
      <config key="segments" value="%d"/><config key="damping_ratio" value="%g"/>%s
    </instance></plugin>%s
  </extension>
  <worldbody>
    <body name="crane" pos="0 0 %.9g">
      %s
      <inertial pos="0 0 0" mass="1e6" diaginertia="1 1 1"/>
      <site name="anchor" pos="0 0 0.01"/>
      <site name="exit" pos="0 0 0"/>
    </body>
    <body name="payload" pos="0 0 %.9f">
      <freejoint/>
      <inertial pos="0 0 0" mass="%.9g" diaginertia="%s"/>
      <site name="hook" pos="0 0 0.5"/>
      <site name="cog" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon><spatial name="rope_air"><site site="anchor"/><site site="exit"/></spatial></tendon>
  <sensor>
    <plugin name="rope" instance="rope"/>
    <framepos name="payload_pos" objtype="site" objname="cog"/>
    <framelinvel name="payload_vel" objtype="site" objname="cog"/>%s
  </sensor>
</mujoco>)",
                c.timestep, kG,
                heave ? "<plugin plugin=\"ahc.vessel\"><instance name=\"sea\"><config key=\"joint\" "
                        "value=\"heave\"/><config key=\"ramp\" value=\"2\"/></instance></plugin>"
                      : "",
                c.winch.empty() ? "" : ("<plugin plugin=\"ahc.winch\"><instance name=\"winch\">"
                                        "<config key=\"rope\" value=\"rope\"/>" + c.winch +
                                        "</instance></plugin>").c_str(),
                c.segments, c.damping_ratio, c.extra.c_str(), water.c_str(), c.top,
                heave ? "<joint name=\"heave\" type=\"slide\" axis=\"0 0 1\"/>" : "",
                c.top - drop - 0.5, c.payload_mass, c.payload_inertia.c_str(),
                c.water ? "\n    <plugin name=\"water\" instance=\"water\"/>" : "");
  std::string xml = buf;
  if (heave) {
    const std::string sea = "<config key=\"amplitude\" value=\"" +
                            std::to_string(c.heave_amplitude) +
                            "\"/><config key=\"period\" value=\"" +
                            std::to_string(c.heave_period) + "\"/>";
    xml.replace(xml.find("<config key=\"ramp\""), 0, sea);
  }
  return xml;
}

inline app::ModelPtr LoadColumn(const Column& c) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ahc_rope_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "column.xml";
  std::ofstream(file) << ColumnXml(c);
  // In water the app places the payload for the length (the rope's statics in water).
  if (c.water) {
    return app::LoadModel(file.string(),
                          {{app::kRopeLengthOverride, {{"length", std::to_string(c.length)}}}});
  }
  return app::LoadModel(file.string(), {});
}

// Period of the payload's free axial oscillation after a vertical kick [m/s], from its upward
// crossings of the start height, interpolated (NaN with fewer than 3).
inline double KickedPeriod(const Column& c, double kick, size_t crossings, double until) {
  app::ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  app::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int z = app::FindColumn(m, "payload_pos_2").adr;
  const double z0 = d->sensordata[z];
  d->qvel[2] = kick;  // the payload's free joint: vertical velocity
  std::vector<double> up;
  double prev = 0;
  while (d->time < until && up.size() < crossings) {
    mj_step(m, d);
    const double dz = d->sensordata[z] - z0;
    if (prev < 0 && dz >= 0) up.push_back(d->time - m->opt.timestep * dz / (dz - prev));
    prev = dz;
  }
  return up.size() < 3 ? NAN : (up.back() - up.front()) / (up.size() - 1);
}

}  // namespace ahc::testing

#endif  // AHC_TESTS_ROPE_COLUMN_H_
