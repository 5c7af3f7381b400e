// ahc.rope, the wire rope with mass: statics, the axial natural period against the analytic
// distributed-mass solution, convergence in the segment count, bad input. A plain column: the
// rope hangs from a fixed (or prescribed-heave) exit point with a 4 t payload on a free joint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/model.h"
#include "src/core/wire_rope.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81, kPayload = 4000;

struct Column {
  double length = 100;   // unstretched paid-out length [m]
  int segments = 20;
  double damping_ratio = 0.05;
  double heave_amplitude = 0, heave_period = 8;  // prescribed heave of the exit point
  std::string extra;     // more rope config
};

// The scene text: the exit point 0.01 m below an anchor (the in-air part), the payload hung at
// the static stretched length below it, so the plugin derives `length` back.
std::string ColumnXml(const Column& c) {
  WireRopeParams p;
  p.diameter = 0.025;
  p.ea = 0.58 * 110e9 * p.diameter * p.diameter;
  p.mass_per_length = 4160 * p.diameter * p.diameter;
  p.mbl = 1e9;
  p.segments = c.segments;
  const WireRope rope(p, c.length, kPayload, Vec3(0, 0, -kG));
  const double drop = rope.StaticHangingLength(kPayload * kG);
  const bool heave = c.heave_amplitude > 0;
  char buf[4096];
  std::snprintf(buf, sizeof(buf), R"(<mujoco model="rope_column">
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -%g"><flag contact="disable"/></option>
  <size memory="64M"/>
  <extension>
    %s
    <plugin plugin="ahc.rope"><instance name="rope">
      <config key="segments" value="%d"/><config key="damping_ratio" value="%g"/>%s
    </instance></plugin>
  </extension>
  <worldbody>
    <body name="crane">
      %s
      <inertial pos="0 0 0" mass="1e6" diaginertia="1 1 1"/>
      <site name="anchor" pos="0 0 0.01"/>
      <site name="exit" pos="0 0 0"/>
    </body>
    <body name="payload" pos="0 0 %.9f">
      <freejoint/>
      <inertial pos="0 0 0" mass="%g" diaginertia="1813 1813 2667"/>
      <site name="hook" pos="0 0 0.5"/>
      <site name="cog" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon><spatial name="rope_air"><site site="anchor"/><site site="exit"/></spatial></tendon>
  <sensor>
    <plugin name="rope" instance="rope"/>
    <framepos name="payload_pos" objtype="site" objname="cog"/>
  </sensor>
</mujoco>)",
                kG,
                heave ? "<plugin plugin=\"ahc.vessel\"><instance name=\"sea\"><config key=\"joint\" "
                        "value=\"heave\"/><config key=\"ramp\" value=\"2\"/></instance></plugin>"
                      : "",
                c.segments, c.damping_ratio, c.extra.c_str(),
                heave ? "<joint name=\"heave\" type=\"slide\" axis=\"0 0 1\"/>" : "",
                -drop - 0.5, kPayload);
  std::string xml = buf;
  if (heave) {
    const std::string sea = "<config key=\"amplitude\" value=\"" + std::to_string(c.heave_amplitude) +
                            "\"/><config key=\"period\" value=\"" +
                            std::to_string(c.heave_period) + "\"/>";
    xml.replace(xml.find("<config key=\"ramp\""), 0, sea);
  }
  return xml;
}

ModelPtr LoadColumn(const Column& c) {
  const fs::path dir = fs::temp_directory_path() / ("ahc_rope_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "column.xml";
  std::ofstream(file) << ColumnXml(c);
  return LoadModel(file.string(), {});
}

double RopeMass(double length) { return 4160 * 0.025 * 0.025 * length; }

// Static: with only the length set, the top tension is the payload's and the rope's weight and
// the payload tension the payload's, within 0.5 %; and the chain stays at rest.
TEST(Rope, StaticTensionsAreTheWeightsAtAnyLength) {
  for (double length : {100.0, 1000.0, 2000.0}) {
    Column c;
    c.length = length;
    c.segments = 50;
    ModelPtr model = LoadColumn(c);
    const mjModel* m = model.get();
    DataPtr data(mj_makeData(m));
    mjData* d = data.get();
    mj_forward(m, d);
    const int top = ahc::testing::SignalAdr(m, "cable_tension");
    const int bottom = ahc::testing::SignalAdr(m, "payload_tension");
    const double t_top = d->sensordata[top], t_bottom = d->sensordata[bottom];
    const double w_top = (kPayload + RopeMass(length)) * kG, w_bottom = kPayload * kG;
    const double z0 = d->sensordata[ahc::testing::SignalAdr(m, "payload_pos_2")];
    while (d->time < 2) mj_step(m, d);
    const double dz = d->sensordata[ahc::testing::SignalAdr(m, "payload_pos_2")] - z0;
    std::printf("%5.0f m: top %.1f N / (M + mu L) g %.1f N (%+.3f %%), payload %.1f N / Mg %.1f N "
                "(%+.3f %%), payload moved %.2e m in 2 s\n", length, t_top, w_top,
                100 * (t_top / w_top - 1), t_bottom, w_bottom, 100 * (t_bottom / w_bottom - 1), dz);
    EXPECT_NEAR(t_top, w_top, 0.005 * w_top);
    EXPECT_NEAR(t_bottom, w_bottom, 0.005 * w_bottom);
    EXPECT_LT(std::abs(dz), 1e-3);
  }
}

// Period of the payload's free axial oscillation after a kick, from its upward zero crossings.
double SimulatedPeriod(const Column& c) {
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int z = ahc::testing::SignalAdr(m, "payload_pos_2");
  const double z0 = d->sensordata[z];
  d->qvel[2] = 0.05;  // the payload's free joint: vertical velocity
  std::vector<double> up;
  double prev = 0;
  while (d->time < 40 && up.size() < 8) {
    mj_step(m, d);
    const double dz = d->sensordata[z] - z0;
    // Interpolated upward crossings of the (slowly settling) mean.
    if (prev < 0 && dz >= 0) up.push_back(d->time - m->opt.timestep * dz / (dz - prev));
    prev = dz;
  }
  if (up.size() < 3) return NAN;
  return (up.back() - up.front()) / (up.size() - 1);
}

// The fundamental of a mass on a rope with distributed mass: (w L / c) tan(w L / c) = mu L / M,
// c = sqrt(EA / mu). The simulated period is within 3 % at 100, 1000 and 2000 m; the massless
// spring formula 2 pi sqrt(M L / EA) misses it at 2000 m.
TEST(Rope, AxialPeriodMatchesTheDistributedMassSolution) {
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025;
  for (double length : {100.0, 1000.0, 2000.0}) {
    Column c;
    c.length = length;
    c.segments = 50;
    c.damping_ratio = 0.02;
    const double sim = SimulatedPeriod(c);
    const double analytic = 2 * kPi / RopeFundamental(ea, mu, length, kPayload);
    const double massless = 2 * kPi * std::sqrt(kPayload * length / ea);
    std::printf("%5.0f m: simulated %.4f s, analytic %.4f s (%+.2f %%), massless spring %.4f s "
                "(%+.2f %%)\n", length, sim, analytic, 100 * (sim / analytic - 1), massless,
                100 * (massless / analytic - 1));
    EXPECT_NEAR(sim, analytic, 0.03 * analytic);
    if (length == 2000.0) {
      EXPECT_GT(std::abs(massless / analytic - 1), 0.1);
    }
  }
}

// Peak top tension of a resonant case: 1000 m, the exit point heaving 0.1 m at the fundamental.
double ResonantPeak(int segments) {
  const double ea = 0.58 * 110e9 * 0.025 * 0.025, mu = 4160 * 0.025 * 0.025;
  Column c;
  c.length = 1000;
  c.segments = segments;
  c.heave_amplitude = 0.1;
  c.heave_period = 2 * kPi / RopeFundamental(ea, mu, c.length, kPayload);
  ModelPtr model = LoadColumn(c);
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int top = ahc::testing::SignalAdr(m, "cable_tension");
  double peak = 0;
  while (d->time < 60) {
    mj_step(m, d);
    peak = std::max(peak, d->sensordata[top]);
  }
  return peak;
}

TEST(Rope, DoublingTheSegmentsChangesTheResonantPeakByAtMostTwoPercent) {
  const double a = ResonantPeak(25), b = ResonantPeak(50), c = ResonantPeak(100);
  std::printf("resonant peak top tension at 1000 m: 25 segments %.0f N, 50 %.0f N (%+.2f %%), "
              "100 %.0f N (%+.2f %%)\n", a, b, 100 * (b / a - 1), c, 100 * (c / b - 1));
  EXPECT_LE(std::abs(c / b - 1), 0.02);
  EXPECT_LE(std::abs(b / a - 1), 0.02);
}

std::string ColumnError(const Column& c, const std::string& xml_override = "") {
  const std::string xml = xml_override.empty() ? ColumnXml(c) : xml_override;
  LoadPlugins();
  char error[2048] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (!spec) return error;
  mjModel* m = mj_compile(spec, nullptr);
  std::string msg = m ? "" : mjs_getError(spec);
  if (m) {
    mjData* d = mj_makeData(m);
    if (!d) msg = "mj_makeData failed";
    mj_deleteData(d);
  }
  mj_deleteModel(m);
  mj_deleteSpec(spec);
  return msg;
}

TEST(Rope, BadInputIsRefusedByName) {
  std::string zero = ColumnXml(Column{});
  const std::string twenty = "key=\"segments\" value=\"20\"";
  zero.replace(zero.find(twenty), twenty.size(), "key=\"segments\" value=\"0\"");
  const std::string e0 = ColumnError(Column{}, zero);
  std::printf("segments 0: %s\n", e0.c_str());
  EXPECT_NE(e0.find("segments"), std::string::npos) << e0;
  Column weak;
  weak.extra = "<config key=\"mbl\" value=\"30000\"/>";
  const std::string e1 = ColumnError(weak);
  std::printf("MBL 30 kN: %s\n", e1.c_str());
  EXPECT_NE(e1.find("MBL"), std::string::npos) << e1;
  std::string side = ColumnXml(Column{});
  side.replace(side.find("<body name=\"payload\" pos=\"0 0 "), 30, "<body name=\"payload\" pos=\"5 0 ");
  const std::string e2 = ColumnError(Column{}, side);
  std::printf("hook off the vertical: %s\n", e2.c_str());
  EXPECT_NE(e2.find("must hang below the exit point"), std::string::npos) << e2;
}

}  // namespace
}  // namespace ahc::app
