#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

#include "src/app/output.h"
#include "src/app/study.h"
#include "src/core/base/params.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sensing/predictor.h"

namespace ahc::app {

nlohmann::json PredictionStudy(const std::string& out_dir, bool plots) {
  namespace fs = std::filesystem;
  constexpr double kPi = std::numbers::pi;
  ParamSet set(SeaStateParams::Specs(), "sea.");
  for (auto [k, v] : std::vector<std::pair<const char*, const char*>>{
           {"kind", "irregular"}, {"hs", "2"}, {"tp", "8"}, {"gamma", "3.3"}, {"seed", "5"},
           {"ramp", "0"}}) {
    set.Set(k, v);
  }
  auto sea = std::make_shared<SeaState>(SeaStateParams::From(set));
  struct Case {
    const char* name;
    std::function<double(double)> heave;
    double duration;
  };
  const std::vector<Case> cases = {
      {"regular", [](double t) { return 0.2 * std::sin(2 * kPi * t / 8.0); }, 600},
      {"two_component",
       [](double t) {
         return 0.15 * std::sin(2 * kPi * t / 9.0) + 0.08 * std::sin(2 * kPi * t / 5.5 + 1.0);
       },
       600},
      {"jonswap", [sea](double t) { return sea->Heave(t).z; }, 1200},
  };
  MakeOutputFolder(out_dir);
  std::ostringstream csv;
  csv << "case,horizon,smopa,delayed,ar\n";
  nlohmann::json summary;
  for (const Case& c : cases) {
    for (int i = 1; i <= 15; ++i) {
      const double h = 0.1 * i;
      const PredictorScores s = ScorePredictors(c.heave, c.duration, h, 20.0, 0.005, 7, 120.0);
      csv << c.name << "," << h << "," << s.smopa << "," << s.delayed << "," << s.ar << "\n";
      if (i == 5) summary[c.name] = {{"smopa", s.smopa}, {"delayed", s.delayed}, {"ar", s.ar}};
    }
  }
  WriteOutputFile(fs::path(out_dir) / "prediction_horizon.csv", csv.str());
  std::vector<TraceRow> trace;
  ScorePredictors(cases[2].heave, 300, 0.5, 20.0, 0.005, 7, 120.0, &trace);
  std::ostringstream tr;
  tr << "t,true,measured,predicted,true_future\n";
  for (const TraceRow& r : trace) {
    if (r.t < 200 || r.t > 260) continue;
    tr << r.t << "," << r.truth << "," << r.measured << "," << r.predicted << ","
       << cases[2].heave(r.t + 0.5) << "\n";
  }
  WriteOutputFile(fs::path(out_dir) / "prediction_trace.csv", tr.str());
  if (plots) summary["plots"] = RunPlotScript("plot_prediction.py", {out_dir});
  WriteOutputFile(fs::path(out_dir) / "prediction.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace ahc::app
