// `ahc study double-integrator`: the paper's section III comparison, written as CSV + plots.
#ifndef AHC_APP_STUDY_H_
#define AHC_APP_STUDY_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ahc::app {

// Writes DIR/double_integrator.csv (t, x_d, x1_A, x2_A, u_A, x1_B, x2_B, u_B, x1_ideal,
// x2_ideal), DIR/double_integrator.json (summary) and, when python with matplotlib is available,
// DIR/fig5_states.png and DIR/fig6_errors.png. Returns the summary.
nlohmann::json DoubleIntegratorStudy(const std::string& out_dir, bool plots);

// Writes DIR/prediction_horizon.csv (case, horizon, smopa, delayed, ar: relative RMS errors for
// horizons 0.1-1.5 s, 5 mm noise, after a 2-minute lock-on), DIR/prediction_trace.csv and, with
// matplotlib, the two plots. Returns the errors at H = 0.5 s.
nlohmann::json PredictionStudy(const std::string& out_dir, bool plots);

// `ahc study ideal`: the offline constrained optimum (src/core/studies/ideal.h) of a crane-tip heave
// record: a t,z CSV, or a run's timeseries.csv (columns time and crane_tip_z), resampled every dt.
// Writes DIR/ideal.csv (t, w, x, v, a) and DIR/ideal.json (heave_reduction over t >= settle, the
// bounds, dt). Returns the summary. Throws ConfigError on a bad record.
struct IdealOptions {
  double settle = 60;        // [s]
  double dt = 0.05;          // [s]
  double position_bound = 0.12, velocity_bound = 0.09, acceleration_bound = 0.1;
};
// A signal from a CSV: the t (or time) column and `column` ("": z, or crane_tip_z of a run's
// timeseries.csv), strictly increasing in t, at least 4 rows. Throws ConfigError naming the file,
// the line and what is wrong (as --input).
void ReadSignal(const std::string& path, const std::string& column, std::vector<double>* t,
                std::vector<double>* z);

nlohmann::json IdealStudy(const std::string& input, const std::string& out_dir,
                          const IdealOptions& options);

// Runs scripts/<script> with .venv's python (or $AHC_PYTHON) and the given arguments; true when
// it exits 0.
// A shipped scene: DataDir()/models/<name>.
std::string ModelFile(const std::string& name);
bool RunPlotScript(const std::string& script, std::vector<std::string> args);

}  // namespace ahc::app

#endif  // AHC_APP_STUDY_H_
