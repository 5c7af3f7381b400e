#include "src/app/params_cmd.h"

#include "src/app/campaign.h"


#include <cstdlib>
#include <map>
#include <sstream>

#include "plugin/attributes.h"
#include "src/app/model.h"
#include "src/app/scenario.h"
#include "src/core/base/params.h"
#include "src/core/rope/winch.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/water.h"

namespace ahc::app {
namespace {

nlohmann::json Value(const ParamSet& set, const ParamSpec& spec) {
  if (spec.kind == ParamKind::kReal) return set.Real(spec.name);
  if (spec.kind == ParamKind::kInteger) return set.Integer(spec.name);
  return set.Text(spec.name);
}

std::string Range(const ParamSpec& spec) {
  switch (spec.kind) {
    case ParamKind::kReal:
    case ParamKind::kInteger:
      return std::string("[").append(FormatNumber(spec.min)).append(", ")
          .append(FormatNumber(spec.max)).append("]");
    case ParamKind::kChoice: {
      std::string c(spec.choices);
      for (auto& ch : c) if (ch == '|') ch = '/';
      return c;
    }
    case ParamKind::kText:
      return spec.unit.empty() ? "name/path" : "[x, y, z]";  // a vector key (mru.position)
  }
  return "";
}

}  // namespace

// An instance's name: its own, else that of the sensor or actuator it is declared in.
std::string InstanceName(const mjModel* m, int i) {
  if (const char* n = mj_id2name(m, mjOBJ_PLUGIN, i); n && *n) return n;
  for (int k = 0; k < m->nsensor; ++k) {
    const char* n = mj_id2name(m, mjOBJ_SENSOR, k);
    if (m->sensor_plugin[k] == i && n && *n) return n;
  }
  for (int k = 0; k < m->nactuator; ++k) {
    const char* n = mj_id2name(m, mjOBJ_ACTUATOR, k);
    if (m->actuator_plugin[k] == i && n && *n) return n;
  }
  return "plugin" + std::to_string(i);
}

nlohmann::json ResolvedParams(const std::string& model_path) {
  ModelPtr model = LoadModel(model_path);
  const mjModel* m = model.get();
  const auto all = plugin::AllPluginAttributes();
  nlohmann::json out = nlohmann::json::object();
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (!p) continue;
    for (const auto& pa : all) {
      if (pa.plugin != p->name) continue;
      nlohmann::json attributes = nlohmann::json::object();
      const std::map<std::string, double> derived = DerivedAttributes(m, i);
      for (const auto& table : pa.tables) {
        ParamSet set(table, std::string(pa.plugin) + " attribute ");
        for (const ParamSpec& spec : table) {
          const char* v = mj_getPluginConfig(m, i, std::string(spec.name).c_str());
          if (v && *v) set.Set(spec.name, v);
        }
        for (const ParamSpec& spec : table) {
          nlohmann::json e = {{"value", Value(set, spec)},
                              {"unit", std::string(spec.unit)},
                              {"default", DefaultText(spec)},
                              {"range", Range(spec)},
                              {"given", set.IsSet(spec.name)},
                              {"meaning", std::string(spec.meaning)}};
          if (spec.required && !set.IsSet(spec.name)) e["value"] = nullptr;
          // Given as 0 (or left out) and derived at load: the value the plugin uses.
          if (const auto d = derived.find(std::string(spec.name)); d != derived.end()) {
            e["value"] = d->second;
            e["derived"] = true;
          }
          attributes[std::string(spec.name)] = e;
        }
      }
      out[InstanceName(m, i)] = {{"plugin", std::string(pa.plugin)}, {"attributes", attributes}};
      nlohmann::json figures = nlohmann::json::object();
      for (const plugin::NamedQuantity& q : plugin::kDerivedQuantities) {
        if (const auto d = derived.find(q.name); d != derived.end()) {
          figures[q.name] = {{"value", d->second}, {"unit", q.unit}, {"meaning", q.meaning}};
        }
      }
      if (!figures.empty()) out[InstanceName(m, i)]["derived"] = figures;
    }
  }
  return out;
}

void Row(std::ostringstream& md, const std::string& name, const ParamSpec& s) {
  md << "| `" << name << "` | " << (s.unit.empty() ? "-" : std::string(s.unit)) << " | "
     << (DefaultText(s).empty() ? "\"\"" : DefaultText(s)) << " | " << Range(s) << " | "
     << s.meaning << " |\n";
}

std::string ScenarioTableMarkdown() {
  std::ostringstream md;
  md << "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const ParamSpec& s : ScenarioSpecs()) Row(md, std::string(s.name), s);
  for (const ParamSpec& s : SeaStateParams::Specs()) Row(md, "sea." + std::string(s.name), s);
  for (const ParamSpec& s : VesselMotionParams::Specs()) {
    Row(md, "vessel." + std::string(s.name), s);
  }
  for (const ParamSpec& s : WaterParams::Specs()) Row(md, "sea." + std::string(s.name), s);
  for (const ParamSpec& s : PayloadHydroParams::Specs()) {
    Row(md, "payload." + std::string(s.name), s);
  }
  for (const ParamSpec& s : ValidityParams::Specs()) Row(md, "monitor." + std::string(s.name), s);
  for (const ParamSpec& s : WireRopeParams::Specs()) Row(md, "rope." + std::string(s.name), s);
  for (const ParamSpec& s : WinchParams::Specs()) Row(md, "winch." + std::string(s.name), s);
  return md.str();
}

std::string CampaignTableMarkdown() {
  std::ostringstream md;
  md << "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const ParamSpec& s : CampaignSpecs()) Row(md, std::string(s.name), s);
  return md.str();
}

std::string AttributeTablesMarkdown() {
  std::ostringstream md;
  for (const auto& pa : plugin::AllPluginAttributes()) {
    md << "### `" << pa.plugin << "`: " << pa.summary << "\n\n";
    if (pa.tables.empty()) {
      md << "No attributes.\n\n";
      continue;
    }
    md << "| attribute | unit | default | range | meaning |\n";
    md << "|---|---|---|---|---|\n";
    for (const auto& table : pa.tables) {
      for (const ParamSpec& s : table) Row(md, std::string(s.name), s);
    }
    md << "\n";
    if (pa.plugin == "ahc.cylinder_sensor") {
      md << "Its output, in this order (one column each in `timeseries.csv`):\n\n";
      md << "| # | quantity | unit | meaning |\n|---|---|---|---|\n";
      for (int i = 0; i < plugin::kCylinderQuantityCount; ++i) {
        const plugin::QuantitySpec& q = plugin::kCylinderQuantities[i];
        md << "| " << i << " | `" << q.name << "` | " << q.unit << " | " << q.meaning << " |\n";
      }
      md << "\n";
    }
  }
  return md.str();
}

}  // namespace ahc::app
