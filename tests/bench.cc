// More benchmarks (prints figures; not a test): the rope with mass per segment, SMOPA per sample,
// campaign throughput. The step, frame and demo figures are `ahc bench`'s (src/app/bench_cmd.h).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <filesystem>
#include <fstream>

#include "src/app/campaign.h"
#include "src/app/model.h"
#include "src/core/sea/sea_state.h"
#include "src/core/sensing/predictor.h"
#include "tests/rope_column.h"

int main() {
  using Clock = std::chrono::steady_clock;
  for (int segments : {25, 50, 100, 200}) {
    // The rope with mass: 2000 m column, 4 t payload, no frames.
    ahc::testing::Column c;
    c.length = 2000;
    c.segments = segments;
    ahc::app::ModelPtr model = ahc::testing::LoadColumn(c);
    ahc::app::DataPtr data(mj_makeData(model.get()));
    const int steps = 20000;
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) mj_step(model.get(), data.get());
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("step (ahc.rope 2000 m, %d segments): %.2f us/step, %.0f x real time, %.3f us "
                "per segment\n", segments, 1e6 * s / steps, steps * model->opt.timestep / s,
                1e6 * s / steps / segments);
  }
  for (const char* method : {"peaks", "pem"}) {
    // SMOPA alone on a JONSWAP record at 20 Hz: cost per sample, identifications included.
    ahc::ParamSet sea_set(ahc::SeaStateParams::Specs(), "sea.");
    sea_set.Set("kind", "irregular");
    const ahc::SeaState sea(ahc::SeaStateParams::From(sea_set));
    ahc::ParamSet set(ahc::PredictorParams::Specs(), "");
    set.Set("predictor_identification", method);
    ahc::PredictorParams p = ahc::PredictorParams::From(set);
    p.horizon = 0.5;
    p.sample_rate = 20;
    ahc::SmopaPredictor smopa(p);
    std::vector<double> z(20 * 600);
    for (size_t i = 0; i < z.size(); ++i) z[i] = sea.Heave(i / 20.0).z;
    const auto t0 = Clock::now();
    double sink = 0;
    for (double v : z) sink += smopa.Sample(v).w;
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("SMOPA (%s), 600 s at 20 Hz: %.1f us/sample, %.1f ms per identification "
                "(checksum %.3g)\n", method, 1e6 * s / z.size(), 1e3 * s / 58.0, sink);
  }
  // Campaign throughput: 8 JONSWAP cases of 120 s, --jobs 1 against --jobs 2.
  const std::string yaml = "base:\n  scenario: " + std::string(AHC_SOURCE_DIR) +
                           "/models/scenarios/jonswap_overrange.yaml\n  duration: 120\n"
                           "sweep:\n  grid:\n    sea.seed: [1, 2, 3, 4, 5, 6, 7, 8]\n";
  const ahc::app::Campaign c = ahc::app::ParseCampaign(yaml, "/");
  double wall[2] = {0, 0};
  for (int jobs : {1, 2}) {
    const std::string out = "/tmp/ahc_bench_campaign_" + std::to_string(jobs);
    std::filesystem::remove_all(out);
    ahc::app::CampaignOptions o;
    o.jobs = jobs;
    o.progress = false;
    o.plots = false;
    const auto c0 = Clock::now();
    ahc::app::RunCampaign(c, out, o);
    wall[jobs - 1] = std::chrono::duration<double>(Clock::now() - c0).count();
    std::filesystem::remove_all(out);
  }
  std::printf("campaign, 8 cases of 120 s: --jobs 1 %.2f s, --jobs 2 %.2f s: %.2fx the "
              "throughput (%u hardware threads)\n", wall[0], wall[1], wall[0] / wall[1],
              std::thread::hardware_concurrency());
  return 0;
}
