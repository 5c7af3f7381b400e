// Shared test helpers.
#ifndef AHC_TESTS_TEST_UTIL_H_
#define AHC_TESTS_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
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

// A file's whole content ("" where it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ahc::testing

#endif  // AHC_TESTS_TEST_UTIL_H_
