// Benchmark (prints figures; not a test): cost of a scene step and of a rendered frame.
#include <chrono>
#include <cstdio>
#include <string>

#include "src/app/model.h"
#include "src/app/renderer.h"

int main() {
  using Clock = std::chrono::steady_clock;
  const std::string scene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
  for (const char* kind : {"regular", "irregular"}) {
    ahc::app::ModelPtr model = ahc::app::LoadModel(scene, {{"ahc.vessel", {{"kind", kind}}}});
    ahc::app::DataPtr data(mj_makeData(model.get()));
    const int steps = 20000;
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) mj_step(model.get(), data.get());
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("step (%s sea): %.2f us/step, %.0f x real time at dt = %g s\n", kind,
                1e6 * s / steps, steps * model->opt.timestep / s, model->opt.timestep);
  }
  ahc::app::ModelPtr model = ahc::app::LoadModel(scene);
  ahc::app::DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  ahc::app::OffscreenRenderer r(model.get(), 640, 360, "overview");
  const int frames = 20;
  const auto t0 = Clock::now();
  for (int i = 0; i < frames; ++i) r.Render(model.get(), data.get(), "t", "0");
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("render 640x360 (OSMesa): %.1f frames/s\n", frames / s);
  return 0;
}
