// `ahc params`: resolved plugin parameters of a model, and the generated key tables.
#ifndef AHC_APP_PARAMS_CMD_H_
#define AHC_APP_PARAMS_CMD_H_

#include <string>

#include <nlohmann/json.hpp>

namespace ahc::app {

// {name: {value, unit, plugin, instance}} for every attribute of every ahc.* plugin instance in
// the model, defaults filled in. Names shared by two instances become "instance/name".
nlohmann::json ResolvedParams(const std::string& model_path);

// Markdown attribute tables (attribute | unit | default | range | meaning), one per plugin.
std::string AttributeTablesMarkdown();
// Markdown table of the scenario keys (key | unit | default | range | meaning).
std::string ScenarioTableMarkdown();
// The campaign file's keys (docs/campaigns.md).
std::string CampaignTableMarkdown();

}  // namespace ahc::app

#endif  // AHC_APP_PARAMS_CMD_H_
