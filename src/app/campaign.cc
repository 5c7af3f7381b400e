#include "src/app/campaign.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include "src/app/case.h"
#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/app/output.h"
#include "src/app/runner.h"
#include "src/app/study.h"
#include "src/app/version.h"


namespace ahc::app {
namespace {

namespace fs = std::filesystem;

// The most cases a campaign plans: each is validated (its model compiled) before any runs.
constexpr double kMaxCases = 1e5;

constexpr ParamSpec kCampaignSpecs[] = {
    Text("base", "", "the base scenario: a scenario file (relative to the campaign file), or a "
                     "mapping of scenario keys (its key `scenario` names a file they override)"),
    Text("sweep.grid", "", "{key: [values]}: every combination (the first key varies slowest)"),
    Text("sweep.list", "", "[{key: value, ...}]: explicit cases"),
    Integer("sweep.random.count", 10, 1, 1.0e5, "random cases"),
    Integer("sweep.random.seed", 1, 0, 4294967295.0,
            "seed of the random cases: case r draws from SplitMix64 on (seed, r) alone"),
    Text("sweep.random.ranges", "",
         "{key: [lo, hi]}: uniform in [lo, hi] (6 significant digits), integers for integer keys"),
    Text("criteria", "", "{name: \"metric op limit\"}: op one of <=, <, >=, >, ==, !="),
    Text("keep.cases", "", "case ids whose run folders (DIR/runs/NNNNN) are written, or `all`"),
    Choice("keep.frames", "false", "true|false", "the kept run folders with frames and video"),
    Text("plot.x", "sea.tp", "operability plot: the swept key along x"),
    Text("plot.y", "sea.hs", "operability plot: the swept key along y"),
    Text("plot.metric", "", "the heat map's metric (not given: the first criterion's)"),
};

// metrics.json keys that describe the run, not its results: left out of the case records (they
// differ between machines, engines and reruns).
constexpr const char* kProvenanceKeys[] = {"wall_time",    "realtime_factor", "frames",
                                           "ahc_version",  "mujoco_version",  "scenario",
                                           "command_line"};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes through a temporary file and a rename: a kill never leaves a half-written file.
void WriteAtomically(const fs::path& p, const std::string& text) { WriteOutputFile(p, text); }

std::string CaseName(size_t i) {
  char name[32];
  std::snprintf(name, sizeof(name), "%05zu", i);
  return name;
}

std::string Describe(const CaseKeys& keys) {
  std::string s;
  for (const auto& [k, v] : keys) s += (s.empty() ? "" : ", ") + k + " = " + v;
  return s.empty() ? "the base scenario" : s;
}

// SplitMix64 (Steele, Lea, Flood 2014): a stateless hash of (seed, r), so that random case r
// can be drawn alone.
uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string ScalarText(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) FailConfig(where + ": expected a single value");
  return n.Scalar();
}

void CheckKeys(const YAML::Node& map, const std::string& where,
               std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) FailConfig((where.empty() ? "campaign" : where) + ": expected a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    std::string known;
    for (const char* a : allowed) {
      ok = ok || k == a;
      known += (known.empty() ? "" : ", ") + std::string(a);
    }
    if (!ok) {
      FailConfig((where.empty() ? "" : where + ".") + k + ": unknown campaign key (known: " +
                 known + ")");
    }
  }
}

// A swept key must be a scenario key; `model` and `scenario` are not swept.
const ParamSpec& SweptSpec(const std::string& key, const std::string& where) {
  const ParamSpec* spec = FindScenarioKey(key);
  if (!spec) FailConfig(where + ": \"" + key + "\" is not a scenario key");
  return *spec;
}

// One integer of the campaign's own keys, checked against its declaration.
int64_t CampaignInteger(const YAML::Node& n, const char* name) {
  ParamSet set(kCampaignSpecs, "");
  set.Set(name, ScalarText(n, name));
  return set.Integer(name);
}

std::vector<CaseKeys> GridCases(const YAML::Node& grid, std::vector<std::string>* swept) {
  if (!grid.IsMap() || grid.size() == 0) FailConfig("sweep.grid: expected {key: [values]}");
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const auto& kv : grid) {
    const std::string key = kv.first.as<std::string>();
    const std::string where = "sweep.grid." + key;
    SweptSpec(key, "sweep.grid");
    if (!kv.second.IsSequence() || kv.second.size() == 0) {
      FailConfig(where + ": expected a list of values");
    }
    std::vector<std::string> values;
    for (const auto& v : kv.second) values.push_back(ScalarText(v, where));
    axes.emplace_back(key, values);
    swept->push_back(key);
  }
  std::vector<CaseKeys> cases(1);
  for (const auto& [key, values] : axes) {
    std::vector<CaseKeys> next;
    for (const CaseKeys& c : cases) {
      for (const std::string& v : values) {
        CaseKeys k = c;
        k.emplace_back(key, v);
        next.push_back(k);
      }
    }
    cases = std::move(next);
  }
  return cases;
}

std::vector<CaseKeys> ListCases(const YAML::Node& list, std::vector<std::string>* swept) {
  if (!list.IsSequence() || list.size() == 0) FailConfig("sweep.list: expected [{key: value}]");
  std::vector<CaseKeys> cases;
  std::vector<std::string> keys;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "sweep.list[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) FailConfig(where + ": expected {key: value}");
    CaseKeys c;
    for (const auto& kv : list[i]) {
      const std::string key = kv.first.as<std::string>();
      SweptSpec(key, where);
      c.emplace_back(key, ScalarText(kv.second, where + "." + key));
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
    cases.push_back(c);
  }
  swept->insert(swept->end(), keys.begin(), keys.end());
  return cases;
}

std::vector<CaseKeys> RandomCases(const YAML::Node& random, std::vector<std::string>* swept) {
  CheckKeys(random, "sweep.random", {"count", "seed", "ranges"});
  if (!random["count"]) FailConfig("sweep.random.count: required, not given");
  if (!random["ranges"] || !random["ranges"].IsMap() || random["ranges"].size() == 0) {
    FailConfig("sweep.random.ranges: required: {key: [lo, hi]}");
  }
  const int64_t count = CampaignInteger(random["count"], "sweep.random.count");
  const int64_t seed = random["seed"] ? CampaignInteger(random["seed"], "sweep.random.seed") : 1;
  struct Range {
    std::string key;
    const ParamSpec* spec;
    double lo, hi;
  };
  std::vector<Range> ranges;
  for (const auto& kv : random["ranges"]) {
    const std::string key = kv.first.as<std::string>();
    const std::string where = "sweep.random.ranges." + key;
    const ParamSpec& spec = SweptSpec(key, "sweep.random.ranges");
    if (spec.kind != ParamKind::kReal && spec.kind != ParamKind::kInteger) {
      FailConfig(where + ": a random range needs a number key (" + key + " takes text)");
    }
    if (!kv.second.IsSequence() || kv.second.size() != 2) FailConfig(where + ": expected [lo, hi]");
    double lo = 0, hi = 0;
    if (!ParseReal(ScalarText(kv.second[0], where), &lo) ||
        !ParseReal(ScalarText(kv.second[1], where), &hi)) {
      FailConfig(where + " = [" + kv.second[0].Scalar() + ", " + kv.second[1].Scalar() +
                 "]: expected two numbers");
    }
    if (!(lo <= hi) || lo < spec.min || hi > spec.max) {
      FailConfig(where + " = [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]: must be an " +
                 "interval lo <= hi within " + key + "'s range " + AllowedRange(spec));
    }
    if (spec.kind == ParamKind::kInteger && (lo != std::floor(lo) || hi != std::floor(hi))) {
      FailConfig(where + ": " + key + " is an integer; give whole bounds");
    }
    ranges.push_back({key, &spec, lo, hi});
    swept->push_back(key);
  }
  std::vector<CaseKeys> cases;
  for (int64_t r = 0; r < count; ++r) {
    uint64_t state = static_cast<uint64_t>(seed) * 0xd1b54a32d192ed03ULL ^ static_cast<uint64_t>(r);
    SplitMix64(&state);
    CaseKeys c;
    for (const Range& g : ranges) {
      const uint64_t x = SplitMix64(&state);
      std::string text;
      if (g.spec->kind == ParamKind::kInteger) {
        const uint64_t span = static_cast<uint64_t>(g.hi - g.lo) + 1;
        text = std::to_string(static_cast<int64_t>(g.lo) + static_cast<int64_t>(x % span));
      } else {
        const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.6g", g.lo + (g.hi - g.lo) * u);
        double v = 0;
        ParseReal(buf, &v);
        text = v > g.hi ? FormatNumber(g.hi) : v < g.lo ? FormatNumber(g.lo) : std::string(buf);
      }
      c.emplace_back(g.key, text);
    }
    cases.push_back(c);
  }
  return cases;
}

// The base: a file, or inline keys (an inline `model` or `sea.file` resolves against the
// campaign's folder).
void ReadBase(const YAML::Node& base, const std::string& dir, Campaign* c) {
  auto file = [&](const std::string& name, const std::string& where) {
    fs::path p = name;
    if (p.is_relative()) p = fs::path(dir) / p;
    RequireInputFile(p.string(), where + " = \"" + name + "\"", kMaxScenarioBytes,
                     p.lexically_normal().string());
    c->base_file = fs::absolute(p).lexically_normal().string();
    c->base_text = Slurp(p);
    c->base_dir = fs::path(c->base_file).parent_path().string();
  };
  if (!base) FailConfig("base: required, not given (a scenario file or scenario keys)");
  c->base_text = "{}";
  c->base_dir = dir;
  if (base.IsScalar()) {
    file(base.Scalar(), "base");
    return;
  }
  if (!base.IsMap()) FailConfig("base: expected a scenario file or a mapping of scenario keys");
  if (base["scenario"]) file(ScalarText(base["scenario"], "base.scenario"), "base.scenario");
  // Flattened like a scenario file; ParseScenario checks each key.
  std::vector<std::pair<YAML::Node, std::string>> todo = {{base, ""}};
  while (!todo.empty()) {
    auto [node, prefix] = todo.back();
    todo.pop_back();
    for (const auto& kv : node) {
      const std::string key = prefix + kv.first.as<std::string>();
      if (key == "scenario") continue;
      if (kv.second.IsMap()) {
        todo.emplace_back(kv.second, key + ".");
        continue;
      }
      std::string value = ScalarText(kv.second, "base." + key);
      if ((key == "model" || key == "sea.file") && fs::path(value).is_relative()) {
        value = (fs::path(dir) / value).lexically_normal().string();
      }
      c->base_sets.push_back(key + "=" + value);
    }
  }
}

std::vector<bool> ReadKeep(const YAML::Node& keep, size_t n, bool* frames) {
  std::vector<bool> kept(n, false);
  if (!keep) return kept;
  CheckKeys(keep, "keep", {"cases", "frames"});
  if (keep["frames"]) {
    ParamSet set(kCampaignSpecs, "");
    set.Set("keep.frames", ScalarText(keep["frames"], "keep.frames"));
    *frames = set.Text("keep.frames") == "true";
  }
  const YAML::Node cases = keep["cases"];
  if (!cases) return kept;
  if (cases.IsScalar() && cases.Scalar() == "all") return std::vector<bool>(n, true);
  if (!cases.IsSequence()) FailConfig("keep.cases: expected a list of case ids, or all");
  for (const auto& id : cases) {
    int64_t i = -1;
    const std::string text = ScalarText(id, "keep.cases");
    if (!ParseInteger(text, &i) || i < 0 || i >= static_cast<int64_t>(n)) {
      FailConfig("keep.cases: \"" + text + "\": not a case id; allowed: [0, " +
                 std::to_string(n - 1) + "]");
    }
    kept[i] = true;
  }
  return kept;
}

// A metric value of a record's results as a number; false where absent, null or not a number.
bool Number(const nlohmann::json& results, const std::string& key, double* v) {
  if (!results.is_object()) return false;
  const auto it = results.find(key);
  if (it == results.end() || !it->is_number()) return false;
  *v = it->get<double>();
  return true;
}

// The q-quantile of the values, linear between order statistics (Hyndman and Fan's type 7, as
// numpy's and R's default).
double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * q;
  const size_t i = static_cast<size_t>(std::floor(h));
  return i + 1 < v.size() ? v[i] + (h - i) * (v[i + 1] - v[i]) : v.back();
}

// The scores of one record against the criteria.
struct Score {
  std::vector<int> holds;  // per criterion: 1, 0, or -1 where it cannot be evaluated
  bool pass = false;
  int governing = -1;      // the criterion of least margin (-1: none)
};

Score Evaluate(const Campaign& c, const nlohmann::json& record) {
  Score s;
  const bool ok = record["error"].get<std::string>().empty();
  double least = std::numeric_limits<double>::infinity();
  s.pass = ok;
  for (size_t k = 0; k < c.criteria.size(); ++k) {
    double v = 0;
    if (!ok || !Number(record["results"], c.criteria[k].metric, &v)) {
      s.holds.push_back(-1);
      s.pass = false;
      if (ok && least > -std::numeric_limits<double>::infinity()) {
        least = -std::numeric_limits<double>::infinity();
        s.governing = static_cast<int>(k);
      }
      continue;
    }
    const bool holds = c.criteria[k].Holds(v);
    s.holds.push_back(holds ? 1 : 0);
    s.pass = s.pass && holds;
    const double m = c.criteria[k].Margin(v);
    if (m < least) {
      least = m;
      s.governing = static_cast<int>(k);
    }
  }
  return s;
}

std::string CsvCell(const nlohmann::json& v) {
  std::string text;
  if (v.is_null()) return "";
  if (v.is_string()) {
    text = v.get<std::string>();
  } else if (v.is_array()) {
    for (const auto& e : v) text += (text.empty() ? "" : ";") + e.dump();
  } else {
    text = v.dump();
  }
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

nlohmann::json KeysJson(const CaseKeys& keys) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : keys) j[k] = v;
  return j;
}

// Runs one case to its record: its results (metrics.json less its provenance), or the error
// that stopped it. A NaN or Inf result is an error too.
nlohmann::json CaseRecord(size_t i, const CaseKeys& keys, const std::function<Scenario()>& make,
                          bool keep, bool frames, const fs::path& run_dir) {
  nlohmann::json record;
  record["case"] = i;
  record["keys"] = KeysJson(keys);
  record["results"] = nullptr;
  record["error"] = "";
  double wall = 0;
  try {
    const Scenario s = make();
    nlohmann::json results;
    if (keep) {
      RunOptions options = frames ? RunOptions::Frames() : RunOptions::DataOnly();
      options.video = frames;
      const RunResult r = RunScenario(s, run_dir.string(), options);
      results = r.metrics;
      wall = r.metrics["wall_time"].get<double>();
      for (const char* k : kProvenanceKeys) results.erase(k);
    } else {
      results = SimulateResults(Case(s), &wall);
    }
    for (const auto& [k, v] : results.items()) {
      if (v.is_number_float() && !std::isfinite(v.get<double>())) {
        record["error"] = "metric " + k + " is " + (std::isnan(v.get<double>()) ? "NaN" : "Inf");
        break;
      }
    }
    record["results"] = results;
  } catch (const SimulationError& e) {
    record["error"] = e.what();
    record["failure"] = FailureJson(e.failure());
  } catch (const std::exception& e) {
    record["error"] = e.what();
  }
  record["wall_time"] = wall;
  return record;
}

// A bar on a terminal; elsewhere a line every 5 % of the cases.
class CampaignProgress {
 public:
  CampaignProgress(bool enabled, size_t total, size_t done_before)
      : enabled_(enabled), tty_(isatty(STDERR_FILENO)), total_(total), done_(done_before),
        start_(std::chrono::steady_clock::now()), before_(done_before) {}
  void Add(bool pass, bool error) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    passed_ += pass;
    errors_ += error;
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const size_t run = done_ - before_;
    const double eta = run > 0 ? elapsed / run * (total_ - done_) : 0;
    const int percent = static_cast<int>(100.0 * done_ / total_);
    char line[160];
    std::snprintf(line, sizeof(line), "%zu/%zu cases, pass %.1f %% of %zu run, %zu errors, ETA %s",
                  done_, total_, run ? 100.0 * passed_ / run : 0.0, run, errors_,
                  Duration(eta).c_str());
    if (tty_) {
      const int width = 30, filled = percent * width / 100;
      std::fprintf(stderr, "\r[%s%s] %s   ", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), line);
      if (done_ == total_) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    } else if (percent / 5 != last_ / 5 || done_ == total_) {
      std::fprintf(stderr, "campaign %s\n", line);
    }
    last_ = percent;
  }

 private:
  static std::string Duration(double s) {
    char buf[32];
    if (s < 120) std::snprintf(buf, sizeof(buf), "%.0f s", s);
    else if (s < 7200) std::snprintf(buf, sizeof(buf), "%.0f min", s / 60);
    else std::snprintf(buf, sizeof(buf), "%.1f h", s / 3600);
    return buf;
  }
  bool enabled_, tty_;
  size_t total_, done_;
  std::chrono::steady_clock::time_point start_;
  size_t before_, passed_ = 0, errors_ = 0;
  int last_ = -1;
  std::mutex mutex_;
};

// Runs fn(i) for every index on `jobs` threads; the first exception (by index) is rethrown.
void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& fn) {
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(n);
  auto worker = [&] {
    for (size_t i; (i = next++) < n;) {
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < std::min<int>(jobs, static_cast<int>(n)); ++k) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const auto& e : errors) if (e) std::rethrow_exception(e);
}

// Every case's scenario parsed and its model compiled, before any case runs; the criteria's and
// the plot's metrics checked against what a case reports.
// A digest (FNV-1a, 64 bits, hex) of everything a case's results follow from: the build, the
// model as it runs (the scenario's keys applied) and the content of every file it reads.
std::string InputsDigest(const Case& k) {
  uint64_t h = 0xcbf29ce484222325ULL;
  auto add = [&](std::string_view bytes) {
    for (unsigned char ch : bytes) h = (h ^ ch) * 0x100000001b3ULL;
    h = (h ^ 0xff) * 0x100000001b3ULL;  // a separator: ("ab", "c") is not ("a", "bc")
  };
  add(AhcVersion());
  add(mj_versionString());
  add(k.resolved_xml());
  for (const std::string& f : ModelFiles(k.resolved_xml())) {
    add(f);
    add(Slurp(f));
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// Checks every case (its model compiled, the criteria's metrics known); returns each case's
// InputsDigest, what its record is kept for.
std::vector<std::string> Validate(const Campaign& c, int jobs) {
  std::vector<std::string> digests(c.cases.size());
  ParallelFor(c.cases.size(), jobs, [&](size_t i) {
    try {
      const Case check(CaseScenario(c, i));
      digests[i] = InputsDigest(check);
      if (i != 0) return;
      Metrics probe(check.model(), check.scenario().settle);
      if (check.scenario().ideal_dt > 0) probe.RecordIdeal(check.scenario().ideal_dt, 0);
      const nlohmann::json keys = CaseResults(probe.Finish(), check);
      auto metric = [&](const std::string& name, const std::string& where) {
        const auto it = keys.find(name);
        if (it == keys.end() || it->is_array() || it->is_string()) {
          std::string known;
          for (const auto& [k, v] : keys.items()) {
            if (!v.is_array() && !v.is_string()) known += (known.empty() ? "" : ", ") + k;
          }
          FailConfig(where + ": \"" + name + "\" is not a metric a case reports as a number " +
                     "(known: " + known + ")");
        }
      };
      for (const Criterion& k : c.criteria) metric(k.metric, "criteria." + k.name);
      if (!c.plot_metric.empty()) metric(c.plot_metric, "plot.metric");
    } catch (const ConfigError& e) {
      FailConfig("campaign \"" + c.path + "\", case " + std::to_string(i) + " (" +
                 Describe(c.cases[i]) + "): " + e.what());
    }
  });
  return digests;
}

nlohmann::json Plan(const Campaign& c) {
  nlohmann::json cases = nlohmann::json::array();
  for (size_t i = 0; i < c.cases.size(); ++i) {
    cases.push_back({{"case", i}, {"keys", KeysJson(c.cases[i])}});
  }
  return {{"base", c.base_text}, {"base_keys", c.base_sets}, {"swept", c.swept},
          {"cases", cases}};
}

// The records DIR already holds for this plan's cases (null where none, where a record belongs to
// other keys, or where it ran on other inputs: another model, record, RAO table or build; those
// are counted in *stale).
std::vector<nlohmann::json> ReadRecords(const Campaign& c, const fs::path& dir,
                                        const std::vector<std::string>& digests,
                                        size_t* stale = nullptr) {
  std::vector<nlohmann::json> records(c.cases.size());
  if (stale) *stale = 0;
  for (size_t i = 0; i < c.cases.size(); ++i) {
    const fs::path p = dir / "cases" / (CaseName(i) + ".json");
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    try {
      nlohmann::json r = nlohmann::json::parse(Slurp(p));
      if (r.value("case", -1) == static_cast<int>(i) && r["keys"] == KeysJson(c.cases[i]) &&
          r.contains("results") && r["error"].is_string() && r["wall_time"].is_number()) {
        if (r.value("inputs", "") == digests[i]) {
          records[i] = std::move(r);
        } else if (stale) {
          ++*stale;
        }
      }
    } catch (const nlohmann::json::exception&) {
      // An unreadable record is run again.
    }
  }
  return records;
}

// Refuses an output folder that holds another campaign's plan; writes this one's.
void ClaimFolder(const Campaign& c, const fs::path& dir) {
  const std::string plan = Plan(c).dump(2) + "\n";
  const fs::path p = dir / "plan.json";
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (Slurp(p) == plan) return;
    FailConfig("--out " + dir.string() + ": it holds another campaign's cases (its plan.json " +
               "differs from this campaign's); give another --out, or remove the folder");
  }
  // A folder of someone else's: its files would be written over (campaign.csv, the plots).
  if (fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) {
    throw OutputError("--out \"" + dir.string() + "\": the folder holds files and no campaign "
                      "plan (plan.json); give a new or empty folder, or an earlier run of this "
                      "campaign's");
  }
  MakeOutputFolder(dir / "cases");
  WriteAtomically(p, plan);
}

std::string Join(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  return line + "\n";
}

// campaign.csv and campaign.json from the records.
nlohmann::json Assemble(const Campaign& c, const std::vector<nlohmann::json>& records,
                        const fs::path& dir) {
  std::set<std::string> metric_set;
  for (const auto& r : records) {
    if (r["results"].is_object()) for (const auto& [k, v] : r["results"].items()) metric_set.insert(k);
  }
  const std::vector<std::string> metrics(metric_set.begin(), metric_set.end());
  std::vector<std::string> header = {"case"};
  header.insert(header.end(), c.swept.begin(), c.swept.end());
  header.insert(header.end(), metrics.begin(), metrics.end());
  for (const Criterion& k : c.criteria) header.push_back(k.name);
  for (const char* h : {"governing", "pass", "error", "wall_time"}) header.emplace_back(h);
  std::string csv = Join(header);

  size_t passed = 0, errors = 0, physical = 0;
  std::vector<size_t> held(c.criteria.size(), 0), governed(c.criteria.size(), 0);
  nlohmann::json error_list = nlohmann::json::array();
  struct Extreme {
    double min = 0, max = 0;
    size_t min_case = 0, max_case = 0;
    bool seen = false;
    std::vector<double> values;  // for the quantiles
  };
  std::map<std::string, Extreme> extremes;
  std::vector<double> least(c.criteria.size(), std::numeric_limits<double>::infinity());
  std::vector<long> worst(c.criteria.size(), -1);
  for (size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json& r = records[i];
    const Score s = Evaluate(c, r);
    std::vector<std::string> row = {std::to_string(i)};
    std::map<std::string, std::string> keys(c.cases[i].begin(), c.cases[i].end());
    for (const std::string& k : c.swept) row.push_back(CsvCell(keys.count(k) ? nlohmann::json(keys[k]) : nlohmann::json()));
    for (const std::string& m : metrics) {
      const nlohmann::json& res = r["results"];
      row.push_back(res.is_object() && res.contains(m) ? CsvCell(res[m]) : "");
      double v = 0;
      if (Number(res, m, &v)) {
        Extreme& e = extremes[m];
        if (!e.seen || v < e.min) e.min = v, e.min_case = i;
        if (!e.seen || v > e.max) e.max = v, e.max_case = i;
        e.seen = true;
        e.values.push_back(v);
      }
    }
    for (size_t k = 0; k < c.criteria.size(); ++k) {
      row.push_back(s.holds[k] < 0 ? "" : s.holds[k] ? "true" : "false");
      held[k] += s.holds[k] == 1;
      double v = 0;
      if (Number(r["results"], c.criteria[k].metric, &v) && c.criteria[k].Margin(v) < least[k]) {
        least[k] = c.criteria[k].Margin(v);
        worst[k] = static_cast<long>(i);
      }
    }
    if (!s.pass && s.governing >= 0) ++governed[s.governing];
    row.push_back(s.governing >= 0 ? c.criteria[s.governing].name : "");
    row.push_back(s.pass ? "true" : "false");
    row.push_back(CsvCell(r["error"]));
    row.push_back(CsvCell(r["wall_time"]));
    csv += Join(row);
    passed += s.pass;
    if (!r["error"].get<std::string>().empty()) {
      ++errors;
      error_list.push_back({{"case", i}, {"keys", KeysJson(c.cases[i])}, {"error", r["error"]}});
      // The run left what the scene can physically do (the monitor): what, when, how far.
      if (r.contains("failure")) {
        ++physical;
        error_list.back()["failure"] = r["failure"];
      }
    }
  }
  WriteAtomically(dir / "campaign.csv", csv);

  nlohmann::json j;
  j["campaign"] = fs::path(c.path).filename().string();
  j["cases"] = records.size();
  j["passed"] = passed;
  j["failed"] = records.size() - passed - errors;
  j["errors"] = errors;
  j["physical_failures"] = physical;  // of the errors: runs the monitor (or MuJoCo) stopped
  j["pass_rate"] = records.empty() ? 0.0 : static_cast<double>(passed) / records.size();
  j["swept"] = c.swept;
  nlohmann::json crit = nlohmann::json::object();
  for (size_t k = 0; k < c.criteria.size(); ++k) {
    nlohmann::json w = nullptr;
    if (worst[k] >= 0) {
      w = {{"case", worst[k]}, {"keys", KeysJson(c.cases[worst[k]])},
           {"value", records[worst[k]]["results"][c.criteria[k].metric]}};
    }
    crit[c.criteria[k].name] = {{"criterion", c.criteria[k].text}, {"held", held[k]},
                                {"governed_failures", governed[k]}, {"worst", w}};
  }
  j["criteria"] = crit;
  nlohmann::json ex = nlohmann::json::object();
  for (const auto& [m, e] : extremes) {
    ex[m] = {{"min", e.min}, {"min_case", e.min_case}, {"max", e.max}, {"max_case", e.max_case},
             {"p05", Quantile(e.values, 0.05)}, {"median", Quantile(e.values, 0.5)},
             {"p95", Quantile(e.values, 0.95)}, {"count", e.values.size()}};
  }
  j["extremes"] = ex;
  j["error_cases"] = error_list;
  WriteAtomically(dir / "campaign.json", j.dump(2) + "\n");
  return j;
}

// A model the Ray engine can ship as one file: no includes, no asset files.
void RequireSingleFile(const std::string& model) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(model.c_str()) != tinyxml2::XML_SUCCESS) return;  // refused when it compiles
  std::vector<const tinyxml2::XMLElement*> todo = {doc.RootElement()};
  while (!todo.empty()) {
    const tinyxml2::XMLElement* e = todo.back();
    todo.pop_back();
    if (!e) continue;
    if (std::string(e->Name()) == "include" || e->Attribute("file")) {
      FailConfig("--engine ray: model \"" + model + "\" reads another file (<" + e->Name() +
                 "> in it); the Ray engine ships single-file models (use the local engine)");
    }
    for (auto* ch = e->FirstChildElement(); ch; ch = ch->NextSiblingElement()) todo.push_back(ch);
  }
}

// What a Ray worker needs for case i: the base scenario's text and keys with the model and the
// sea record shipped as files of the pack.
nlohmann::json CasePack(const Campaign& c, size_t i) {
  const Scenario s = CaseScenario(c, i);  // RunCampaign checked its model is a single file
  nlohmann::json pack;
  pack["case"] = i;
  pack["keys"] = KeysJson(c.cases[i]);
  pack["base"] = c.base_text;
  std::vector<std::string> sets = c.base_sets;
  for (const auto& [k, v] : c.cases[i]) sets.push_back(k + "=" + v);
  nlohmann::json files = nlohmann::json::object();
  files["model.xml"] = Slurp(s.model);
  sets.push_back("model=model.xml");
  for (const auto& [k, v] : s.sea) {
    if (k != "file") continue;
    files["sea.csv"] = Slurp(v);
    sets.push_back("sea.file=sea.csv");
  }
  pack["sets"] = sets;
  pack["files"] = files;
  return pack;
}

// The Ray engine: the pending cases' packs to the project's driver (python/ahc_mujoco), which
// runs each as a Ray task with this build's ahc and writes its record into DIR/cases.
void RunOnRay(const Campaign& c, const std::vector<size_t>& pending,
              const std::vector<std::string>& digests, const fs::path& dir,
              const CampaignOptions& options) {
  const fs::path packs = dir / "ray_pending.jsonl";
  {
    std::string text;
    for (size_t i : pending) {
      nlohmann::json pack = CasePack(c, i);
      pack["inputs"] = digests[i];
      text += pack.dump() + "\n";
    }
    WriteAtomically(packs, text);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string driver = DataDir() + "/python/ahc_mujoco/ray_campaign.py";
  std::vector<std::string> args = {PythonPath(), driver, "--packs", packs.string(),
                                   "--records", (dir / "cases").string(),
                                   "--build", exe.parent_path().parent_path().string()};
  if (!options.address.empty()) args.insert(args.end(), {"--address", options.address});
  if (options.jobs > 0) args.insert(args.end(), {"--jobs", std::to_string(options.jobs)});
  if (!options.progress) args.push_back("--quiet");
  const int rc = RunProgram(args);
  fs::remove(packs, ec);
  if (rc != 0) {
    FailConfig("--engine ray: the driver " + driver + " exited with status " +
               std::to_string(rc) + " (it needs ray in " + PythonPath() +
               ": scripts/bootstrap installs it)");
  }
}

// The operability plot (a grid of the two axes coloured pass/fail, the governing criterion in
// each cell) and the heat map of a metric, by scripts/plot_campaign.py.
nlohmann::json Plots(const Campaign& c, const fs::path& dir) {
  auto swept = [&](const std::string& k) {
    return std::find(c.swept.begin(), c.swept.end(), k) != c.swept.end();
  };
  if (!swept(c.plot_x) || !swept(c.plot_y)) return nullptr;
  std::string metric = c.plot_metric;
  if (metric.empty()) metric = c.criteria.empty() ? "payload_heave_peak" : c.criteria[0].metric;
  const bool ok = RunPlotScript("plot_campaign.py", {(dir / "campaign.csv").string(), dir.string(),
                                                     c.plot_x, c.plot_y, metric});
  return ok ? nlohmann::json({"operability.png", "heatmap_" + metric + ".png"}) : nullptr;
}

}  // namespace

std::span<const ParamSpec> CampaignSpecs() { return kCampaignSpecs; }

bool Criterion::Holds(double v) const {
  switch (op) {
    case Op::kLe: return v <= limit;
    case Op::kLt: return v < limit;
    case Op::kGe: return v >= limit;
    case Op::kGt: return v > limit;
    case Op::kEq: return v == limit;
    case Op::kNe: return v != limit;
  }
  return false;
}

double Criterion::Margin(double v) const {
  const double scale = limit != 0 ? std::abs(limit) : 1.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // A zero limit that holds (no hits, no time beyond a bound) has no margin to show: it never
  // governs a passing case.
  if (limit == 0 && Holds(v)) return kInf;
  switch (op) {
    case Op::kLe:
    case Op::kLt: return Holds(v) ? (limit - v) / scale : -std::max((v - limit) / scale, 0.0);
    case Op::kGe:
    case Op::kGt: return Holds(v) ? (v - limit) / scale : -std::max((limit - v) / scale, 0.0);
    case Op::kEq: return Holds(v) ? kInf : -std::abs(v - limit) / scale;
    case Op::kNe: return Holds(v) ? kInf : -kInf;
  }
  return 0;
}

Criterion ParseCriterion(const std::string& name, const std::string& text) {
  static constexpr std::pair<const char*, Criterion::Op> kOps[] = {
      {"<=", Criterion::Op::kLe}, {">=", Criterion::Op::kGe}, {"==", Criterion::Op::kEq},
      {"!=", Criterion::Op::kNe}, {"<", Criterion::Op::kLt},  {">", Criterion::Op::kGt}};
  Criterion c;
  c.name = name;
  c.text = text;
  const std::string where = "criteria." + name + " = \"" + text + "\"";
  if (name.empty() || name.find_first_of(",\"\n ") != std::string::npos) {
    FailConfig(where + ": a criterion's name must be one word");
  }
  for (const auto& [sym, op] : kOps) {
    const size_t at = text.find(sym);
    if (at == std::string::npos) continue;
    std::string metric = text.substr(0, at);
    metric.erase(0, metric.find_first_not_of(' '));
    metric.erase(metric.find_last_not_of(' ') + 1);
    const std::string rest = text.substr(at + std::string(sym).size());
    if (metric.empty() || metric.find_first_of(" <>=!") != std::string::npos) break;
    if (!ParseReal(rest, &c.limit)) {
      FailConfig(where + ": the limit \"" + rest + "\" is not a number");
    }
    c.metric = metric;
    c.op = op;
    return c;
  }
  FailConfig(where + ": expected \"metric op limit\" with op one of <=, <, >=, >, ==, !=");
}

Campaign ParseCampaign(const std::string& yaml_text, const std::string& dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
    LimitYamlSize(root, "campaign YAML");
    RejectDuplicateKeys(root, "");
  } catch (const YAML::Exception& e) {
    FailConfig(std::string("campaign YAML: ") + e.what());
  }
  CheckKeys(root, "", {"base", "sweep", "criteria", "keep", "plot"});
  Campaign c;
  ReadBase(root["base"], dir, &c);
  const YAML::Node sweep = root["sweep"];
  if (!sweep) FailConfig("sweep: required, not given (grid, list or random)");
  CheckKeys(sweep, "sweep", {"grid", "list", "random"});
  c.cases = {CaseKeys{}};
  auto combine = [&](const std::vector<CaseKeys>& part) {
    std::vector<CaseKeys> next;
    for (const CaseKeys& a : c.cases) {
      for (const CaseKeys& b : part) {
        CaseKeys k = a;
        k.insert(k.end(), b.begin(), b.end());
        next.push_back(k);
      }
    }
    c.cases = std::move(next);
  };
  // The case count, from the parts' sizes before any is expanded: a few lines of YAML can ask
  // for 10^10 cases.
  double planned = 1;
  if (sweep["grid"] && sweep["grid"].IsMap()) {
    for (const auto& kv : sweep["grid"]) planned *= std::max<size_t>(1, kv.second.size());
  }
  if (sweep["list"] && sweep["list"].IsSequence()) {
    planned *= std::max<size_t>(1, sweep["list"].size());
  }
  if (sweep["random"] && sweep["random"]["count"]) {
    planned *= CampaignInteger(sweep["random"]["count"], "sweep.random.count");
  }
  if (planned > kMaxCases) {
    FailConfig("sweep: " + FormatFigure(planned) + " cases (the grid's values multiplied, times "
               "the list's and the random count); allowed: at most " +
               FormatFigure(kMaxCases) + " (each is validated, then run)");
  }
  if (sweep["grid"]) combine(GridCases(sweep["grid"], &c.swept));
  if (sweep["list"]) combine(ListCases(sweep["list"], &c.swept));
  if (sweep["random"]) combine(RandomCases(sweep["random"], &c.swept));
  std::set<std::string> seen;
  for (const std::string& k : c.swept) {
    if (!seen.insert(k).second) FailConfig("sweep: " + k + " is swept by two parts");
  }
  if (root["criteria"]) {
    if (!root["criteria"].IsMap()) FailConfig("criteria: expected {name: \"metric op limit\"}");
    for (const auto& kv : root["criteria"]) {
      const std::string name = kv.first.as<std::string>();
      c.criteria.push_back(ParseCriterion(name, ScalarText(kv.second, "criteria." + name)));
    }
  }
  c.keep = ReadKeep(root["keep"], c.cases.size(), &c.keep_frames);
  ParamSet plot(kCampaignSpecs, "");
  if (root["plot"]) {
    CheckKeys(root["plot"], "plot", {"x", "y", "metric"});
    for (const char* k : {"x", "y", "metric"}) {
      if (root["plot"][k]) {
        plot.Set(std::string("plot.") + k, ScalarText(root["plot"][k], std::string("plot.") + k));
      }
    }
    for (const char* k : {"plot.x", "plot.y"}) {
      if (plot.IsSet(k) && std::find(c.swept.begin(), c.swept.end(), plot.Text(k)) == c.swept.end()) {
        FailConfig(std::string(k) + " = \"" + plot.Text(k) + "\": not a swept key");
      }
    }
  }
  c.plot_x = plot.Text("plot.x");
  c.plot_y = plot.Text("plot.y");
  c.plot_metric = plot.Text("plot.metric");
  return c;
}

Campaign LoadCampaign(const std::string& path) {
  RequireInputFile(path, "campaign \"" + path + "\"", kMaxScenarioBytes);
  std::ifstream in(path);
  if (!in) FailConfig("campaign \"" + path + "\": cannot be opened");
  Campaign c = ParseCampaign(Slurp(path), fs::absolute(path).parent_path().string());
  c.path = path;
  return c;
}

Scenario CaseScenario(const Campaign& c, size_t i) {
  std::vector<std::string> sets = c.base_sets;
  for (const auto& [k, v] : c.cases.at(i)) sets.push_back(k + "=" + v);
  Scenario s = ParseScenario(c.base_text, c.base_dir, sets);
  s.path = c.base_file;
  return s;
}

nlohmann::json RunCampaign(const Campaign& c, const std::string& out_dir,
                           const CampaignOptions& options) {
  const fs::path dir(out_dir);
  if (out_dir.empty()) FailConfig("--out \"\": give the campaign's output folder");
  if (options.jobs < 1 || options.jobs > 1024) {
    FailConfig("--jobs " + std::to_string(options.jobs) + ": out of range; allowed: [1, 1024]");
  }
  if (options.engine != "local" && options.engine != "ray") {
    FailConfig("--engine " + options.engine + ": unknown; allowed: local|ray");
  }
  if (options.engine == "ray" && std::find(c.keep.begin(), c.keep.end(), true) != c.keep.end()) {
    FailConfig("keep.cases: run folders are written by the local engine only (--engine local)");
  }
  const std::vector<std::string> digests = Validate(c, options.jobs);
  if (options.engine == "ray") {
    for (size_t i = 0; i < c.cases.size(); ++i) RequireSingleFile(CaseScenario(c, i).model);
  }
  RequireOutputApartFromInputs(dir.string(), "--out", {{"campaign", c.path},
                                                       {"base scenario", c.base_file}});
  ClaimFolder(c, dir);
  size_t stale = 0;
  std::vector<nlohmann::json> records = ReadRecords(c, dir, digests, &stale);
  std::vector<size_t> pending;
  for (size_t i = 0; i < records.size(); ++i) if (records[i].is_null()) pending.push_back(i);
  if (options.progress && pending.size() < records.size()) {
    std::fprintf(stderr, "campaign: resuming, %zu of %zu cases already done\n",
                 records.size() - pending.size(), records.size());
  }
  if (options.progress && stale > 0) {
    std::fprintf(stderr, "campaign: %zu cases' records ran on other inputs (the model, a record, "
                 "an RAO table or the build changed since): they run again\n", stale);
  }
  if (options.engine == "ray" && !pending.empty()) {
    RunOnRay(c, pending, digests, dir, options);
    records = ReadRecords(c, dir, digests);
    for (size_t i : pending) {
      if (records[i].is_null()) FailConfig("--engine ray: no record came back for case " +
                                           std::to_string(i) + "; rerun to resume");
    }
  } else if (!pending.empty()) {
    CampaignProgress progress(options.progress, records.size(), records.size() - pending.size());
    ParallelFor(pending.size(), options.jobs, [&](size_t k) {
      const size_t i = pending[k];
      const fs::path run_dir = dir / "runs" / CaseName(i);
      nlohmann::json r = CaseRecord(i, c.cases[i], [&] { return CaseScenario(c, i); },
                                    c.keep[i], c.keep_frames, run_dir);
      r["inputs"] = digests[i];
      WriteAtomically(dir / "cases" / (CaseName(i) + ".json"), r.dump(2) + "\n");
      const Score s = Evaluate(c, r);
      progress.Add(s.pass, !r["error"].get<std::string>().empty());
      records[i] = std::move(r);
    });
  }
  nlohmann::json summary = Assemble(c, records, dir);
  if (options.plots) summary["plots"] = Plots(c, dir);
  return summary;
}

nlohmann::json RunCasePack(const nlohmann::json& pack) {
  char tmpl[] = "/tmp/ahc_case_XXXXXX";
  const char* made = mkdtemp(tmpl);
  if (!made) FailConfig("ahc case: cannot make a temporary folder");
  const fs::path tmp(made);
  CaseKeys keys;
  nlohmann::json record;
  try {
    for (const auto& [k, v] : pack.at("keys").items()) keys.emplace_back(k, v.get<std::string>());
    for (const auto& [name, text] : pack.at("files").items()) {
      if (name.find('/') != std::string::npos) FailConfig("ahc case: bad file name " + name);
      std::ofstream(tmp / name, std::ios::binary) << text.get<std::string>();
    }
    const std::string base = pack.at("base").get<std::string>();
    const std::vector<std::string> sets = pack.at("sets").get<std::vector<std::string>>();
    record = CaseRecord(pack.at("case").get<size_t>(), keys,
                        [&] { return ParseScenario(base, tmp.string(), sets); }, false, false, {});
    record["inputs"] = pack.value("inputs", "");
  } catch (const nlohmann::json::exception& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    FailConfig(std::string("ahc case: malformed pack: ") + e.what());
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return record;
}

}  // namespace ahc::app
