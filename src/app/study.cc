#include "src/app/study.h"

#include "src/app/model.h"
#include "src/core/studies/ideal.h"
#include <sstream>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/app/output.h"
#include "src/core/base/params.h"
#include "src/core/studies/double_integrator.h"



namespace ahc::app {

std::string ModelFile(const std::string& name) {
  return DataDir() + "/models/" + name;
}

bool RunPlotScript(const std::string& script, std::vector<std::string> args) {
  std::string python = PythonPath();
  args.insert(args.begin(), DataDir() + "/scripts/" + script);
  args.insert(args.begin(), python);
  const bool ok = RunProgram(args) == 0;
  if (!ok) std::fprintf(stderr, "warning: %s failed (needs %s with matplotlib)\n", script.c_str(),
                        python.c_str());
  return ok;
}

nlohmann::json DoubleIntegratorStudy(const std::string& out_dir, bool plots) {
  namespace fs = std::filesystem;
  using namespace ahc::di;
  const Problem p;
  const VsGains g;
  const Trajectory a = SimulateRefined(p, RefineTrajectory(p, 16, 401), g, 1e-5);
  const Trajectory b = SimulateVs(p, g, 1e-5);
  const Trajectory ideal = IdealTrajectory(p, 1e-6);
  // The CSV and the plots run on to 1 s: the next half-period, where x_d rises back above x1_lb,
  // shows property iii. Controller A and the ideal are the paper's, over its window [0, 0.5] s.
  Problem longer = p;
  longer.t_end = 1.0;
  const Trajectory b1 = SimulateVs(longer, g, 1e-5);
  MakeOutputFolder(out_dir);
  const fs::path csv_path = fs::path(out_dir) / "double_integrator.csv";
  OutputFile csv(csv_path);
  csv.Write("t,x_d,x1_A,x2_A,u_A,x1_B,x2_B,u_B,x1_ideal,x2_ideal\n");
  double err_a = 0, err_b = 0;
  int n = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = longer.t_end * i / 2000;
    const double xb = Sample(b1, b1.x1, t);
    if (t <= p.t_end + 1e-12) {
      const double xi = Sample(ideal, ideal.x1, t);
      const double xa = Sample(a, a.x1, t);
      csv.Printf("%.6f,%.9g,%.9g,%.9g,%.9g,", t, TargetAt(t).x, xa, Sample(a, a.x2, t),
                 Sample(a, a.u, t));
      err_a += (xa - xi) * (xa - xi);
      err_b += (xb - xi) * (xb - xi);
      ++n;
      csv.Printf("%.9g,%.9g,%.9g,%.9g,%.9g\n", xb, Sample(b1, b1.x2, t), Sample(b1, b1.u, t),
                 xi, Sample(ideal, ideal.x2, t));
    } else {  // A and the ideal are the paper's, over its window
      csv.Printf("%.6f,%.9g,nan,nan,nan,%.9g,%.9g,%.9g,nan,nan\n", t, TargetAt(t).x, xb,
                 Sample(b1, b1.x2, t), Sample(b1, b1.u, t));
    }
  }
  csv.Commit();
  nlohmann::json s;
  s["rms_error_to_ideal_A"] = std::sqrt(err_a / n);  // over the paper's window
  s["rms_error_to_ideal_B"] = std::sqrt(err_b / n);
  s["x1_min_B"] = *std::min_element(b.x1.begin(), b.x1.end());
  s["x2_min_B"] = *std::min_element(b.x2.begin(), b.x2.end());
  s["u_max_B"] = *std::max_element(b.u.begin(), b.u.end());
  s["x1_min_A"] = *std::min_element(a.x1.begin(), a.x1.end());
  s["x2_min_A"] = *std::min_element(a.x2.begin(), a.x2.end());
  s["u_max_A"] = *std::max_element(a.u.begin(), a.u.end());
  s["constraints"] = {{"x1_min", p.x1_lb}, {"x2_min", p.x2_lb}, {"u_max", p.u_ub}};
  // Property iii: tracking again once x_d is back above x1_lb (from 0.55 s).
  double late = 0, resumed = -1;
  for (size_t i = 0; i < b1.t.size(); ++i) {
    const double e = std::abs(b1.x1[i] - TargetAt(b1.t[i]).x);
    if (b1.t[i] >= 0.85) late = std::max(late, e);
    if (b1.t[i] >= 0.55 && e > 2e-3) resumed = -1;
    if (b1.t[i] >= 0.55 && e <= 2e-3 && resumed < 0) resumed = b1.t[i];
  }
  s["tracking_error_B_after_0.85s"] = late;
  s["tracking_within_2mm_B_from"] = resumed;  // and stays within 2 mm to 1 s
  s["t_end"] = longer.t_end;
  WriteOutputFile(fs::path(out_dir) / "double_integrator.json", s.dump(2) + "\n");
  if (plots) s["plots"] = RunPlotScript("plot_double_integrator.py", {csv_path.string(), out_dir});
  return s;
}

namespace {


}  // namespace

void ReadSignal(const std::string& path, const std::string& column, std::vector<double>* t,
                std::vector<double>* z) {
  RequireInputFile(path, "--input \"" + path + "\"", kMaxRecordBytes);
  std::ifstream in(path);
  if (!in) FailConfig("--input \"" + path + "\": cannot be opened");
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  int it = -1, iz = -1;
  for (int i = 0; i < static_cast<int>(cols.size()); ++i) {
    if (cols[i] == "t" || cols[i] == "time") it = i;
    const bool wanted = column.empty() ? (cols[i] == "z" || cols[i] == "crane_tip_z")
                                       : cols[i] == column;
    if (wanted) iz = i;
  }
  if (it < 0 || iz < 0) {
    FailConfig("--input \"" + path + "\" line 1: header \"" + header + "\"; expected " +
               (column.empty() ? std::string("t,z or a timeseries.csv with time and crane_tip_z")
                               : "a t or time column and the column \"" + column + "\""));
  }
  std::string line;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    double tv, zv;
    if (static_cast<int>(f.size()) != static_cast<int>(cols.size()) || !ParseReal(f[it], &tv) ||
        !ParseReal(f[iz], &zv)) {
      FailConfig("--input \"" + path + "\" line " + std::to_string(number) + ": \"" + line +
                 "\" does not match the header's " + std::to_string(cols.size()) + " numbers");
    }
    if (!t->empty() && !(tv > t->back())) {
      FailConfig("--input \"" + path + "\" line " + std::to_string(number) + ": t = " +
                 FormatNumber(tv) + " does not increase");
    }
    t->push_back(tv);
    z->push_back(zv);
  }
  if (t->size() < 4) FailConfig("--input \"" + path + "\": fewer than 4 samples");
}

nlohmann::json IdealStudy(const std::string& input, const std::string& out_dir,
                          const IdealOptions& o) {
  std::vector<double> t, z;
  ReadSignal(input, "", &t, &z);
  const double span = t.back() - t.front();
  if (!(o.dt > 0) || o.dt > span / 4) {
    FailConfig("--dt = " + FormatNumber(o.dt) + " s: must be in (0, " + FormatNumber(span / 4) +
               "] s for this record");
  }
  if (!(o.settle >= 0) || o.settle >= span) {
    FailConfig("--settle = " + FormatNumber(o.settle) + " s: must be in [0, " +
               FormatNumber(span) + ") s for this record");
  }
  // The QP's size is the record's span over dt: bounded before anything is allocated.
  if (span / o.dt > kIdealMaxSamples) {
    FailConfig("--input \"" + input + "\": spans " + FormatNumber(span) + " s, " +
               FormatFigure(span / o.dt) + " samples at --dt " + FormatNumber(o.dt) +
               " s; allowed: at most " + FormatFigure(kIdealMaxSamples) +
               " (a longer --dt, or a shorter record)");
  }
  namespace fs = std::filesystem;
  const fs::path csv_path = fs::path(out_dir) / "ideal.csv";
  const fs::path json_path = fs::path(out_dir) / "ideal.json";
  RequireNotAnInput(csv_path, "--out", {{"input", input}});
  RequireNotAnInput(json_path, "--out", {{"input", input}});
  // Resample (linear) every dt from the record's start.
  std::vector<double> w, ts;
  size_t j = 0;
  for (long i = 0;; ++i) {
    const double ti = t.front() + i * o.dt;
    if (ti > t.back() + 1e-12) break;
    while (j + 2 < t.size() && t[j + 1] < ti) ++j;
    const double f = std::clamp((ti - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    ts.push_back(ti);
    w.push_back(z[j] + f * (z[j + 1] - z[j]));
  }
  IdealBounds b;
  b.position_min = -o.position_bound, b.position_max = o.position_bound;
  b.velocity_min = -o.velocity_bound, b.velocity_max = o.velocity_bound;
  b.acceleration_max = o.acceleration_bound;
  const IdealResult r = IdealTracking(w, o.dt, b);
  size_t first = 0;
  while (first < ts.size() && ts[first] - ts.front() < o.settle) ++first;
  MakeOutputFolder(out_dir);
  OutputFile csv(csv_path);
  csv.Write("t,w,x,v,a\n");
  for (size_t i = 0; i < ts.size(); ++i) {
    csv.Printf("%.6f,%.9g,%.9g,%.9g,%.9g\n", ts[i], w[i], r.x[i], r.v[i],
               i < r.a.size() ? r.a[i] : 0.0);
  }
  csv.Commit();
  nlohmann::json s;
  s["heave_reduction"] = HeaveReduction(w, r.x, first);
  s["settle"] = o.settle;
  s["dt"] = o.dt;
  s["samples"] = ts.size();
  s["position_bound"] = o.position_bound;
  s["velocity_bound"] = o.velocity_bound;
  s["acceleration_bound"] = o.acceleration_bound;
  s["objective"] = r.objective;
  s["input"] = input;
  WriteOutputFile(json_path, s.dump(2) + "\n");
  return s;
}

}  // namespace ahc::app
