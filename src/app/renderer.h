// Headless rendering of a MuJoCo scene through OSMesa (software GL), and PNG output.
#ifndef AHC_APP_RENDERER_H_
#define AHC_APP_RENDERER_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace ahc::app {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first
};

// One OSMesa context + mjrContext. Not thread-safe; one per thread.
class OffscreenRenderer {
 public:
  // m's offscreen buffer is enlarged if smaller than width x height. Throws ConfigError if the
  // camera is unknown or the GL context cannot be made.
  OffscreenRenderer(const mjModel* m, int width, int height, const std::string& camera);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders d as it stands (positions from its last forward pass). The overlay is drawn top-right
  // as two columns (labels, values); empty strings draw nothing.
  Image Render(const mjModel* m, mjData* d, const std::string& labels,
               const std::string& values);

  // Segmentation render: each pixel holds 1 + the index of the mjvGeom that covers it (0: none).
  // geoms() then tells what object each index shows.
  std::vector<int> RenderSegmentation(const mjModel* m, mjData* d);
  const mjvScene& scene() const { return scene_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
  mjvCamera camera_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
};

// Throws ConfigError when the file cannot be written.
void WritePng(const std::string& path, const Image& image);

}  // namespace ahc::app

#endif  // AHC_APP_RENDERER_H_
