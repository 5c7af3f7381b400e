// The project's version, as `ahc --version` prints it and metrics.json records it.
#ifndef AHC_APP_VERSION_H_
#define AHC_APP_VERSION_H_

namespace ahc::app {

// "<project version>+<git describe at configure time>" ("+nogit" outside a git checkout).
const char* AhcVersion();

}  // namespace ahc::app

#endif  // AHC_APP_VERSION_H_
