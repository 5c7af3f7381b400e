// Scenario files (models/scenarios/*.yaml): what to run, for how long, and how to record it.
#ifndef AHC_APP_SCENARIO_H_
#define AHC_APP_SCENARIO_H_

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/core/base/params.h"
#include "src/core/base/validity.h"

namespace YAML {
class Node;
}

namespace ahc::app {

// Keys outside the sea section, declared once like every other parameter.
std::span<const ParamSpec> ScenarioSpecs();
// The declaration of a scenario key as written in a file ("sea.hs", "duration"), or nullptr.
const ParamSpec* FindScenarioKey(std::string_view key);

// Open-loop valve command u(t) for an ahc.cylinder actuator (clamped to [-1, 1] by the plant).
struct ValveCommand {
  enum class Kind { kNone, kConstant, kSine, kSquare };
  Kind kind = Kind::kNone;
  double offset = 0, amplitude = 0, frequency = 0;
  double At(double t) const;
};

struct Scenario {
  std::string path;        // scenario file ("" when built in code)
  std::string model;       // absolute path of the MJCF
  double duration = 0;     // [s]
  double settle = 0;       // [s] metrics ignore t < settle
  double log_interval = 0; // [s]
  bool render = false;
  double fps = 0;
  int width = 0, height = 0;
  std::string camera;
  std::string quality;     // render.quality: fast | high
  int render_threads = 0;  // 0: one per hardware thread, at most 4
  double ideal_dt = 0;     // [s] metrics.ideal: the optimum's sample interval (0: off)
  ValveCommand valve;
  // sea.* keys the scenario gives explicitly, as (attribute, text); they override the model.
  std::vector<std::pair<std::string, std::string>> sea;
  // payload.* keys given explicitly (payload.mass), as ("mass", value).
  std::vector<std::pair<std::string, std::string>> payload;
  // rope.* and winch.* keys given explicitly (ahc.rope "length" is the paid-out length the app
  // places the payload for; the winch's are its attributes).
  std::vector<std::pair<std::string, std::string>> rope, winch;
  // sea.density, sea.water_depth and the payload's hydrodynamic keys (payload.volume, ...)
  // given explicitly, as ahc.water attributes.
  std::vector<std::pair<std::string, std::string>> water;
  // controller.* keys given explicitly, as ahc.controller attributes.
  std::vector<std::pair<std::string, std::string>> controller;
  // fault.* keys of the plant's faults, as ahc.cylinder attributes.
  std::vector<std::pair<std::string, std::string>> cylinder;
  // monitor.*: the physical-sanity limits (src/core/base/validity.h), and every one's value as text
  // (given or default) for scenario.resolved.yaml.
  ValidityParams monitor;
  std::vector<std::pair<std::string, std::string>> monitor_text;
};

// Parses a scenario file, then applies "key=value" overrides (same keys, same checks).
// Throws ConfigError naming the key, the value and the allowed range.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides);

// Refuses (ConfigError, `what` naming the file) a YAML tree of more than kMaxYamlNodes nodes with
// its aliases expanded: an alias bomb of a few hundred bytes is refused at once.
inline constexpr long kMaxYamlNodes = 100000;
void LimitYamlSize(const YAML::Node& root, const std::string& what);

// Same, from YAML text; paths resolve against base_dir.
// YAML keys are unique, but yaml-cpp keeps both copies of a repeated one and a lookup silently
// takes one: refuses a repeated key anywhere in the tree, naming it and both positions.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& prefix);

Scenario ParseScenario(const std::string& yaml_text, const std::string& base_dir,
                       const std::vector<std::string>& overrides);

}  // namespace ahc::app

#endif  // AHC_APP_SCENARIO_H_
