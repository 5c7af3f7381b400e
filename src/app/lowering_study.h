// `ahc study lowering`: the payload lowered on the rope with mass (models/deep_scene.xml) from
// near the surface to depth at a set winch speed, on a regular sea whose period the rope's axial
// resonance crosses, with the default controller and uncompensated.
#ifndef AHC_APP_LOWERING_STUDY_H_
#define AHC_APP_LOWERING_STUDY_H_

#include <string>

#include <nlohmann/json.hpp>

namespace ahc::app {

struct LoweringOptions {
  double start_length = 50, end_length = 2000;  // paid-out lengths [m]
  double speed = 1.0;                           // winch [m/s]
  double sea_period = 3.2, sea_amplitude = 0.05;  // regular crane-tip heave [s], [m]
  double bin = 100;                             // length bin of the table [m]
  int segments = 50;
};

// Writes DIR/lowering.csv (rope_length, natural_period_sim, natural_period_analytic,
// tension_max_on, tension_min_on, tension_max_off, tension_min_off, payload_heave_rms_on,
// payload_heave_rms_off, natural_period_fixed_top: one row per length bin; the simulated period
// from a kicked payload in still water at the bin's centre with the cylinder held, the analytic
// one with the top held by the in-air part's stiffness EA / l_air (RopeFundamentalElasticTop),
// and with a fixed top, (wL/c) tan(wL/c) = mu L / M; the payload heave about its descent),
// DIR/lowering.json and, with matplotlib, lowering_period.png,
// lowering_tension.png, lowering_heave.png. Returns the summary. Throws ConfigError.
nlohmann::json LoweringStudy(const std::string& out_dir, const LoweringOptions& options,
                             bool plots);

}  // namespace ahc::app

#endif  // AHC_APP_LOWERING_STUDY_H_
