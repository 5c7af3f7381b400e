// The case engine that `ahc run` and `ahc campaign` share. A Case is a scenario compiled and
// checked; Simulate steps a fresh mjData from reset through the scenario's duration and hands
// every state to its sinks (the metrics, a time-series writer, a frame writer, a progress bar).
// The Case is read-only while it steps: several threads may simulate one Case, or one Case each.
#ifndef AHC_APP_CASE_H_
#define AHC_APP_CASE_H_

#include <span>
#include <string>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "src/app/model.h"
#include "src/app/monitor.h"
#include "src/app/scenario.h"

namespace ahc::app {

// The scenario's override sections as overrides for the plugin instances (LoadModel).
std::vector<PluginOverride> ScenarioOverrides(const Scenario& s);

// Receives the state at t = step dt, for step = 0 .. steps (sensordata and kinematics current).
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void Sample(long step, double t, const mjData* d) = 0;
};

class Metrics;
// Feeds the metrics (metrics.h).
class MetricsSink : public Sink {
 public:
  explicit MetricsSink(Metrics* metrics) : metrics_(metrics) {}
  void Sample(long step, double t, const mjData* d) override;

 private:
  Metrics* metrics_;
};

class Case {
 public:
  // Compiles the scenario's model with its overrides and checks all that can be refused before
  // stepping. Throws ConfigError naming the key, the value and the allowed range.
  explicit Case(const Scenario& s);

  const Scenario& scenario() const { return scenario_; }
  const mjModel* model() const { return model_.get(); }
  // The edited MJCF that compiled: the exact model that runs.
  const std::string& resolved_xml() const { return resolved_xml_; }
  long steps() const { return steps_; }
  // Steps of the time-series interval (log.interval).
  long log_every() const { return log_every_; }

  // Steps a fresh mjData from reset, every state checked by the physical-sanity monitor
  // (monitor.h, the scenario's monitor.* limits); throws SimulationError where the simulation
  // leaves them or diverges. Returns the wall time of the stepping [s]; *monitor gets the
  // monitor's figures (Monitor::Summary).
  double Simulate(std::span<Sink* const> sinks, nlohmann::json* monitor = nullptr) const;

 private:
  Scenario scenario_;
  std::string resolved_xml_;
  ModelPtr model_;
  long steps_ = 0, log_every_ = 1;
  int valve_ctrl_ = -1;  // ctrl address of the open-loop valve command (-1: none)
};

// The run's results (metrics.json less its provenance): the metrics and the run's settings
// (sim_time, settle, timestep, seed). A function of the case alone: bit-identical on a rerun.
nlohmann::json CaseResults(const nlohmann::json& metrics, const Case& c);

// Simulates the case with nothing but its metrics: CaseResults, and the wall time.
nlohmann::json SimulateResults(const Case& c, double* wall_time);

}  // namespace ahc::app

#endif  // AHC_APP_CASE_H_
