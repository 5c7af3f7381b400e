#include "src/app/case.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/app/metrics.h"
#include "src/app/roles.h"
#include "src/core/base/params.h"
#include "src/core/control/controller.h"
#include "src/core/sea/sea_state.h"

namespace ahc::app {
namespace {

// Steps per interval; the interval must be a whole number of model steps.
long StepsPer(double interval, double dt, const std::string& key) {
  const double n = interval / dt;
  const long steps = std::lround(n);
  if (steps < 1 || std::abs(n - steps) > 1e-6 * n) {
    FailConfig(key + " = " + FormatNumber(interval) + " s: must be a positive multiple of the " +
               "model timestep " + FormatNumber(dt) + " s");
  }
  return steps;
}

// Whether the model's first ahc.cylinder is closed by an ahc.controller that controls (its
// `controller` names one whose kind is not off): the model's own, after the scenario's
// overrides.
bool ClosedLoop(const mjModel* m) {
  const int cyl = FirstInstance(m, "ahc.cylinder");
  if (cyl < 0) return false;
  const std::string law =
      plugin::ReadConfig(m, cyl, plugin::kCylinderMapping, "ahc.cylinder").Text("controller");
  const int c = law.empty() ? -1 : mj_name2id(m, mjOBJ_PLUGIN, law.c_str());
  if (c < 0) return false;
  return plugin::ReadConfig(m, c, ControllerParams::Specs(), "ahc.controller").Text("kind") !=
         "off";
}

// The open-loop valve command drives the first ahc.cylinder actuator: its ctrl address (-1: none).
// Refuses a valve command the model cannot take.
int ValveCtrl(const Scenario& s, const mjModel* m) {
  int valve_ctrl = -1;
  for (int i = 0; i < m->nactuator && valve_ctrl < 0; ++i) {
    const int inst = m->actuator_plugin[i];
    const mjpPlugin* p = inst >= 0 ? mjp_getPluginAtSlot(m->plugin[inst]) : nullptr;
    if (p && std::string(p->name) == "ahc.cylinder") valve_ctrl = m->actuator_ctrladr[i];
  }
  if (s.valve.kind != ValveCommand::Kind::kNone && ClosedLoop(m)) {
    FailConfig("valve.kind: an open-loop valve command needs controller.kind = off (model \"" +
               s.model + "\" closes the valve with its ahc.controller; the command would be "
               "taken as the compensation switch)");
  }
  if (s.valve.kind != ValveCommand::Kind::kNone && valve_ctrl < 0) {
    FailConfig("valve.kind: the scenario drives a valve but model \"" + s.model +
               "\" has no ahc.cylinder actuator");
  }
  return valve_ctrl;
}

// Keys the scenario gives that the model, as loaded, cannot use: a sea's keys of another kind
// than the one it runs (sea.file with sea.kind regular), the MRU's without a controller to read it.
void RejectContradictions(const Scenario& s, const mjModel* m) {
  const int v = FirstInstance(m, "ahc.vessel");
  if (v >= 0) {
    const std::string kind =
        plugin::ReadConfig(m, v, SeaStateParams::Specs(), "ahc.vessel").Text("kind");
    for (const auto& [key, value] : s.sea) {
      const std::string owner = SeaKeyKind(key);
      if (!owner.empty() && owner != kind) {
        const char* article = owner == "irregular" ? "an " : "a ";
        FailConfig("sea." + key + " = \"" + value + "\": " + article + owner + " sea's key, but " +
                   "the sea is " + kind + " (sea.kind); give sea.kind = " + owner + ", or leave " +
                   "the key out");
      }
    }
  }
  bool mru = false;
  for (const auto& [key, value] : s.controller) mru = mru || key.rfind("mru_", 0) == 0;
  if (mru && !ClosedLoop(m)) {
    FailConfig("mru.*: the scenario sets the MRU the controller measures through, but model \"" +
               s.model + "\" has no controller closing the loop (controller.kind off): nothing "
               "reads it; leave the mru keys out, or give a controller");
  }
}

// The seed of the model's (first) ahc.vessel sea state, if it has one.
nlohmann::json SeaSeed(const mjModel* m) {
  const int i = FirstInstance(m, "ahc.vessel");
  if (i < 0) return nullptr;
  const ParamSet set = plugin::ReadConfig(m, i, SeaStateParams::Specs(), "ahc.vessel");
  return set.Integer("seed");
}

}  // namespace

void MetricsSink::Sample(long, double t, const mjData* d) { metrics_->Add(t, d->sensordata); }

std::vector<PluginOverride> ScenarioOverrides(const Scenario& s) {
  std::vector<std::pair<std::string, std::string>> rope_attrs, placement;
  for (const auto& kv : s.rope) (kv.first == "length" ? placement : rope_attrs).push_back(kv);
  return {{"ahc.vessel", s.sea},         {"ahc.controller", s.controller},
          {kPayloadOverride, s.payload}, {"ahc.rope", rope_attrs},
          {"ahc.winch", s.winch},        {"ahc.water", s.water},
          {"ahc.cylinder", s.cylinder},
          {kRopeLengthOverride, placement}};
}

Case::Case(const Scenario& s) : scenario_(s) {
  model_ = LoadModel(s.model, ScenarioOverrides(s), &resolved_xml_);
  mjModel* m = model_.get();
  // The offscreen buffer holds the scenario's frames (a visual setting; no physics).
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, s.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, s.height);
  RequireScoredRoles(m, s.model.c_str());
  log_every_ = StepsPer(s.log_interval, m->opt.timestep, "log.interval");
  steps_ = std::lround(s.duration / m->opt.timestep);
  valve_ctrl_ = ValveCtrl(s, m);
  RejectContradictions(s, m);
}

double Case::Simulate(std::span<Sink* const> sinks, nlohmann::json* monitor_summary) const {
  const mjModel* m = model_.get();
  DataPtr data(mj_makeData(m));
  if (!data) FailConfig("model \"" + scenario_.model + "\": mj_makeData failed");
  mjData* d = data.get();
  const double dt = m->opt.timestep;
  const ValveCommand& valve = scenario_.valve;
  Monitor monitor(m, scenario_.monitor);
  const auto wall_start = std::chrono::steady_clock::now();
  mj_resetData(m, d);
  for (long step = 0; step <= steps_; ++step) {
    // After mj_step, sensordata and the kinematics describe the state at the step's start time.
    const double t = step * dt;
    d->time = t;  // exact multiples of dt: no drift from repeated addition
    if (valve.kind != ValveCommand::Kind::kNone) d->ctrl[valve_ctrl_] = valve.At(t);
    monitor.Before(d);
    if (step < steps_) {
      mj_step(m, d);
      CheckSimulationWarnings(m, d, t);
    } else {
      mj_forward(m, d);
    }
    monitor.After(m, d, t);  // no sink sees a state the scene cannot be in
    for (Sink* sink : sinks) sink->Sample(step, t, d);
  }
  if (monitor_summary) *monitor_summary = monitor.Summary();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

nlohmann::json CaseResults(const nlohmann::json& metrics, const Case& c) {
  nlohmann::json j = metrics;
  j["sim_time"] = c.scenario().duration;
  j["settle"] = c.scenario().settle;
  j["timestep"] = c.model()->opt.timestep;
  j["seed"] = SeaSeed(c.model());
  return j;
}

nlohmann::json SimulateResults(const Case& c, double* wall_time) {
  Metrics metrics(c.model(), c.scenario().settle);
  if (c.scenario().ideal_dt > 0) metrics.RecordIdeal(c.scenario().ideal_dt, c.scenario().duration);
  MetricsSink sink(&metrics);
  Sink* sinks[] = {&sink};
  nlohmann::json monitor;
  const double wall = c.Simulate(sinks, &monitor);
  if (wall_time) *wall_time = wall;
  nlohmann::json results = CaseResults(metrics.Finish(), c);
  results.update(monitor);
  return results;
}

}  // namespace ahc::app
