#include "src/app/study.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/core/double_integrator.h"
#include "src/core/params.h"

extern char** environ;

#ifndef AHC_PYTHON
#define AHC_PYTHON "python3"
#endif
#ifndef AHC_SOURCE_DIR
#define AHC_SOURCE_DIR "."
#endif

namespace ahc::app {

bool RunPlotScript(const std::string& script, std::vector<std::string> args) {
  const char* env = std::getenv("AHC_PYTHON");
  std::string python = env && *env ? env : AHC_PYTHON;
  args.insert(args.begin(), std::string(AHC_SOURCE_DIR) + "/scripts/" + script);
  args.insert(args.begin(), python);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  int status = -1;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) == 0) {
    waitpid(pid, &status, 0);
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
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
  fs::create_directories(out_dir);
  const fs::path csv_path = fs::path(out_dir) / "double_integrator.csv";
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) FailConfig("cannot write " + csv_path.string());
  std::fprintf(csv, "t,x_d,x1_A,x2_A,u_A,x1_B,x2_B,u_B,x1_ideal,x2_ideal\n");
  double err_a = 0, err_b = 0;
  int n = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = p.t_end * i / 1000;
    const double xi = Sample(ideal, ideal.x1, t);
    const double xa = Sample(a, a.x1, t), xb = Sample(b, b.x1, t);
    std::fprintf(csv, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, TargetAt(t).x, xa,
                 Sample(a, a.x2, t), Sample(a, a.u, t), xb, Sample(b, b.x2, t), Sample(b, b.u, t),
                 xi, Sample(ideal, ideal.x2, t));
    err_a += (xa - xi) * (xa - xi);
    err_b += (xb - xi) * (xb - xi);
    ++n;
  }
  std::fclose(csv);
  nlohmann::json s;
  s["rms_error_to_ideal_A"] = std::sqrt(err_a / n);
  s["rms_error_to_ideal_B"] = std::sqrt(err_b / n);
  s["x1_min_B"] = *std::min_element(b.x1.begin(), b.x1.end());
  s["x2_min_B"] = *std::min_element(b.x2.begin(), b.x2.end());
  s["u_max_B"] = *std::max_element(b.u.begin(), b.u.end());
  s["x1_min_A"] = *std::min_element(a.x1.begin(), a.x1.end());
  s["x2_min_A"] = *std::min_element(a.x2.begin(), a.x2.end());
  s["u_max_A"] = *std::max_element(a.u.begin(), a.u.end());
  s["constraints"] = {{"x1_min", p.x1_lb}, {"x2_min", p.x2_lb}, {"u_max", p.u_ub}};
  // Property iii needs the next half-period, where x_d rises back above x1_lb.
  Problem longer = p;
  longer.t_end = 1.0;
  const Trajectory b1 = SimulateVs(longer, g, 1e-5);
  double late = 0;
  for (size_t i = 0; i < b1.t.size(); ++i) {
    if (b1.t[i] >= 0.75) late = std::max(late, std::abs(b1.x1[i] - TargetAt(b1.t[i]).x));
  }
  s["tracking_error_B_after_0.75s"] = late;
  std::ofstream(fs::path(out_dir) / "double_integrator.json") << s.dump(2) << "\n";
  if (plots) s["plots"] = RunPlotScript("plot_double_integrator.py", {csv_path.string(), out_dir});
  return s;
}

}  // namespace ahc::app
