// `ahc predict`: SMOPA on a measured heave record, with the two baselines' errors.
#ifndef AHC_APP_PREDICT_CMD_H_
#define AHC_APP_PREDICT_CMD_H_

#include <string>

#include <nlohmann/json.hpp>

namespace ahc::app {

// Reads INPUT (t,z, uniformly sampled), writes OUT (t,z_pred: the row at t predicts z(t+H) from
// samples up to t). Returns relative RMS errors (to the RMS of z) of SMOPA, the delayed
// measurement and AR(40) against the record's own z(t+H), after a 2-minute lock-on (or the first
// fifth of a shorter record). Throws ConfigError on bad input.
// `column`: the signal to predict ("": z of a t,z record, or crane_tip_z of a run's
// timeseries.csv); the error figures are returned and written beside `out` (.json).
nlohmann::json Predict(const std::string& input, double horizon, const std::string& out,
                       const std::string& column = "");

}  // namespace ahc::app

#endif  // AHC_APP_PREDICT_CMD_H_
