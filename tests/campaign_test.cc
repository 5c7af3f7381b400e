// ahc campaign: sweeps, criteria, resume, failures, refusals, the local and Ray engines; and the
// case engine's memory (constant in the run's duration).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/app/campaign.h"
#include "src/app/runner.h"
#include "tests/test_util.h"

extern char** environ;

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using ahc::testing::ErrorOf;
using ahc::testing::Slurp;

const std::string kSource = AHC_SOURCE_DIR;
const std::string kAhc = std::string(AHC_BINARY_DIR) + "/bin/ahc";

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ahc_campaign_" + name + "_" +
                                                  std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

// A campaign file in a fresh folder; returns its path.
std::string WriteCampaign(const std::string& name, const std::string& yaml) {
  const fs::path dir = TempDir(name + "_file");
  fs::create_directories(dir);
  const fs::path p = dir / "campaign.yaml";
  std::ofstream(p) << yaml;
  return p.string();
}

std::string Base(const std::string& scenario, double duration, double settle) {
  return "base:\n  scenario: " + kSource + "/models/scenarios/" + scenario + "\n  duration: " +
         std::to_string(duration) + "\n  settle: " + std::to_string(settle) + "\n";
}

using Table = std::vector<std::map<std::string, std::string>>;

// campaign.csv as rows of named cells (quoted cells unquoted), and its header.
Table ReadCsv(const fs::path& p, std::vector<std::string>* header = nullptr) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char ch = line[i];
      if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = !quoted;
      } else if (ch == ',' && !quoted) {
        cells.emplace_back();
      } else {
        cells.back() += ch;
      }
    }
    rows.push_back(cells);
  }
  Table t;
  if (rows.empty()) return t;
  if (header) *header = rows[0];
  for (size_t r = 1; r < rows.size(); ++r) {
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c) row[rows[0][c]] = rows[r][c];
    t.push_back(row);
  }
  return t;
}

// campaign.csv without its wall_time column: what must be bit-identical.
std::string WithoutWallTime(const fs::path& p) {
  std::vector<std::string> header;
  const Table t = ReadCsv(p, &header);
  std::string out;
  for (const auto& h : header) if (h != "wall_time") out += h + ",";
  out += "\n";
  for (const auto& row : t) {
    for (const auto& h : header) if (h != "wall_time") out += row.at(h) + ",";
    out += "\n";
  }
  return out;
}

CampaignOptions Quiet(int jobs) {
  CampaignOptions o;
  o.jobs = jobs;
  o.progress = false;
  o.plots = false;
  return o;
}

// Runs a command; returns its exit status and, if asked, its output and max RSS [kB].
int Spawn(std::vector<std::string> args, std::string* output = nullptr, long* max_rss_kb = nullptr) {
  const fs::path log = fs::temp_directory_path() / ("ahc_campaign_log_" + std::to_string(getpid()));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  const int err = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return -1;
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  if (max_rss_kb) *max_rss_kb = usage.ru_maxrss;
  if (output) *output = Slurp(log);
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Criterion, ParsesStrictlyAndScores) {
  const Criterion c = ParseCriterion("heave", "payload_heave_peak <= 0.05");
  EXPECT_EQ(c.metric, "payload_heave_peak");
  EXPECT_EQ(c.op, Criterion::Op::kLe);
  EXPECT_DOUBLE_EQ(c.limit, 0.05);
  EXPECT_TRUE(c.Holds(0.05));
  EXPECT_FALSE(c.Holds(0.0500001));
  EXPECT_NEAR(c.Margin(0.04), 0.2, 1e-12);
  EXPECT_NEAR(c.Margin(0.06), -0.2, 1e-12);
  EXPECT_EQ(ParseCriterion("hits", "endstop_hits==0").op, Criterion::Op::kEq);
  EXPECT_TRUE(std::isinf(ParseCriterion("hits", "endstop_hits == 0").Margin(0)));
  EXPECT_EQ(ParseCriterion("r", "heave_reduction >= 0.3").op, Criterion::Op::kGe);
  EXPECT_NEAR(ParseCriterion("r", "heave_reduction >= 0.3").Margin(0.15), -0.5, 1e-12);
  for (const char* bad : {"payload_heave_peak <= 0.05 m", "payload_heave_peak", "<= 0.05",
                          "payload_heave_peak <= ", "payload heave <= 1", "a <= nan"}) {
    const std::string e = ErrorOf([&] { ParseCriterion("x", bad); });
    EXPECT_NE(e.find("criteria.x"), std::string::npos) << bad << ": " << e;
  }
}

// Random cases: within their ranges, integers where the key is one, and case r the same
// whatever the count (drawn from (seed, r) alone).
TEST(Campaign, RandomCasesAreReproducibleAlone) {
  auto parse = [](int count) {
    return ParseCampaign(Base("jonswap_overrange.yaml", 10, 2) +
                             "sweep:\n  random:\n    count: " + std::to_string(count) +
                             "\n    seed: 7\n    ranges:\n      sea.hs: [0.5, 3]\n"
                             "      sea.seed: [1, 1000]\n",
                         "/");
  };
  const Campaign a = parse(200), b = parse(10);
  ASSERT_EQ(a.cases.size(), 200u);
  ASSERT_EQ(a.swept, (std::vector<std::string>{"sea.hs", "sea.seed"}));
  double lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < a.cases.size(); ++i) {
    double hs = 0;
    int64_t seed = 0;
    ASSERT_TRUE(ParseReal(a.cases[i][0].second, &hs));
    ASSERT_TRUE(ParseInteger(a.cases[i][1].second, &seed)) << a.cases[i][1].second;
    EXPECT_GE(hs, 0.5);
    EXPECT_LE(hs, 3.0);
    EXPECT_GE(seed, 1);
    EXPECT_LE(seed, 1000);
    lo = std::min(lo, hs);
    hi = std::max(hi, hs);
    if (i < b.cases.size()) {
      EXPECT_EQ(a.cases[i], b.cases[i]) << i;
    }
  }
  // 200 uniform draws span most of the range.
  EXPECT_LT(lo, 0.6);
  EXPECT_GT(hi, 2.9);
  std::printf("200 random cases: sea.hs in [%g, %g]\n", lo, hi);
}

// A 2 x 2 grid: rows in grid order, each case's metrics those of `ahc run` on its scenario, the
// criteria and pass scored from them, and the same file for 1 and 2 jobs.
TEST(Campaign, SmallGridMatchesSingleRunsForAnyJobs) {
  const std::string file = WriteCampaign(
      "grid", Base("jonswap_overrange.yaml", 30, 10) +
                  "sweep:\n  grid:\n    sea.hs: [0.5, 2.5]\n    sea.tp: [6, 9]\n"
                  "criteria:\n  heave: payload_heave_peak <= 0.6\n  stops: endstop_hits == 0\n");
  const Campaign c = LoadCampaign(file);
  const fs::path one = TempDir("grid1"), two = TempDir("grid2");
  const nlohmann::json summary = RunCampaign(c, one.string(), Quiet(1));
  RunCampaign(c, two.string(), Quiet(2));
  EXPECT_EQ(WithoutWallTime(one / "campaign.csv"), WithoutWallTime(two / "campaign.csv"));
  EXPECT_EQ(Slurp(one / "campaign.json"), Slurp(two / "campaign.json"));

  std::vector<std::string> header;
  const Table t = ReadCsv(one / "campaign.csv", &header);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(header[0], "case");
  EXPECT_EQ(header[1], "sea.hs");
  EXPECT_EQ(header[2], "sea.tp");
  EXPECT_EQ(header.back(), "wall_time");
  const char* order[4][2] = {{"0.5", "6"}, {"0.5", "9"}, {"2.5", "6"}, {"2.5", "9"}};
  size_t passed = 0;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(t[i].at("sea.hs"), order[i][0]);
    EXPECT_EQ(t[i].at("sea.tp"), order[i][1]);
    const nlohmann::json m =
        RunScenario(CaseScenario(c, i), TempDir("single").string(), RunOptions::DataOnly()).metrics;
    for (const char* k : {"heave_reduction", "payload_heave_peak", "cable_tension_max",
                          "piston_acceleration_max", "tension_del_m3"}) {
      double v = 0;
      ASSERT_TRUE(ParseReal(t[i].at(k), &v)) << k << " = " << t[i].at(k);
      EXPECT_EQ(v, m[k].get<double>()) << "case " << i << " " << k;
    }
    const bool heave = m["payload_heave_peak"].get<double>() <= 0.6;
    const bool stops = m["endstop_hits"].get<int>() == 0;
    EXPECT_EQ(t[i].at("heave"), heave ? "true" : "false");
    EXPECT_EQ(t[i].at("stops"), stops ? "true" : "false");
    EXPECT_EQ(t[i].at("pass"), heave && stops ? "true" : "false");
    EXPECT_EQ(t[i].at("error"), "");
    passed += heave && stops;
    std::printf("case %zu (Hs %s, Tp %s): peak %.3f m, reduction %.3f, %s\n", i, order[i][0],
                order[i][1], m["payload_heave_peak"].get<double>(),
                m["heave_reduction"].get<double>(), t[i].at("pass").c_str());
  }
  EXPECT_EQ(summary["passed"].get<size_t>(), passed);
  // The small sea passes and the large one fails on heave: the table is not trivial.
  EXPECT_EQ(t[0].at("pass"), "true");
  EXPECT_EQ(t[3].at("governing"), "heave");
  EXPECT_EQ(t[3].at("pass"), "false");
}

// metrics.ideal in a campaign: ideal_ratio scored like any metric, and the summary's quantiles
// of every metric (type 7, computed here from campaign.csv on its own).
TEST(Campaign, IdealRatioIsScoredAndEveryMetricHasItsQuantiles) {
  const std::string file = WriteCampaign(
      "ideal", Base("jonswap_overrange.yaml", 40, 10) +
                   "  metrics.ideal: on\nsweep:\n  list:\n    - {sea.spectrum: jonswap}\n"
                   "    - {sea.spectrum: torsethaugen}\n  random:\n    count: 2\n    seed: 5\n"
                   "    ranges:\n      sea.hs: [0.3, 1.5]\n      sea.tp: [6, 12]\n"
                   "criteria:\n  ideal: ideal_ratio >= 0.5\n");
  const Campaign c = LoadCampaign(file);
  const fs::path dir = TempDir("ideal");
  const nlohmann::json summary = RunCampaign(c, dir.string(), Quiet(2));
  const Table t = ReadCsv(dir / "campaign.csv");
  ASSERT_EQ(t.size(), 4u);
  std::vector<double> ratios;
  for (const auto& row : t) {
    double ratio = 0, run = 0, ideal = 0;
    ASSERT_TRUE(ParseReal(row.at("ideal_ratio"), &ratio)) << row.at("ideal_ratio");
    ASSERT_TRUE(ParseReal(row.at("heave_reduction"), &run));
    ASSERT_TRUE(ParseReal(row.at("ideal_reduction"), &ideal));
    EXPECT_NEAR(ratio, run / ideal, 1e-12 * std::abs(ratio));
    EXPECT_GT(ideal, run);  // over range: the run never beats the optimum
    EXPECT_EQ(row.at("ideal"), ratio >= 0.5 ? "true" : "false");
    ratios.push_back(ratio);
  }
  std::sort(ratios.begin(), ratios.end());
  const auto type7 = [&](double q) {
    const double h = 3 * q;
    const int i = static_cast<int>(h);
    return i + 1 < 4 ? ratios[i] + (h - i) * (ratios[i + 1] - ratios[i]) : ratios[3];
  };
  const nlohmann::json& e = summary["extremes"]["ideal_ratio"];
  EXPECT_NEAR(e["median"].get<double>(), 0.5 * (ratios[1] + ratios[2]), 1e-12);
  EXPECT_NEAR(e["p05"].get<double>(), type7(0.05), 1e-12);
  EXPECT_NEAR(e["p95"].get<double>(), type7(0.95), 1e-12);
  EXPECT_EQ(e["min"].get<double>(), ratios[0]);
  EXPECT_EQ(e["count"].get<int>(), 4);
  std::printf("ideal_ratio over 4 cases: %.3f %.3f %.3f %.3f (median %.3f)\n", ratios[0],
              ratios[1], ratios[2], ratios[3], e["median"].get<double>());
}

// A kill mid-campaign, then a rerun into the same folder: the finished cases are not run again
// and campaign.csv is the uninterrupted run's.
TEST(Campaign, ResumesAfterAKillByteIdentically) {
  const std::string file = WriteCampaign(
      "resume", Base("jonswap_overrange.yaml", 150, 10) +
                    "sweep:\n  grid:\n    sea.seed: [1, 2, 3, 4, 5, 6, 7, 8]\n"
                    "criteria:\n  heave: payload_heave_peak <= 0.3\n");
  const fs::path killed = TempDir("killed"), whole = TempDir("whole");
  std::vector<std::string> args = {kAhc, "campaign", file, "--out", killed.string(), "--jobs",
                                   "1", "--no-plots"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  auto records = [&] {
    int n = 0;
    std::error_code ec;
    if (!fs::is_directory(killed / "cases", ec)) return 0;
    for (const auto& e : fs::directory_iterator(killed / "cases")) n += e.path().extension() == ".json";
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (records() < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const int done = records();
  ASSERT_GE(done, 3);
  ASSERT_LT(done, 8) << "the campaign finished before the kill";
  EXPECT_FALSE(fs::exists(killed / "campaign.csv"));
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(killed / "cases")) {
    if (e.path().extension() == ".json") before[e.path().filename()] = Slurp(e.path());
  }
  std::string log;
  ASSERT_EQ(Spawn({kAhc, "campaign", file, "--out", killed.string(), "--jobs", "2", "--no-plots"},
                &log), 0) << log;
  EXPECT_NE(log.find("resuming, " + std::to_string(done) + " of 8 cases already done"),
            std::string::npos) << log;
  for (const auto& [name, text] : before) {
    EXPECT_EQ(Slurp(killed / "cases" / name), text) << name << " was run again";
  }
  ASSERT_EQ(Spawn({kAhc, "campaign", file, "--out", whole.string(), "--jobs", "1", "--no-plots"}),
            0);
  EXPECT_EQ(WithoutWallTime(killed / "campaign.csv"), WithoutWallTime(whole / "campaign.csv"));
  EXPECT_EQ(Slurp(killed / "campaign.json"), Slurp(whole / "campaign.json"));
  std::printf("killed after %d of 8 cases; the resumed campaign.csv matches the whole run's\n",
              done);
}

// A case whose simulation fails (a heave record that jumps 1e9 m) is recorded with its message
// and the failure; the other cases run and score.
TEST(Campaign, FailingCaseIsRecordedNotFatal) {
  // Case 0 diverges while it runs: a heave record that jumps 1e9 m in 1 ms, its plausibility
  // checks switched off. (A rope too stiff for the timestep, the earlier example, is now refused
  // at load time, before any case runs; so is the record with the checks on.)
  const fs::path spike = fs::temp_directory_path() / "ahc_campaign_spike.csv";
  std::ofstream(spike) << "t,z\n0,0\n0.5,0\n0.501,1e9\n1,1e9\n";
  const std::string file = WriteCampaign(
      "failing", Base("deep.yaml", 1.0, 0.2) + "sweep:\n  list:\n    - {sea.kind: file, " +
                     "sea.file: " + spike.string() +
                     ", sea.max_velocity: 1e12, sea.max_acceleration: 1e15}\n    - {rope.length: 20}\n" +
                     "criteria:\n  stops: endstop_hits == 0\n");
  const fs::path out = TempDir("failing");
  const nlohmann::json j = RunCampaign(LoadCampaign(file), out.string(), Quiet(2));
  const Table t = ReadCsv(out / "campaign.csv");
  ASSERT_EQ(t.size(), 2u);
  // Stopped by the physical-sanity monitor (the vessel jumps, and the rope's path with it)
  // before MuJoCo itself would find the state huge.
  EXPECT_NE(t[0].at("error").find("the run left what the scene can physically do"),
            std::string::npos) << t[0].at("error");
  EXPECT_EQ(j["physical_failures"].get<int>(), 1);
  EXPECT_TRUE(j["error_cases"][0].contains("failure"));
  EXPECT_EQ(t[0].at("pass"), "false");
  EXPECT_EQ(t[0].at("stops"), "");
  EXPECT_EQ(t[0].at("heave_reduction"), "");
  EXPECT_EQ(t[1].at("error"), "");
  EXPECT_EQ(t[1].at("pass"), "true");
  EXPECT_EQ(j["errors"].get<int>(), 1);
  EXPECT_EQ(j["passed"].get<int>(), 1);
  EXPECT_EQ(j["error_cases"][0]["case"].get<int>(), 0);
  std::printf("case 0 recorded: %s\n", t[0].at("error").c_str());
}

// Refusals name the case and the key, and come before any case runs: the output folder is not
// made. A folder holding another campaign is refused and left as it was.
TEST(Campaign, InvalidCampaignRefusedBeforeAnyCaseRuns) {
  const std::string base = Base("jonswap_overrange.yaml", 10, 2);
  struct Bad {
    std::string yaml;
    std::vector<std::string> words;
  };
  const std::vector<Bad> bad = {
      {base + "sweep:\n  grid:\n    sea.hs: [1, 99]\n", {"case 1", "sea.hs", "99", "[0"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1, abc]\n", {"case 1", "sea.hs", "abc"}},
      {base + "sweep:\n  grid:\n    sea.height: [1]\n", {"sweep.grid", "sea.height"}},
      {base + "sweep:\n  grid:\n    payload.mass: [4000, 200000]\n", {"case 1", "payload"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1]\ncriteria:\n  c: payload_peak <= 1\n",
       {"criteria.c", "payload_peak", "known:"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1]\ncriteria:\n  c: payload_heave_peak <= 1x\n",
       {"criteria.c", "1x"}},
      {base + "sweep:\n  random: {count: 3, ranges: {sea.hs: [0.5, 50]}}\n",
       {"sweep.random.ranges.sea.hs", "50"}},
      {base + "sweep:\n  random: {count: 0, ranges: {sea.hs: [0.5, 1]}}\n",
       {"sweep.random.count", "0"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1]\nplot:\n  x: sea.tp\n", {"plot.x", "sea.tp"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1]\ncriterion:\n  c: a <= 1\n",
       {"criterion", "unknown campaign key"}},
      {base + "sweep:\n  grid:\n    sea.hs: [1]\n  random: {count: 2, ranges: {sea.hs: [1, 2]}}\n",
       {"sea.hs", "swept by two parts"}},
      {"base: nowhere.yaml\nsweep:\n  grid:\n    sea.hs: [1]\n", {"base", "nowhere.yaml"}},
      {"42\n", {"campaign: expected a mapping"}},
  };
  for (const Bad& b : bad) {
    const fs::path out = TempDir("refused");
    const std::string e = ErrorOf([&] {
      RunCampaign(ParseCampaign(b.yaml, kSource + "/models/campaigns"), out.string(), Quiet(2));
    });
    for (const std::string& w : b.words) {
      EXPECT_NE(e.find(w), std::string::npos) << "\"" << w << "\" not in: " << e;
    }
    EXPECT_FALSE(fs::exists(out)) << e;
  }
  // An empty --out is refused (it would write into the working folder).
  EXPECT_NE(ErrorOf([&] {
              RunCampaign(ParseCampaign(base + "sweep:\n  grid:\n    sea.hs: [1]\n", "/"), "",
                          Quiet(1));
            }).find("--out"),
            std::string::npos);
  // From the command line: exit code 2, the message on stderr.
  const std::string file = WriteCampaign("refused_cli", bad[0].yaml);
  std::string log;
  EXPECT_EQ(Spawn({kAhc, "campaign", file, "--out", TempDir("refused_cli").string()}, &log), 2);
  EXPECT_NE(log.find("case 1"), std::string::npos) << log;
  // Another campaign's folder.
  const fs::path out = TempDir("taken");
  const std::string a = base + "sweep:\n  grid:\n    sea.hs: [0.5]\n";
  RunCampaign(ParseCampaign(a, "/"), out.string(), Quiet(1));
  const std::string csv = Slurp(out / "campaign.csv");
  const std::string e = ErrorOf([&] {
    RunCampaign(ParseCampaign(base + "sweep:\n  grid:\n    sea.hs: [0.7]\n", "/"), out.string(),
                Quiet(1));
  });
  EXPECT_NE(e.find("another campaign"), std::string::npos) << e;
  EXPECT_EQ(Slurp(out / "campaign.csv"), csv);
}

// keep.cases: the chosen case's run folder, whose metrics are its row's.
TEST(Campaign, KeptCaseHasItsRunFolder) {
  const std::string file = WriteCampaign(
      "keep", Base("jonswap_overrange.yaml", 10, 2) +
                  "sweep:\n  grid:\n    sea.hs: [0.5, 1.5]\nkeep:\n  cases: [1]\n");
  const fs::path out = TempDir("keep");
  RunCampaign(LoadCampaign(file), out.string(), Quiet(2));
  EXPECT_FALSE(fs::exists(out / "runs" / "00000"));
  ASSERT_TRUE(fs::exists(out / "runs" / "00001" / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "runs" / "00001" / "frames"));
  const nlohmann::json m = nlohmann::json::parse(Slurp(out / "runs" / "00001" / "metrics.json"));
  const Table t = ReadCsv(out / "campaign.csv");
  double v = 0;
  ASSERT_TRUE(ParseReal(t[1].at("payload_heave_rms"), &v));
  EXPECT_EQ(v, m["payload_heave_rms"].get<double>());
}

// The Ray engine on a local cluster (ray start --head, 2 CPUs on 127.0.0.1): a 20-case campaign
// whose campaign.csv is the local engine's.
TEST(Campaign, RayEngineMatchesTheLocalOne) {
  const std::string ray = kSource + "/.venv/bin/ray";
  ASSERT_TRUE(fs::exists(ray)) << "ray is missing from .venv: run scripts/bootstrap";
  const std::string file = WriteCampaign(
      "ray", Base("jonswap_overrange.yaml", 20, 5) +
                 "sweep:\n  grid:\n    sea.hs: [0.5, 2.5]\n"
                 "  random: {count: 10, seed: 3, ranges: {sea.tp: [5, 12], sea.seed: [1, 99999]}}\n"
                 "criteria:\n  heave: payload_heave_peak <= 0.5\n");
  const fs::path local = TempDir("local"), on_ray = TempDir("on_ray");
  RunCampaign(LoadCampaign(file), local.string(), Quiet(2));
  const std::string temp = "/tmp/ahcray_" + std::to_string(getpid());
  const std::string port = std::to_string(20000 + getpid() % 20000);
  // Ray (2.61) starts a head with token authentication and makes no token for it: this cluster's
  // own, in its temp dir, for the head and the driver alike (they inherit the environment).
  fs::create_directories(temp);
  const std::string token_file = temp + "/auth_token";
  {
    std::random_device entropy;
    std::ofstream token(token_file);
    for (int i = 0; i < 8; ++i) {
      char word[9];
      std::snprintf(word, sizeof(word), "%08x", static_cast<unsigned>(entropy()));
      token << word;
    }
  }
  setenv("RAY_AUTH_TOKEN_PATH", token_file.c_str(), 1);
  std::string log;
  ASSERT_EQ(Spawn({ray, "start", "--head", "--node-ip-address=127.0.0.1", "--port=" + port,
                 "--num-cpus=2", "--temp-dir=" + temp, "--include-dashboard=false",
                 "--disable-usage-stats"}, &log), 0) << log;
  const int rc = Spawn({kAhc, "campaign", file, "--out", on_ray.string(), "--engine", "ray",
                      "--address", "127.0.0.1:" + port, "--no-plots"}, &log);
  std::string stop_log;
  Spawn({ray, "stop", "--force"}, &stop_log);
  fs::remove_all(temp);
  ASSERT_EQ(rc, 0) << log;
  const Table t = ReadCsv(on_ray / "campaign.csv");
  ASSERT_EQ(t.size(), 20u);
  EXPECT_EQ(WithoutWallTime(local / "campaign.csv"), WithoutWallTime(on_ray / "campaign.csv"));
  EXPECT_EQ(Slurp(local / "campaign.json"), Slurp(on_ray / "campaign.json"));
}

// Metrics are streamed: a 1-hour run's max RSS within 10 % of a 1-minute run's.
TEST(Runner, MemoryIsConstantInTheRunsDuration) {
  const std::string scenario = kSource + "/models/scenarios/default.yaml";
  long minute = 0, hour = 0;
  std::string log;
  ASSERT_EQ(Spawn({kAhc, "run", scenario, "--out", TempDir("minute").string(), "--no-render",
                 "--set", "duration=60"}, &log, &minute), 0) << log;
  ASSERT_EQ(Spawn({kAhc, "run", scenario, "--out", TempDir("hour").string(), "--no-render",
                 "--set", "duration=3600"}, &log, &hour), 0) << log;
  std::printf("max RSS: 1 min %ld kB, 1 h %ld kB (ratio %.3f)\n", minute, hour,
              static_cast<double>(hour) / minute);
  EXPECT_LE(hour, 1.10 * minute);
}

}  // namespace
}  // namespace ahc::app

namespace ahc::app {
namespace {

// Resume is keyed on what every case's results follow from: a changed model (or record, RAO
// table, build) makes its records stale, and they run again; the unchanged rerun resumes.
TEST(Campaign, ResumeRerunsCasesWhoseInputsChanged) {
  const fs::path dir = TempDir("stale");
  fs::create_directories(dir);
  fs::copy(kSource + "/models/ahc_scene.xml", dir / "scene.xml");
  fs::copy(kSource + "/models/rao", dir / "rao");
  std::ofstream(dir / "base.yaml") << "model: scene.xml\nduration: 3\nsettle: 1\n";
  const std::string file = WriteCampaign(
      "stale", "base:\n  scenario: " + (dir / "base.yaml").string() +
                   "\nsweep:\n  grid:\n    sea.amplitude: [0.1, 0.2]\n"
                   "criteria:\n  hits: endstop_hits == 0\n");
  const fs::path out = TempDir("stale_out");
  const nlohmann::json first = RunCampaign(LoadCampaign(file), out.string(), Quiet(2));
  const std::string before = Slurp(out / "cases" / "00001.json");
  // Unchanged: both records kept, byte for byte.
  RunCampaign(LoadCampaign(file), out.string(), Quiet(2));
  EXPECT_EQ(Slurp(out / "cases" / "00001.json"), before);
  // The model's payload changed (5 t): the old records are stale; the rerun's are its own.
  std::string xml = Slurp(dir / "scene.xml");
  const std::string mass = "mass=\"4000\"";
  ASSERT_NE(xml.find(mass), std::string::npos);
  xml.replace(xml.find(mass), mass.size(), "mass=\"5000\"");
  std::ofstream(dir / "scene.xml") << xml;
  const nlohmann::json second = RunCampaign(LoadCampaign(file), out.string(), Quiet(2));
  const nlohmann::json r0 = nlohmann::json::parse(Slurp(out / "cases" / "00001.json"));
  const nlohmann::json r1 = nlohmann::json::parse(before);
  const double t0 = r0["results"]["cable_tension_static"].get<double>();
  const double t1 = r1["results"]["cable_tension_static"].get<double>();
  std::printf("static tension before %.0f N, after the model changed %.0f N\n", t1, t0);
  EXPECT_NEAR(t0 / t1, 1.25, 1e-6);
  EXPECT_NE(r0["inputs"], r1["inputs"]);
}

// Tiny files that would take a machine's memory or hours: refused by name before the work.
TEST(Campaign, ResourceBombsAreRefusedBeforeTheWork) {
  std::string grid = "sweep:\n  grid:\n";
  for (const char* k : {"sea.hs", "sea.tp", "sea.seed", "sea.gamma", "duration", "settle",
                        "mru.delay", "mru.noise"}) {
    grid += std::string("    ") + k + ": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  }
  const std::string e1 = ErrorOf([&] { ParseCampaign(Base("default.yaml", 5, 1) + grid, "/"); });
  EXPECT_NE(e1.find("sweep: 1e+08 cases"), std::string::npos) << e1;
  const std::string e2 = ErrorOf([&] {
    ParseCampaign(Base("default.yaml", 5, 1) + "sweep:\n  random:\n    count: 1000000\n"
                  "    ranges: {sea.hs: [0, 1]}\n", "/");
  });
  EXPECT_NE(e2.find("sweep.random.count = \"1000000\""), std::string::npos) << e2;
  // An alias bomb: 10^9 leaves in a few hundred bytes.
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  std::string prev = "a";
  for (const char* n : {"b", "c", "d", "e", "f", "g", "h", "i"}) {
    bomb += std::string(n) + ": &" + n + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *" : "*") + prev;
    bomb += "]\n";
    prev = n;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string e3 = ErrorOf([&] { ParseCampaign(bomb + "base: *i\n", "/"); });
  const std::string e4 = ErrorOf([&] { ParseScenario(bomb + "sea: {kind: *i}\n", "/", {}); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(e3.find("campaign YAML: more than 100000 entries"), std::string::npos) << e3;
  EXPECT_NE(e4.find("scenario YAML: more than 100000 entries"), std::string::npos) << e4;
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace ahc::app
