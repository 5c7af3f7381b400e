// libFuzzer target: the plugins' config parsing, through MuJoCo's own model loading with the AHC
// plugin library. The input is lines "plugin key value" (plugin: vessel, cable, cylinder,
// controller); each becomes a <config> of that instance in a small rig (vessel, rope, cylinder,
// controller: the scene's structure at a tenth of its size, compiled in well under a millisecond).
// MuJoCo must refuse or compile; a compiled model must step 20 times to finite values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) out += c;
    }
  }
  return out;
}

const char* kRig = R"(<mujoco>
  <option timestep="0.001" integrator="implicitfast"><flag contact="disable"/></option>
  <size memory="256K"/>
  <extension>
    <plugin plugin="ahc.vessel"><instance name="vessel">@vessel@</instance></plugin>
    <plugin plugin="ahc.cable"><instance name="cable">@cable@</instance></plugin>
    <plugin plugin="ahc.cylinder"><instance name="cylinder">@cylinder@</instance></plugin>
    <plugin plugin="ahc.controller"><instance name="controller">@controller@</instance></plugin>
  </extension>
  <worldbody>
    <body name="vessel" pos="0 0 0">
      <joint name="vessel_heave" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1000" diaginertia="1 1 1"/>
      <site name="sheave" pos="0 0 10"/>
      <body name="rod" pos="0 0 8">
        <joint name="rod" type="slide" axis="0 0 1" range="-0.15 0.15"/>
        <inertial pos="0 0 0" mass="400" diaginertia="1 1 1"/>
        <site name="pulley" pos="0 0 0"/>
      </body>
    </body>
    <body name="payload" pos="0 0 -20">
      <freejoint/>
      <inertial pos="0 0 0" mass="4000" diaginertia="100 100 100"/>
      <site name="hook" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable"><site site="sheave"/><site site="pulley"/><site site="hook"/></spatial>
  </tendon>
  <actuator>
    <plugin name="cylinder" joint="rod" plugin="ahc.cylinder" instance="cylinder"
            ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
  <sensor><plugin name="cable_tension" plugin="ahc.cable" instance="cable"/></sensor>
</mujoco>)";

// MuJoCo's errors (mju_error) exit by default: thrown here instead, and caught as a refusal.
void ThrowError(const char* msg) { throw std::runtime_error(msg); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mju_user_error = ThrowError;
  mj_loadPluginLibrary(AHC_PLUGIN_LIBRARY);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::map<std::string, std::string> configs = {
      {"vessel", "<config key=\"joint\" value=\"vessel_heave\"/>"},
      {"cable", "<config key=\"tendon\" value=\"cable\"/>"},
      {"cylinder", "<config key=\"controller\" value=\"controller\"/>"},
      {"controller", "<config key=\"heave_joint\" value=\"vessel_heave\"/>"}};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string plugin, key, value;
    ls >> plugin >> key;
    std::getline(ls, value);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    if (!configs.count(plugin) || key.empty()) continue;
    configs[plugin] += "<config key=\"" + Escape(key) + "\" value=\"" + Escape(value) + "\"/>";
  }
  std::string xml = kRig;
  for (const auto& [plugin, text] : configs) {
    const std::string mark = "@" + plugin + "@";
    xml.replace(xml.find(mark), mark.size(), text);
  }
  char error[1024] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (!spec) return 0;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  try {
    m = mj_compile(spec, nullptr);
    d = m ? mj_makeData(m) : nullptr;
    for (int i = 0; d && i < 20; ++i) mj_step(m, d);
    // Stepped: finite, or MuJoCo said why it reset the state.
    for (int i = 0; d && i < m->nq; ++i) {
      if (!std::isfinite(d->qpos[i]) && d->warning[mjWARN_BADQPOS].number == 0) __builtin_trap();
    }
  } catch (const std::runtime_error&) {
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  mj_deleteSpec(spec);
  return 0;
}
