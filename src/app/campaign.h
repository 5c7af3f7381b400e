// `ahc campaign CAMPAIGN.yaml --out DIR`: sweeps of scenario keys, each case run by the case
// engine (case.h), scored against named criteria. The campaign file:
//   base:     a scenario file, or a mapping of scenario keys (its `scenario` key names a file the
//             others override);
//   sweep:    grid {key: [values]} (Cartesian product), list [{key: value}] (explicit cases),
//             random {count, seed, ranges: {key: [lo, hi]}}; the parts given combine as a product,
//             grid x list x random;
//   criteria: {name: "metric <= limit"} with <=, <, >=, >, ==, != on a metrics.json number;
//   keep:     {cases: [ids] | all, frames: false}: run folders of chosen cases (DIR/runs/NNNNN);
//   plot:     {x, y, metric}: the operability plot's axes (swept keys) and the heat map's metric.
// DIR holds plan.json (the cases), cases/NNNNN.json (one record per finished case: resume skips
// them), campaign.csv, campaign.json and the plots. Every column of campaign.csv but wall_time is
// a function of the campaign alone: bit-identical for any --jobs, engine or resume.
#ifndef AHC_APP_CAMPAIGN_H_
#define AHC_APP_CAMPAIGN_H_

#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/app/scenario.h"
#include "src/core/base/params.h"

namespace ahc::app {

// The campaign file's scalar keys, declared once (docs/campaigns.md table: ahc params --campaign-markdown).
std::span<const ParamSpec> CampaignSpecs();

struct Criterion {
  enum class Op { kLe, kLt, kGe, kGt, kEq, kNe };
  std::string name, metric, text;
  Op op = Op::kLe;
  double limit = 0;
  bool Holds(double v) const;
  // Relative margin: >= 0 where the criterion holds (< 0 where it fails); the least governs.
  // A zero limit that holds gives +inf.
  double Margin(double v) const;
};
// "metric op number", strictly: the metric a metrics.json key, nothing after the number.
Criterion ParseCriterion(const std::string& name, const std::string& text);

using CaseKeys = std::vector<std::pair<std::string, std::string>>;  // (scenario key, value text)

struct Campaign {
  std::string path;
  std::string base_text, base_dir;     // the base scenario's YAML and its folder
  std::string base_file;               // "" for inline keys only
  std::vector<std::string> base_sets;  // inline base keys, "key=value"
  std::vector<std::string> swept;      // the swept keys, in column order
  std::vector<CaseKeys> cases;
  std::vector<Criterion> criteria;
  std::vector<bool> keep;  // per case: write its run folder
  bool keep_frames = false;
  std::string plot_x, plot_y, plot_metric;
};

Campaign LoadCampaign(const std::string& path);
// Same, from YAML text; paths resolve against dir.
Campaign ParseCampaign(const std::string& yaml_text, const std::string& dir);

// Case i's scenario: the base, then its keys. Throws ConfigError.
Scenario CaseScenario(const Campaign& c, size_t i);

struct CampaignOptions {
  int jobs = 1;
  std::string engine = "local";  // local | ray
  std::string address;           // Ray cluster ("": a local one)
  bool progress = true;
  bool plots = true;
};

// Validates every case (a refusal names the case and the key, before any case runs or DIR is
// touched), runs the cases DIR has no record of, and writes campaign.csv, campaign.json and the
// plots. Returns campaign.json's content.
nlohmann::json RunCampaign(const Campaign& c, const std::string& out_dir,
                           const CampaignOptions& options);

// The Ray engine's worker side: one case from its pack (what the driver ships: the base
// scenario's text, the keys, the model and the sea record) to its record, as RunCampaign
// writes it into cases/NNNNN.json.
nlohmann::json RunCasePack(const nlohmann::json& pack);

}  // namespace ahc::app

#endif  // AHC_APP_CAMPAIGN_H_
