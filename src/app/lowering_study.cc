// `ahc study lowering`: lowering the payload from near the surface to depth through the rope's
// axial resonance, with compensation on and off (models/deep_scene.xml).
#include "src/app/lowering_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/app/model.h"
#include "src/app/monitor.h"
#include "src/app/output.h"
#include "src/app/roles.h"
#include "src/app/study.h"
#include "src/core/base/params.h"
#include "src/core/rope/wire_rope.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kEngage = 20;  // the sea ramps in and the controller engages before the winch

std::string Deep() { return ModelFile("deep_scene.xml"); }

std::vector<PluginOverride> Overrides(const LoweringOptions& o, double length, const char* kind,
                                      double amplitude, bool winch) {
  std::vector<PluginOverride> v = {
      {"ahc.vessel", {{"kind", "regular"}, {"amplitude", FormatNumber(amplitude)},
                      {"period", FormatNumber(o.sea_period)}, {"ramp", "10"}}},
      {"ahc.controller", {{"kind", kind}}},
      {"ahc.rope", {{"segments", std::to_string(o.segments)}}},
      {kRopeLengthOverride, {{"length", FormatNumber(length)}}}};
  if (winch) {
    v.push_back({"ahc.winch", {{"speed", FormatNumber(o.speed)}, {"start", FormatNumber(kEngage)},
                               {"stop_length", FormatNumber(o.end_length)}}});
  }
  return v;
}

struct Bin {
  double t_max = -INFINITY, t_min = INFINITY;
  // Least-squares line of payload z against time (the descent), for the residual heave.
  double n = 0, st = 0, sz = 0, stt = 0, stz = 0, szz = 0;
  void Add(double t, double z) {
    n += 1;
    st += t;
    sz += z;
    stt += t * t;
    stz += t * z;
    szz += z * z;
  }
  double ResidualRms() const {
    if (n < 3) return NAN;
    const double vt = stt - st * st / n, vz = szz - sz * sz / n, c = stz - st * sz / n;
    return std::sqrt(std::max(0.0, (vz - (vt > 0 ? c * c / vt : 0)) / n));
  }
};

// One lowering run: per length bin, the top tension's extremes and the payload's heave about
// its descent.
std::vector<Bin> Lower(const LoweringOptions& o, const char* kind, int bins) {
  ModelPtr model = LoadModel(Deep(), Overrides(o, o.start_length, kind, o.sea_amplitude, true));
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  if (!data) FailConfig("ahc study lowering: mj_makeData failed");
  mjData* d = data.get();
  const int paid = FindColumn(m, "paid_out").adr, top = FindColumn(m, "cable_tension").adr;
  const int z = FindColumn(m, "payload_z").adr;
  std::vector<Bin> out(bins);
  const double t_end = kEngage + 10 + (o.end_length - o.start_length) / o.speed * 1.2 + 30;
  Monitor monitor(m, ValidityParams{});
  while (d->time < t_end) {
    MonitoredStep(m, d, &monitor);
    if (d->time < kEngage) continue;
    const double l = d->sensordata[paid];
    const int b = static_cast<int>((l - o.start_length) / o.bin);
    if (b < 0 || b >= bins) continue;
    out[b].t_max = std::max(out[b].t_max, d->sensordata[top]);
    out[b].t_min = std::min(out[b].t_min, d->sensordata[top]);
    // About the descent: the payload's height plus the rope paid out since the start (the
    // slowly changing static stretch is left to the per-bin line).
    out[b].Add(d->time, d->sensordata[z] + l - o.start_length);
    if (l >= o.end_length) break;
  }
  return out;
}

// The payload's free axial period at `length`: kicked in still water, cylinder held (kind off),
// from its upward zero crossings.
double KickPeriod(const LoweringOptions& o, double length) {
  ModelPtr model = LoadModel(Deep(), Overrides(o, length, "off", 0.0, false));
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_forward(m, d);
  const int z = FindColumn(m, "payload_z").adr;
  const int body = mj_name2id(m, mjOBJ_BODY, "payload");
  if (body < 0 || m->body_dofnum[body] < 3) FailConfig("ahc study lowering: no free payload body");
  const double z0 = d->sensordata[z];
  d->qvel[m->body_dofadr[body] + 2] = 0.05;
  std::vector<double> up;
  double prev = 0;
  Monitor monitor(m, ValidityParams{});
  while (d->time < 60 && up.size() < 8) {
    MonitoredStep(m, d, &monitor);
    const double dz = d->sensordata[z] - z0;
    if (prev < 0 && dz >= 0) up.push_back(d->time - m->opt.timestep * dz / (dz - prev));
    prev = dz;
  }
  return up.size() < 3 ? NAN : (up.back() - up.front()) / (up.size() - 1);
}

}  // namespace

nlohmann::json LoweringStudy(const std::string& out_dir, const LoweringOptions& o, bool plots) {
  if (!(o.end_length > o.start_length) || !(o.speed > 0) || !(o.bin > 0)) {
    FailConfig("ahc study lowering: needs end length > start length, speed > 0 and bin > 0 (got " +
               FormatNumber(o.start_length) + ", " + FormatNumber(o.end_length) + ", " +
               FormatNumber(o.speed) + ", " + FormatNumber(o.bin) + ")");
  }
  const int bins = static_cast<int>(std::ceil((o.end_length - o.start_length) / o.bin));
  // The rope and payload as the scene has them, for the analytic period.
  ModelPtr model = LoadModel(Deep(), Overrides(o, o.start_length, "off", 0.0, false));
  const mjModel* m = model.get();
  int rope = -1;
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (p && std::string(p->name) == "ahc.rope") rope = i;
  }
  const WireRopeParams rp =
      WireRopeParams::From(plugin::ReadConfig(m, rope, WireRopeParams::Specs(), "ahc.rope"));
  const int payload = mj_name2id(m, mjOBJ_BODY, "payload");
  const double mass = m->body_subtreemass[payload];
  // In water the payload's added mass moves with it, and the weights are in water.
  const SceneWater water = ReadSceneWater(m);
  const double moving = mass + water.AddedMassAt(m->body_pos[3 * payload + 2]);
  const double rope_weight =  // per length [N/m]
      rp.mass_per_length * 9.81 -
      (water.present ? RopeWater::In(water.water.density, 9.81, rp.mass_per_length).buoyancy : 0);
  // The in-air part over the sheaves holds the top elastically: EA / its length.
  const ParamSet map = plugin::ReadConfig(m, rope, plugin::kRopeMapping, "ahc.rope");
  DataPtr ref(mj_makeData(m));
  mj_forward(m, ref.get());
  const double air = ref->ten_length[mj_name2id(m, mjOBJ_TENDON, map.Text("tendon").c_str())];
  const double weight = water.WeightIn(mass, 9.81, m->body_pos[3 * payload + 2]);
  const std::vector<Bin> on = Lower(o, "vs", bins), off = Lower(o, "off", bins);

  MakeOutputFolder(out_dir);
  const fs::path csv_path = fs::path(out_dir) / "lowering.csv";
  std::ostringstream csv;
  csv << "rope_length,natural_period_sim,natural_period_analytic,tension_max_on,tension_min_on,"
         "tension_max_off,tension_min_off,payload_heave_rms_on,payload_heave_rms_off,"
         "natural_period_fixed_top\n";
  nlohmann::json rows = nlohmann::json::array();
  double worst_period = 0, resonance = NAN, peak_on = 0, peak_off = 0, min_on = INFINITY,
         min_off = INFINITY;
  for (int b = 0; b < bins; ++b) {
    const double l = o.start_length + (b + 0.5) * o.bin;
    const double sim = KickPeriod(o, l);
    const double analytic =
        2 * kPi / RopeFundamentalElasticTop(rp.ea, rp.mass_per_length, l, moving, rp.ea / air);
    const double fixed_top = 2 * kPi / RopeFundamental(rp.ea, rp.mass_per_length, l, moving);
    worst_period = std::max(worst_period, std::abs(sim / analytic - 1));
    if (std::isnan(resonance) && analytic >= o.sea_period) resonance = l;
    peak_on = std::max(peak_on, on[b].t_max);
    peak_off = std::max(peak_off, off[b].t_max);
    min_on = std::min(min_on, on[b].t_min);
    min_off = std::min(min_off, off[b].t_min);
    char line[512];
    std::snprintf(line, sizeof(line), "%.6g,%.6g,%.6g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g\n", l,
                  sim, analytic, on[b].t_max, on[b].t_min, off[b].t_max, off[b].t_min,
                  on[b].ResidualRms(), off[b].ResidualRms(), fixed_top);
    csv << line;
  }
  WriteOutputFile(csv_path, csv.str());
  nlohmann::json s;
  s["rope_lengths"] = {o.start_length, o.end_length};
  s["speed"] = o.speed;
  s["sea_period"] = o.sea_period;
  s["sea_amplitude"] = o.sea_amplitude;
  s["segments"] = o.segments;
  s["resonance_length_analytic"] =
      std::isnan(resonance) ? nlohmann::json() : nlohmann::json(resonance);
  s["natural_period_worst_relative_error"] = worst_period;
  s["in_air_length"] = air;
  s["tension_max_on"] = peak_on;
  s["tension_max_off"] = peak_off;
  s["tension_min_on"] = min_on;
  s["tension_min_off"] = min_off;
  s["mbl"] = rp.mbl;
  s["slack_fraction"] = 0.1;  // the slack line: 0.1 x the static top tension at each length
  s["static_top_tension_end"] = weight + rope_weight * o.end_length;
  s["payload_added_mass"] = moving - mass;
  WriteOutputFile(fs::path(out_dir) / "lowering.json", s.dump(2) + "\n");
  if (plots) {
    s["plots"] = RunPlotScript("plot_lowering.py",
                               {csv_path.string(), out_dir, FormatNumber(rp.mbl),
                                FormatNumber(weight), FormatNumber(rope_weight),
                                FormatNumber(o.sea_period), FormatNumber(moving),
                                FormatNumber(rp.ea)});
  }
  return s;
}

}  // namespace ahc::app
