// `ahc study splash-zone`: the payload lowered through the splash zone (models/deep_scene.xml, a
// short rope) in irregular seas, compensation on (vs) and off, against the hand calculation of
// DNV-RP-H103 4.3 from the same inputs (src/core/sea/hydrodynamics.h).
#ifndef AHC_APP_SPLASH_STUDY_H_
#define AHC_APP_SPLASH_STUDY_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ahc::app {

struct SplashOptions {
  std::vector<double> hs = {1, 2, 3};  // significant wave heights [m]
  double tp = 8;                 // JONSWAP peak period [s]
  double speed = 0.5;            // winch lowering speed v_c [m/s]
  int seeds = 5;                 // sea realisations per case
  double start_clearance = 3;    // the payload's bottom above mean sea level at the start [m]
  double end_depth = 5;          // its top below mean sea level at the stop [m]
  int segments = 20;
};

// Writes DIR/splash_zone.csv (hs, compensation, seeds, tension_max, tension_min, slack_events,
// snap_events, snap_tension_max, dnv_tension_max, dnv_tension_min, dnv_slack: one row per Hs
// and compensation; the simulated figures are the payload (hook) tension's extremes over every
// seed's whole run and the events summed over the seeds), DIR/splash_zone.json, the first seed's
// time series (splash_hs<H>_<on|off>.csv) and, with matplotlib, splash_tension.png and
// splash_extremes.png. Returns the summary. Throws ConfigError.
nlohmann::json SplashZoneStudy(const std::string& out_dir, const SplashOptions& options,
                               bool plots);

}  // namespace ahc::app

#endif  // AHC_APP_SPLASH_STUDY_H_
