// libFuzzer target: the t,z heave-record reader and its plausibility check (sea.file, the vessel's
// `file`). Every input must give a record or a ConfigError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "src/core/base/params.h"
#include "src/core/sea/sea_state.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const ahc::HeaveRecord rec = ahc::HeaveRecord::Parse(in, "fuzz.csv", "sea.file");
    rec.CheckPlausible("fuzz.csv", "sea.file", 10.0, 20.0);
  } catch (const ahc::ConfigError&) {
  }
  return 0;
}
