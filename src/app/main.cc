// ahc: the command line. `ahc --help` lists the commands.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include "src/app/bench_cmd.h"
#include "src/app/campaign.h"
#include "src/app/lowering_study.h"
#include "src/app/model.h"
#include "src/app/output.h"
#include "src/app/params_cmd.h"
#include "src/app/predict_cmd.h"
#include "src/app/roles.h"
#include "src/app/runner.h"
#include "src/app/scenario.h"
#include "src/app/splash_study.h"
#include "src/app/study.h"
#include "src/app/version.h"
#include "src/core/base/params.h"


namespace {

int Run(const std::string& scenario_path, const std::string& out,
        const std::vector<std::string>& sets, bool no_render, bool no_report,
        const std::string& command_line) {
  const ahc::app::Scenario s = ahc::app::LoadScenario(scenario_path, sets);
  ahc::app::RunOptions options;
  options.render = !no_render;
  options.report = !no_report;
  options.progress = true;
  options.command_line = command_line;
  const ahc::app::RunResult r = ahc::app::RunScenario(s, out, options);
  const auto& j = r.metrics;
  auto num = [&](const char* key, double scale, const char* fmt) {
    if (j[key].is_null()) return std::string("n/a");
    char buf[64];
    std::snprintf(buf, sizeof(buf), fmt, j[key].get<double>() * scale);
    return std::string(buf);
  };
  std::printf("scenario        %s\n", scenario_path.c_str());
  std::error_code ec;
  const bool video = std::filesystem::exists(std::filesystem::path(out) / "run.mp4", ec);
  const bool report = std::filesystem::exists(std::filesystem::path(out) / "report.html", ec);
  std::printf("output          %s (timeseries.csv, columns.json, metrics.json, "
              "scenario.resolved.yaml, model.xml%s%s%s)\n", out.c_str(),
              r.frames ? ", frames/" : "", video ? ", run.mp4" : "", report ? ", report.html" : "");
  std::printf("simulated       %s s in %s s wall (%s x real time)\n",
              num("sim_time", 1, "%.1f").c_str(), num("wall_time", 1, "%.1f").c_str(),
              num("realtime_factor", 1, "%.1f").c_str());
  std::printf("vessel heave    rms %s mm\n", num("vessel_heave_rms", 1e3, "%.1f").c_str());
  std::printf("payload heave   rms %s mm, peak %s mm\n",
              num("payload_heave_rms", 1e3, "%.1f").c_str(),
              num("payload_heave_peak", 1e3, "%.1f").c_str());
  std::printf("heave reduction %s %%\n", num("heave_reduction", 100, "%.1f").c_str());
  if (!j["payload_swing_max"].is_null()) {
    std::printf("payload swing   max %s mm from below the sheave, rms %s mm\n",
                num("payload_swing_max", 1e3, "%.1f").c_str(),
                num("payload_swing_rms", 1e3, "%.1f").c_str());
  }
  if (!j["payload_impacts"].is_null()) {
    std::printf("payload impacts %s on the vessel, %s s in contact, force max %s kN\n",
                j["payload_impacts"].dump().c_str(), num("payload_contact_time", 1, "%.2f").c_str(),
                num("payload_contact_force_max", 1e-3, "%.1f").c_str());
  }
  std::printf("cable tension   min %s / mean %s / max %s kN, static %s kN, DAF %s\n",
              num("cable_tension_min", 1e-3, "%.1f").c_str(),
              num("cable_tension_mean", 1e-3, "%.1f").c_str(),
              num("cable_tension_max", 1e-3, "%.1f").c_str(),
              num("cable_tension_static", 1e-3, "%.1f").c_str(),
              num("dynamic_amplification", 1, "%.3f").c_str());
  std::printf("end-stop hits   %s, slack events %s, frames %d\n",
              j["endstop_hits"].is_null() ? "n/a" : j["endstop_hits"].dump().c_str(),
              j["slack_events"].is_null() ? "n/a" : j["slack_events"].dump().c_str(), r.frames);
  return 0;
}

int View(const std::string& model) {
  // MuJoCo's passive viewer with the live figures and keys of python/ahc_mujoco/viewer.py, the
  // plugins loaded once (a no-op where `import mujoco` has loaded them already).
  const std::string lib = ahc::app::PluginLibraryPath();
  setenv("AHC_PLUGIN_LIB", lib.c_str(), 1);
  const std::string python = ahc::app::PythonPath();
  const std::string package = ahc::app::DataDir() + "/python";
  const char* script =
      "import sys\n"
      "sys.path.insert(0, sys.argv[1])\n"
      "from ahc_mujoco import viewer\n"
      "sys.exit(viewer.main(sys.argv[2:]))\n";
  execlp(python.c_str(), python.c_str(), "-c", script, package.c_str(), model.c_str(),
         static_cast<char*>(nullptr));
  std::fprintf(stderr, "ahc view: cannot start %s (set AHC_PYTHON)\n", python.c_str());
  return 1;
}

// Each command: its options, added to the app, and what it does.
struct RunCommand {
  std::string scenario, out;
  std::vector<std::string> sets;
  bool no_render = false, no_report = false;
  std::string command_line;  // as typed, for the run's provenance
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("run", "run a scenario headless");
    cmd->add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", out, "output folder")->required();
    cmd->add_option("--set", sets, "override a scenario key: key=value (repeatable)");
    cmd->add_flag("--no-render", no_render, "skip frames and video");
    cmd->add_flag("--no-report", no_report, "skip report.html (figures, metrics, provenance)");
  }
  int Exec() const { return Run(scenario, out, sets, no_render, no_report, command_line); }
};

struct ParamsCommand {
  std::string model;
  bool markdown = false, scenario_markdown = false, campaign_markdown = false, columns = false;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("params", "print every resolved plugin parameter as JSON");
    cmd->add_option("model", model, "MJCF model");
    cmd->add_flag("--columns", columns, "print the model's logged columns instead (name, unit, "
                                        "meaning, sensordata address, role: as columns.json)");
    cmd->add_flag("--markdown", markdown, "print the attribute tables of every plugin instead");
    cmd->add_flag("--scenario-markdown", scenario_markdown, "print the scenario key table");
    cmd->add_flag("--campaign-markdown", campaign_markdown, "print the campaign key table");
  }
  int Exec() const {
    if (campaign_markdown) {
      std::cout << ahc::app::CampaignTableMarkdown();
    } else if (scenario_markdown) {
      std::cout << ahc::app::ScenarioTableMarkdown();
    } else if (markdown) {
      std::cout << ahc::app::AttributeTablesMarkdown();
    } else {
      if (model.empty()) throw ahc::ConfigError("ahc params: give MODEL.xml (or --markdown)");
      if (columns) {
        ahc::app::ModelPtr m = ahc::app::LoadModel(model);
        std::cout << ahc::app::ColumnsJson(m.get(), ahc::app::Columns(m.get())).dump(2) << "\n";
      } else {
        std::cout << ahc::app::ResolvedParams(model).dump(2) << "\n";
      }
    }
    return 0;
  }
};

struct ViewCommand {
  std::string model;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("view", "open MuJoCo's interactive viewer with the plugin");
    cmd->add_option("model", model, "MJCF model")->required()->check(CLI::ExistingFile);
  }
  int Exec() const { return View(model); }
};

struct BenchCommand {
  ahc::app::BenchOptions options;
  bool json = false, no_demo = false;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("bench", "the cost of a step (bare MuJoCo, the scene, JONSWAP, MRU), "
                                      "of a frame, and of the demo end to end; prints figures");
    cmd->add_flag("--json", json, "print the figures as one JSON object on stdout");
    cmd->add_flag("--no-demo", no_demo, "skip the demo scenario's end-to-end run (~40 s)");
    cmd->add_option("--rounds", options.rounds, "interleaved rounds of the step figures")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--steps", options.steps, "steps per round and kind")
        ->check(CLI::Range(100, 10000000));
  }
  int Exec() {
    options.demo = !no_demo;
    options.progress = !json;  // the JSON is for machines: stdout alone, nothing on stderr
    const nlohmann::json j = ahc::app::RunBench(options);
    if (json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s", ahc::app::FormatBench(j).c_str());
    }
    return 0;
  }
};

struct StudyCommand {
  std::string out, name, input;
  bool no_plots = false;
  ahc::app::IdealOptions ideal;
  ahc::app::LoweringOptions lowering;
  ahc::app::SplashOptions splash;
  double speed = NAN;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand(
        "study", "studies: double-integrator (paper section III), prediction (section II-B), "
                 "ideal (the offline constrained optimum of a heave record), lowering (the "
                 "payload lowered through the rope's axial resonance, compensation on and off), "
                 "splash-zone (lifts through the surface in irregular seas beside DNV-RP-H103)");
    cmd->add_option("name", name, "study name")
        ->required()->check(CLI::IsMember(
            {"double-integrator", "prediction", "ideal", "lowering", "splash-zone"}));
    cmd->add_option("--out", out, "output folder")->required();
    cmd->add_flag("--no-plots", no_plots, "skip the PNG plots");
    cmd->add_option("--input", input, "ideal: t,z CSV or a run's timeseries.csv");
    cmd->add_option("--settle", ideal.settle, "ideal: reduction over t >= settle [s]")
        ->capture_default_str();
    cmd->add_option("--dt", ideal.dt, "ideal: sample interval [s]")->capture_default_str();
    cmd->add_option("--position-bound", ideal.position_bound, "ideal: |x| bound [m]")
        ->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("--velocity-bound", ideal.velocity_bound, "ideal: |v| bound [m/s]")
        ->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("--acceleration-bound", ideal.acceleration_bound,
                    "ideal: |a| bound [m/s^2]")->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("--speed", speed,
                    "lowering, splash-zone: winch speed [m/s] (default 1 and 0.5)")
        ->check(CLI::Range(0.01, 5.0));
    cmd->add_option("--hs", splash.hs, "splash-zone: significant wave heights [m]")
        ->capture_default_str()->delimiter(',')->check(CLI::Range(0.05, 20.0));
    cmd->add_option("--tp", splash.tp, "splash-zone: JONSWAP peak period [s]")
        ->capture_default_str()->check(CLI::Range(2.0, 30.0));
    cmd->add_option("--seeds", splash.seeds, "splash-zone: sea realisations per case")
        ->capture_default_str()->check(CLI::Range(1, 1000));
    cmd->add_option("--start-length", lowering.start_length, "lowering: first paid-out length [m]")
        ->capture_default_str()->check(CLI::Range(10.0, 20000.0));
    cmd->add_option("--end-length", lowering.end_length, "lowering: last paid-out length [m]")
        ->capture_default_str()->check(CLI::Range(10.0, 20000.0));
    cmd->add_option("--sea-period", lowering.sea_period, "lowering: regular sea period [s]")
        ->capture_default_str()->check(CLI::Range(1.0, 30.0));
    cmd->add_option("--sea-amplitude", lowering.sea_amplitude, "lowering: crane-tip heave [m]")
        ->capture_default_str()->check(CLI::Range(0.0, 5.0));
    cmd->add_option("--bin", lowering.bin, "lowering: length bin of the table [m]")
        ->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  }
  int Exec() const {
    if (name == "ideal") {
      if (input.empty()) throw ahc::ConfigError("ahc study ideal: --input is required");
      std::cout << ahc::app::IdealStudy(input, out, ideal).dump(2) << "\n";
    } else if (name == "lowering") {
      ahc::app::LoweringOptions o = lowering;
      if (!std::isnan(speed)) o.speed = speed;
      std::cout << ahc::app::LoweringStudy(out, o, !no_plots).dump(2) << "\n";
    } else if (name == "splash-zone") {
      ahc::app::SplashOptions o = splash;
      if (!std::isnan(speed)) o.speed = speed;
      std::cout << ahc::app::SplashZoneStudy(out, o, !no_plots).dump(2) << "\n";
    } else if (name == "prediction") {
      std::cout << ahc::app::PredictionStudy(out, !no_plots).dump(2) << "\n";
    } else {
      std::cout << ahc::app::DoubleIntegratorStudy(out, !no_plots).dump(2) << "\n";
    }
    return 0;
  }
};

struct PredictCommand {
  std::string input, out, column;
  double horizon = 0.5;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("predict", "SMOPA heave prediction on a t,z record or a run's CSV");
    cmd->add_option("--input", input, "CSV with a t (or time) column, uniform samples")
        ->required();
    cmd->add_option("--column", column,
                    "the column to predict (default: z, or crane_tip_z of a timeseries.csv)");
    cmd->add_option("--horizon", horizon, "prediction horizon H [s]")->required();
    cmd->add_option("--out", out, "output t,z_pred CSV (the error figures go to its .json)")
        ->required();
  }
  int Exec() const {
    const nlohmann::json e = ahc::app::Predict(input, horizon, out, column);
    std::printf("relative RMS error of z(t+%.3g s), after %.0f s lock-on (%ld samples):\n",
                horizon, e["lock_on"].get<double>(), e["samples_scored"].get<long>());
    std::printf("  SMOPA                %.4f\n", e["smopa"].get<double>());
    std::printf("  delayed measurement  %.4f\n", e["delayed"].get<double>());
    std::printf("  AR(40) least squares %.4f\n", e["ar"].get<double>());
    return 0;
  }
};

struct CampaignCommand {
  std::string campaign, out, address;
  ahc::app::CampaignOptions options;
  bool no_plots = false;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("campaign", "sweep scenario keys over many cases, scored against "
                                         "criteria (campaign.csv, campaign.json, plots); resumes");
    cmd->add_option("campaign", campaign, "campaign YAML")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", out, "output folder (rerun into it to resume)")->required();
    cmd->add_option("--jobs", options.jobs, "cases run at once (local: threads; ray: tasks)")
        ->capture_default_str()->check(CLI::Range(1, 1024));
    cmd->add_option("--engine", options.engine, "local (threads here) or ray (a Ray cluster)")
        ->capture_default_str()->check(CLI::IsMember({"local", "ray"}));
    cmd->add_option("--address", options.address,
                    "ray: the cluster's address (host:port; not given: a local one)");
    cmd->add_flag("--no-plots", no_plots, "skip the PNG plots");
  }
  int Exec() {
    options.plots = !no_plots;
    const auto t0 = std::chrono::steady_clock::now();
    const ahc::app::Campaign c = ahc::app::LoadCampaign(campaign);
    const nlohmann::json j = ahc::app::RunCampaign(c, out, options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("campaign        %s: %zu cases (%s engine, %d jobs)\n", campaign.c_str(),
                j["cases"].get<size_t>(), options.engine.c_str(), options.jobs);
    std::printf("passed          %zu (%.1f %%), failed %zu, errors %zu\n",
                j["passed"].get<size_t>(), 100 * j["pass_rate"].get<double>(),
                j["failed"].get<size_t>(), j["errors"].get<size_t>());
    for (const auto& [name, k] : j["criteria"].items()) {
      std::printf("  %-14s %s: held in %zu, governed %zu failures\n", name.c_str(),
                  k["criterion"].get<std::string>().c_str(), k["held"].get<size_t>(),
                  k["governed_failures"].get<size_t>());
    }
    const bool plots = j.contains("plots") && j["plots"].is_array();
    std::printf("output          %s (campaign.csv, campaign.json%s)\n", out.c_str(),
                plots ? ", operability.png, heat map" : "");
    std::printf("wall time       %.1f s\n", wall);
    return 0;
  }
};

// A Ray worker's case: a pack (JSON, from a file or - for stdin) to its record on stdout.
struct CaseCommand {
  std::string pack;
  CLI::App* cmd = nullptr;
  void Add(CLI::App& app) {
    cmd = app.add_subcommand("case", "run one campaign case pack (the Ray engine's worker)");
    cmd->group("");  // internal: not in --help
    cmd->add_option("pack", pack, "pack JSON file, or - for stdin")->required();
  }
  int Exec() const {
    std::stringstream text;
    if (pack == "-") {
      text << std::cin.rdbuf();
    } else {
      ahc::RequireInputFile(pack, "ahc case: pack \"" + pack + "\"");
      std::ifstream in(pack);
      if (!in) throw ahc::ConfigError("ahc case: cannot open " + pack);
      text << in.rdbuf();
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::exception& e) {
      throw ahc::ConfigError(std::string("ahc case: the pack is not JSON: ") + e.what());
    }
    std::cout << ahc::app::RunCasePack(j).dump(2) << "\n";
    return 0;
  }
};

}  // namespace

// Exit codes (also in --help).
enum ExitCode {
  kOk = 0,
  kBadInput = 2,   // a model, scenario or argument refused: the message names field, value, range
  kSimulation = 3, // the run left what the scene can physically do (the monitor names the quantity,
                   // the time, the value and the limit), or MuJoCo reset a non-finite state
  kIo = 4,         // a file or folder could not be read or written
  kUsage = 64,     // the command line itself (unknown option, missing argument)
  kInternal = 70,  // anything else: a bug, please report it with the message
};

// MuJoCo's fatal errors (its own exit(1) otherwise): the message, and the documented code of a
// simulation that could not go on.
void MujocoFatal(const char* message) {
  std::fprintf(stderr, "error: MuJoCo: %s\n", message);
  std::fflush(stderr);
  std::_Exit(kSimulation);
}

int main(int argc, char** argv) {
  mju_user_error = MujocoFatal;
  CLI::App app{"ahc: active heave compensation in MuJoCo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ahc ") + ahc::app::AhcVersion() +
                                        ", MuJoCo " + mj_versionString());
  app.footer(
      "Examples:\n"
      "  ahc run models/scenarios/default.yaml --out out/demo\n"
      "  ahc run models/scenarios/jonswap.yaml --out out/j --set duration=120 --no-render\n"
      "  ahc study lowering --out out/lowering\n"
      "  ahc study splash-zone --out out/splash\n"
      "  ahc campaign models/campaigns/operability.yaml --out out/op --jobs 2\n"
      "  ahc params models/ahc_scene.xml\n"
      "  ahc bench --json\n"
      "Exit codes: 0 ok; 2 bad input (the message names the field, the value and the allowed "
      "range); 3 the simulation failed; 4 file I/O; 64 command-line usage; 70 internal error.");
  RunCommand run;
  ParamsCommand params;
  ViewCommand view;
  StudyCommand study;
  PredictCommand predict;
  CampaignCommand campaign;
  CaseCommand case_cmd;
  BenchCommand bench;
  run.Add(app);
  campaign.Add(app);
  case_cmd.Add(app);
  params.Add(app);
  view.Add(app);
  study.Add(app);
  predict.Add(app);
  bench.Add(app);
  for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version, or the usage error
    return code == 0 ? kOk : kUsage;
  }
  try {
    if (*run.cmd) return run.Exec();
    if (*params.cmd) return params.Exec();
    if (*view.cmd) return view.Exec();
    if (*predict.cmd) return predict.Exec();
    if (*study.cmd) return study.Exec();
    if (*campaign.cmd) return campaign.Exec();
    if (*case_cmd.cmd) return case_cmd.Exec();
    if (*bench.cmd) return bench.Exec();
  } catch (const ahc::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  } catch (const ahc::app::SimulationError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kSimulation;
  } catch (const ahc::app::OutputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kIo;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error (internal, please report): %s\n", e.what());
    return kInternal;
  }
  return kOk;
}
