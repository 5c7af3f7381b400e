// Shared test helpers.
#ifndef AHC_TESTS_TEST_UTIL_H_
#define AHC_TESTS_TEST_UTIL_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "src/core/base/params.h"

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

// Runs `command` through the shell, its stdout and stderr into *out; returns its exit status
// (-1 where it did not exit).
inline int Shell(const std::string& command, std::string* out = nullptr) {
  const std::filesystem::path log = std::filesystem::temp_directory_path() /
                                    ("ahc_shell_" + std::to_string(getpid()) + "_" +
                                     std::to_string(std::hash<std::string>{}(command)));
  const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
  if (out) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *out = s.str();
  }
  std::filesystem::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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
