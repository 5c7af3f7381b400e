#include "plugin/winch/winch.h"

#include <cmath>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/cable/rope.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"
#include "plugin/water/water.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.winch";

}  // namespace

int WinchPlugin::RopeOf(const mjModel* m, int instance) {
  const ParamSet map = ReadConfig(m, instance, kWinchMapping, kName);
  const std::string attr = std::string(kName) + " attribute 'rope'";
  const int rope = RequireId(m, mjOBJ_PLUGIN, map.Text("rope"), attr);
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[rope]);
  if (!p || std::string(p->name) != "ahc.rope") {
    FailConfig(attr + " = \"" + map.Text("rope") + "\": not an ahc.rope instance");
  }
  if (rope < instance) {
    FailConfig(std::string(kName) + ": must be declared before the ahc.rope instance \"" +
               map.Text("rope") + "\" it feeds (MuJoCo advances plugins in declaration order)");
  }
  return rope;
}

std::unique_ptr<WinchPlugin> WinchPlugin::Create(const mjModel* m, int instance) {
  const WinchParams p = WinchParams::From(ReadConfig(m, instance, WinchParams::Specs(), kName));
  const int rope = RopeOf(m, instance);
  if (InReferenceScratch()) return std::unique_ptr<WinchPlugin>(new WinchPlugin(Winch({}, 1.0)));
  const WireRopeStatics st = Rope::Statics(m, rope);
  try {
    Winch winch(p, st.length);
    if (p.speed != 0) {
      const double top = st.payload_weight + st.mass_per_length * p.stop_length * st.g;
      if (top > st.mbl) {
        FailConfig("stop_length = " + FormatNumber(p.stop_length) + " m: the static top tension "
                   "there, " + FormatNumber(std::round(top)) + " N, is above the rope's MBL " +
                   FormatNumber(std::round(st.mbl)) + " N");
      }
      // In water of a given depth: the payload must stop above the seabed.
      const WaterSetup water = Water::Of(m);
      const int body = m->site_bodyid[st.hook_site];
      if (water.present() && water.water.depth > 0 && water.payload_body == body) {
        const ReferencePose ref(m);
        const double bottom = ref.data()->xpos[3 * body + 2] - 0.5 * water.payload.height -
                              (p.stop_length - st.length);
        if (bottom < -water.water.depth) {
          FailConfig("stop_length = " + FormatNumber(p.stop_length) + " m: the payload's bottom "
                     "would stop " + FormatNumber(std::round(-bottom * 10) / 10) + " m down, "
                     "below the seabed (ahc.water water_depth = " +
                     FormatNumber(water.water.depth) + " m)");
        }
      }
    }
    return std::unique_ptr<WinchPlugin>(new WinchPlugin(std::move(winch)));
  } catch (const ConfigError& e) {
    FailConfig(std::string(kName) + " attribute " + e.what());
  }
}

WinchState WinchPlugin::ReadState(const mjModel* m, const mjData* d, int instance) {
  return WinchState::Load(d->plugin_state + m->plugin_stateadr[instance]);
}

void WinchPlugin::Advance(const mjModel* m, mjData* d, int instance) const {
  // d->time is already t + dt here.
  const double dt = m->opt.timestep;
  winch_.Step(ReadState(m, d, instance), d->time - dt, dt)
      .Save(d->plugin_state + m->plugin_stateadr[instance]);
}

void WinchPlugin::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<WinchPlugin>(kName, 0);
  plugin.nstate = +[](const mjModel*, int) { return WinchState::kSize; };
  BindReset<WinchPlugin>(&plugin);
  BindAdvance<WinchPlugin>(&plugin);
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
