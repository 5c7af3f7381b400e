// libFuzzer target: the scenario parser (YAML, keys, values, cross-checks). Every input must end
// in a Scenario or a ConfigError; anything else (a crash, a sanitizer report, another exception)
// is a finding. The model path resolves against the source tree's models/scenarios, so inputs
// that name ../ahc_scene.xml reach the deeper checks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/app/scenario.h"
#include "src/core/base/params.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ahc::app::ParseScenario(text, AHC_SOURCE_DIR "/models/scenarios", {});
  } catch (const ahc::ConfigError&) {
  }
  return 0;
}
