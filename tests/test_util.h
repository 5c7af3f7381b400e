// Shared test helpers.
#ifndef AHC_TESTS_TEST_UTIL_H_
#define AHC_TESTS_TEST_UTIL_H_

#include <functional>
#include <string>

#include "src/core/params.h"

namespace ahc::testing {

// The ConfigError message fn throws, or "" when it succeeds.
inline std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ahc::testing

#endif  // AHC_TESTS_TEST_UTIL_H_
