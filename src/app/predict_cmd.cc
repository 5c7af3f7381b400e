#include "src/app/predict_cmd.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/app/output.h"
#include "src/app/study.h"
#include "src/core/base/params.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sensing/predictor.h"

namespace ahc::app {

nlohmann::json Predict(const std::string& input, double horizon, const std::string& out,
                       const std::string& column) {
  if (!(horizon > 0 && horizon <= 10)) {
    FailConfig("--horizon = " + FormatNumber(horizon) + ": out of range; allowed: (0, 10] s");
  }
  // PRED.csv and, beside it, PRED.json: neither may be the input.
  std::filesystem::path json_path(out);
  json_path.replace_extension(".json");
  RequireNotAnInput(out, "--out", {{"input", input}});
  RequireNotAnInput(json_path, "--out (its .json beside it)", {{"input", input}});
  HeaveRecord rec;
  ReadSignal(input, column, &rec.t, &rec.z);
  const size_t n = rec.t.size();
  const double dt = (rec.t.back() - rec.t.front()) / (n - 1);
  for (size_t i = 1; i < n; ++i) {
    if (std::abs(rec.t[i] - rec.t[i - 1] - dt) > 0.01 * dt) {
      FailConfig("input \"" + input + "\": samples must be uniform; t = " +
                 FormatNumber(rec.t[i]) + " breaks the step " + FormatNumber(dt) + " s");
    }
  }
  // The predictor runs at the record's rate, within the range an MRU output may have (the
  // identification window and the FFT are sized by it; the modes searched need several samples
  // a period).
  if (!(dt >= 1e-3 && dt <= 1.0)) {
    FailConfig("input \"" + input + "\": sample period " + FormatNumber(dt) +
               " s is out of range; allowed: [0.001, 1] s (1 to 1000 Hz, the MRU's output rates)");
  }
  ParamSet set(PredictorParams::Specs(), "");
  PredictorParams p = PredictorParams::From(set);
  p.horizon = horizon;
  p.sample_rate = 1.0 / dt;
  SmopaPredictor smopa(p);
  ArPredictor ar(40, p.sample_rate, p.sample_rate, 120.0, 10.0, horizon);
  OutputFile f(out);
  f.Write("t,z_pred\n");
  const double lock_on = std::min(120.0, 0.2 * (rec.t.back() - rec.t.front()));
  const long shift = std::lround(horizon / dt);
  double es = 0, ed = 0, ea = 0, rms = 0;
  long count = 0;
  std::vector<double> pred_s(n), pred_a(n);
  for (size_t i = 0; i < n; ++i) {
    pred_s[i] = smopa.Sample(rec.z[i]).w;
    pred_a[i] = ar.Sample(rec.z[i]);
    f.Printf("%.6f,%.9g\n", rec.t[i], pred_s[i]);
  }
  for (size_t i = 0; i + shift < n; ++i) {
    if (rec.t[i] - rec.t.front() < lock_on) continue;
    const double future = rec.z[i + shift];
    es += std::pow(pred_s[i] - future, 2);
    ed += std::pow(rec.z[i] - future, 2);
    ea += std::pow(pred_a[i] - future, 2);
    rms += future * future;
    ++count;
  }
  if (count == 0) FailConfig("input \"" + input + "\": too short for horizon " +
                             FormatNumber(horizon) + " s after the lock-on");
  // A record that is zero after the lock-on has no error to scale (0 / 0): refused, never
  // printed as -nan.
  if (!(rms > 0) || !std::isfinite(es + ed + ea)) {
    FailConfig("input \"" + input + "\": the heave after the lock-on is " +
               (rms > 0 ? "not finite" : "zero throughout") + "; nothing to predict");
  }
  const nlohmann::json result = {{"input", input},
                                 {"column", column.empty() ? "z or crane_tip_z" : column},
                                 {"horizon", horizon},
                                 {"samples_scored", count},
                                 {"lock_on", lock_on},
                                 {"smopa", std::sqrt(es / rms)},
                                 {"delayed", std::sqrt(ed / rms)},
                                 {"ar", std::sqrt(ea / rms)},
                                 {"modes_hz", smopa.frequencies()}};
  // The error figures beside the prediction: PRED.csv -> PRED.json.
  f.Commit();
  WriteOutputFile(json_path, result.dump(2) + "\n");
  return result;
}

}  // namespace ahc::app
