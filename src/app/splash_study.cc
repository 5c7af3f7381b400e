// `ahc study splash-zone`: lifts through the splash zone in irregular seas, simulated beside
// the DNV-RP-H103 hand calculation.
#include "src/app/splash_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/app/model.h"
#include "src/app/monitor.h"
#include "src/app/output.h"
#include "src/app/roles.h"
#include "src/app/study.h"
#include "src/core/base/params.h"
#include "src/core/rope/fatigue.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/sea_state.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
constexpr double kEngage = 20;  // the sea ramps in (10 s) and the controller settles first
constexpr double kAfter = 10;   // held at the stop this long

std::string Deep() { return ModelFile("deep_scene.xml"); }

struct Case {
  double hs;
  bool on;
  int seed;
};

struct Outcome {
  double tension_max = -INFINITY, tension_min = INFINITY;
  int slack = 0, snaps = 0;
  double snap_max = 0;
  // The first seed's series, every 10 ms from kEngage - 5 s.
  std::vector<std::array<double, 6>> series;
};

std::vector<PluginOverride> Overrides(const SplashOptions& o, const Case& c, double length,
                                      double stop) {
  std::vector<PluginOverride> v = {
      {"ahc.vessel", {{"kind", "irregular"}, {"hs", FormatNumber(c.hs)},
                      {"tp", FormatNumber(o.tp)}, {"seed", std::to_string(c.seed)},
                      {"ramp", "10"}}},
      {"ahc.controller", {{"kind", c.on ? "vs" : "off"}}},
      {"ahc.rope", {{"segments", std::to_string(o.segments)}}},
      {kRopeLengthOverride, {{"length", FormatNumber(length)}}}};
  if (stop > 0) {
    v.push_back({"ahc.winch", {{"speed", FormatNumber(o.speed)}, {"start", FormatNumber(kEngage)},
                               {"stop_length", FormatNumber(stop)}}});
  }
  return v;
}

// The paid-out length that hangs the payload's bottom `clearance` above mean sea level (in air
// the stretch is a centimetre: two corrections on the compiled model).
double StartLength(const SplashOptions& o, double height) {
  const Case still{1, false, 1};
  double length = 13;
  for (int i = 0; i < 3; ++i) {
    ModelPtr model = LoadModel(Deep(), Overrides(o, still, length, 0));
    const int body = mj_name2id(model.get(), mjOBJ_BODY, "payload");
    const double bottom = model->body_pos[3 * body + 2] - 0.5 * height;
    length += bottom - o.start_clearance;
  }
  return length;
}

Outcome RunCase(const SplashOptions& o, const Case& c, double start, double stop) {
  ModelPtr model = LoadModel(Deep(), Overrides(o, c, start, stop));
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  if (!data) FailConfig("ahc study splash-zone: mj_makeData failed");
  mjData* d = data.get();
  const int hook = FindColumn(m, "payload_tension").adr, top = FindColumn(m, "cable_tension").adr;
  const int st = FindColumn(m, "static_tension").adr, sub = FindColumn(m, "submerged").adr;
  const int slam = FindColumn(m, "slam_force").adr, eta = FindColumn(m, "water_elevation").adr;
  if (hook < 0 || st < 0) FailConfig("ahc study splash-zone: the scene lacks the rope or water sensor");
  const double t_end = kEngage + (stop - start) / o.speed + 3 + kAfter;
  SnapCounter snaps;
  Outcome out;
  const long every = std::lround(0.01 / m->opt.timestep);
  long k = 0;
  mj_forward(m, d);
  Monitor monitor(m, ValidityParams{});
  while (d->time < t_end) {
    MonitoredStep(m, d, &monitor);  // a state the scene cannot be in ends the study, exit 3
    const double t = d->sensordata[hook];
    out.tension_max = std::max(out.tension_max, t);
    out.tension_min = std::min(out.tension_min, t);
    snaps.Add(t, d->sensordata[st]);
    if (c.seed == 1 && ++k % every == 0 && d->time >= kEngage - 5) {
      out.series.push_back({d->time, t, d->sensordata[top], d->sensordata[sub], d->sensordata[slam],
                            d->sensordata[eta]});
    }
  }
  snaps.Finish();
  out.slack = snaps.slack_events();
  out.snaps = static_cast<int>(snaps.snap_peaks().size());
  for (double p : snaps.snap_peaks()) out.snap_max = std::max(out.snap_max, p);
  return out;
}

// 2 sigma of the crane-tip heave velocity and acceleration of the sea state (the significant
// single amplitudes), from its heave components.
void CraneTip(const SeaState& sea, double* v, double* a) {
  double sv = 0, sa = 0;
  for (const WaveComponent& c : sea.components()) {
    const double w = c.omega, h = c.heave_amplitude;
    sv += 0.5 * (w * h) * (w * h);
    sa += 0.5 * (w * w * h) * (w * w * h);
  }
  *v = 2 * std::sqrt(sv);
  *a = 2 * std::sqrt(sa);
}

}  // namespace

nlohmann::json SplashZoneStudy(const std::string& out_dir, const SplashOptions& o, bool plots) {
  if (o.hs.empty() || !(o.speed > 0) || o.seeds < 1) {
    FailConfig("ahc study splash-zone: needs at least one Hs, speed > 0 and seeds >= 1");
  }
  // The scene's payload and water, and its vessel's sea at each Hs, for the hand calculation.
  ModelPtr probe = LoadModel(Deep(), Overrides(o, {o.hs[0], false, 1}, 13, 0));
  const mjModel* pm = probe.get();
  const SceneWater water = ReadSceneWater(pm);
  if (!water.present || water.payload_body < 0) {
    FailConfig("ahc study splash-zone: models/deep_scene.xml has no ahc.water with a payload");
  }
  const double mass = pm->body_mass[water.payload_body];
  const double g = mju_norm3(pm->opt.gravity);
  int vessel = -1;
  for (int i = 0; i < pm->nplugin && vessel < 0; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(pm->plugin[i]);
    if (p && std::string(p->name) == "ahc.vessel") vessel = i;
  }
  const double start = StartLength(o, water.payload.height);
  const double travel = o.start_clearance + water.payload.height + o.end_depth;
  const double stop = start + travel;

  std::vector<Case> cases;
  for (double hs : o.hs) {
    for (bool on : {true, false}) {
      for (int s = 1; s <= o.seeds; ++s) cases.push_back({hs, on, s});
    }
  }
  std::vector<Outcome> outcomes(cases.size());
  // The runs are independent (one model and data each): two at a time.
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  std::vector<std::string> errors(threads);
  for (unsigned w = 0; w < threads; ++w) {
    pool.emplace_back([&, w] {
      try {
        for (size_t i = w; i < cases.size(); i += threads) {
          outcomes[i] = RunCase(o, cases[i], start, stop);
        }
      } catch (const std::exception& e) {
        errors[w] = e.what();
      }
    });
  }
  for (auto& t : pool) t.join();
  for (const std::string& e : errors) {
    if (!e.empty()) FailConfig(e);
  }

  MakeOutputFolder(out_dir);
  const fs::path csv_path = fs::path(out_dir) / "splash_zone.csv";
  std::ostringstream csv;
  csv << "hs,compensation,seeds,tension_max,tension_min,slack_events,snap_events,"
         "snap_tension_max,dnv_tension_max,dnv_tension_min,dnv_slack\n";
  nlohmann::json rows = nlohmann::json::array();
  for (double hs : o.hs) {
    SeaStateParams sp = SeaStateParams::From(
        plugin::ReadConfig(pm, vessel, SeaStateParams::Specs(), "ahc.vessel"));
    sp.kind = SeaStateParams::Kind::kIrregular;
    sp.hs = hs;
    sp.tp = o.tp;
    const SeaState sea(sp);
    for (bool on : {true, false}) {
      Outcome sum;
      for (size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].hs != hs || cases[i].on != on) continue;
        const Outcome& r = outcomes[i];
        sum.tension_max = std::max(sum.tension_max, r.tension_max);
        sum.tension_min = std::min(sum.tension_min, r.tension_min);
        sum.slack += r.slack;
        sum.snaps += r.snaps;
        sum.snap_max = std::max(sum.snap_max, r.snap_max);
        if (!r.series.empty()) {
          char name[64];
          std::snprintf(name, sizeof(name), "splash_hs%g_%s.csv", hs, on ? "on" : "off");
          OutputFile ts(fs::path(out_dir) / name);
          ts.Write("time,payload_tension,cable_tension,submerged,slam_force,water_elevation\n");
          for (const auto& row : r.series) {
            ts.Printf("%.3f,%.9g,%.9g,%.6g,%.9g,%.6g\n", row[0], row[1], row[2], row[3], row[4],
                      row[5]);
          }
          ts.Commit();
        }
      }
      SplashInputs in;
      in.mass = mass;
      in.rho = water.water.density;
      in.g = g;
      in.payload = water.payload;
      in.zeta_a = 0.9 * hs;
      in.tz = o.tp * JonswapTzOverTp(sp.gamma);
      in.lowering_speed = o.speed;
      // Compensated: the crane tip held still (the ideal AHC), as the hand calculation has it.
      if (!on) CraneTip(sea, &in.crane_tip_velocity, &in.crane_tip_acceleration);
      const SplashEstimate e = DnvSplashZone(in);
      char line[512];
      std::snprintf(line, sizeof(line), "%g,%s,%d,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g,%d\n", hs,
                    on ? "on" : "off", o.seeds, sum.tension_max, sum.tension_min, sum.slack,
                    sum.snaps, sum.snap_max, e.tension_max, e.tension_min, e.slack ? 1 : 0);
      csv << line;
      rows.push_back({{"hs", hs}, {"compensation", on ? "on" : "off"},
                      {"tension_max", sum.tension_max}, {"tension_min", sum.tension_min},
                      {"slack_events", sum.slack}, {"snap_events", sum.snaps},
                      {"dnv_tension_max", e.tension_max}, {"dnv_tension_min", e.tension_min},
                      {"dnv_slamming", e.slam}, {"dnv_drag", e.drag},
                      {"dnv_mass_force", e.mass_force},
                      {"dnv_varying_buoyancy", e.varying_buoyancy}, {"dnv_hydro", e.hydro},
                      {"dnv_crane_tip_velocity", in.crane_tip_velocity},
                      {"dnv_crane_tip_acceleration", in.crane_tip_acceleration}});
    }
  }
  WriteOutputFile(csv_path, csv.str());
  nlohmann::json s;
  s["rows"] = rows;
  s["tp"] = o.tp;
  s["speed"] = o.speed;
  s["seeds"] = o.seeds;
  s["start_length"] = start;
  s["stop_length"] = stop;
  s["static_air"] = mass * g;
  s["static_water"] = water.WeightIn(mass, g, -10);
  s["payload_mass"] = mass;
  s["added_mass"] = water.payload.FullAddedMass(water.water.density);
  WriteOutputFile(fs::path(out_dir) / "splash_zone.json", s.dump(2) + "\n");
  if (plots) {
    std::string hs_list;
    for (double hs : o.hs) hs_list += (hs_list.empty() ? "" : ",") + FormatNumber(hs);
    s["plots"] = RunPlotScript("plot_splash_zone.py",
                               {csv_path.string(), out_dir, hs_list, FormatNumber(mass * g),
                                FormatNumber(water.WeightIn(mass, g, -10))});
  }
  return s;
}

}  // namespace ahc::app
