// Headless rendering of a MuJoCo scene through OSMesa (software GL), PNG output, and a frame
// writer that draws and encodes on worker threads beside the simulation.
#ifndef AHC_APP_RENDERER_H_
#define AHC_APP_RENDERER_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/app/model.h"

namespace ahc::app {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first
};

// render.quality. Each preset overrides the model's <visual><quality> in the renderer's own copy
// of the model (the physics model is untouched):
//   fast: no shadows, no anti-aliasing, capsules and cylinders of 12 slices x 6 stacks;
//   high: sun shadows from a 1024 x 1024 map, 4x multisampling, 16 slices x 8 stacks.
enum class RenderQuality { kFast, kHigh };
RenderQuality ParseRenderQuality(const std::string& name);  // "fast" | "high"; else ConfigError
const char* RenderQualityName(RenderQuality q);

struct RenderSettings {
  int width = 640, height = 360;
  std::string camera;  // a camera of the model; empty: the free camera
  RenderQuality quality = RenderQuality::kHigh;
};

// Throws ConfigError if s cannot be rendered from m: an unknown camera, or a frame larger than the
// model's offscreen buffer.
void CheckRenderSettings(const mjModel* m, const RenderSettings& s);

// What the simulation thread owns: the render model, the camera and the scene update. A scene it
// fills holds a snapshot of d and can be drawn on any thread's canvas.
class SceneView {
 public:
  SceneView(const mjModel* m, const RenderSettings& s);  // CheckRenderSettings first
  const mjModel* model() const { return model_.get(); }
  void Update(const mjData* d, mjvScene* scene);
  void MakeScene(mjvScene* scene) const;  // mjv_defaultScene + mjv_makeScene for model()

 private:
  ModelPtr model_;  // a copy of m with the quality preset
  RenderQuality quality_;
  mjvCamera camera_;
  mjvOption option_;
};

// One OSMesa context + mjrContext. Use it on the thread that made it only; several canvases may
// share a thread (each draw makes its own context current).
class GlCanvas {
 public:
  // Throws ConfigError if the GL context cannot be made.
  GlCanvas(const mjModel* render_model, int width, int height);
  ~GlCanvas();
  GlCanvas(const GlCanvas&) = delete;
  GlCanvas& operator=(const GlCanvas&) = delete;
  // Draws the scene, with the overlay top-right as two columns (labels, values; empty strings
  // draw nothing), and reads it back.
  void Draw(mjvScene* scene, const std::string& labels, const std::string& values, Image* image);
  // Segmentation: each pixel holds 1 + the index of the mjvGeom that covers it (0: none).
  std::vector<int> DrawSegmentation(mjvScene* scene);

 private:
  void MakeCurrent();
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
  mjrContext context_;
  std::vector<uint8_t> bottom_up_;
};

// A scene view and a canvas on the calling thread. Throws ConfigError as CheckRenderSettings and
// GlCanvas do.
class OffscreenRenderer {
 public:
  OffscreenRenderer(const mjModel* m, const RenderSettings& s);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders d as it stands (positions from its last forward pass).
  Image Render(const mjData* d, const std::string& labels, const std::string& values);
  std::vector<int> RenderSegmentation(const mjData* d);
  // The last scene drawn: what each segmentation index shows.
  const mjvScene& scene() const { return scene_; }

 private:
  SceneView view_;
  mjvScene scene_;
  GlCanvas canvas_;
};

// Throws ConfigError when the file cannot be written.
void WritePng(const std::string& path, const Image& image);

// Frames drawn and PNG-encoded on `threads` workers, each with its own canvas, from scenes the
// simulation thread snapshots (SceneView::Update, microseconds). Write blocks only while every
// scene is still being drawn. The pixels do not depend on the number of threads.
class FrameWriter {
 public:
  // Throws ConfigError (as OffscreenRenderer) before any thread draws. A non-empty `video` also
  // streams the frames, in order, to ffmpeg (H.264 at `fps`); video_ok() tells how that went.
  FrameWriter(const mjModel* m, const RenderSettings& s, int threads,
              const std::string& video = "", double fps = 0);
  ~FrameWriter();  // waits for the frames in flight
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues d's frame for `png`. Throws the first error a worker met (e.g. an unwritable file).
  void Write(const mjData* d, std::string labels, std::string values, std::string png);
  // Waits until every queued frame is written; throws the first error a worker met.
  void Finish();
  int threads() const { return static_cast<int>(workers_.size()); }
  // After Finish: ffmpeg started, took every frame and exited 0.
  bool video_ok() const { return video_ok_; }

 private:
  struct Slot {
    mjvScene scene;
    std::string labels, values, png;
    int frame = 0;  // the order of Write calls
  };
  void Work(int width, int height);
  void SendToVideo(int frame, const Image* image);
  void RethrowLocked();

  SceneView view_;
  std::vector<Slot> slots_;
  std::vector<int> free_;  // slot indices
  std::deque<int> queued_;  // in the order written
  std::mutex mutex_;
  std::condition_variable changed_;
  bool stop_ = false;
  int busy_ = 0;  // slots queued or being drawn
  int started_ = 0;  // workers that made their canvas (or failed to)
  std::exception_ptr error_;
  int frames_ = 0;
  // The video: frames go to ffmpeg in order; a worker waits for its frame's turn.
  int video_pid_ = -1, video_fd_ = -1, video_next_ = 0;
  bool video_failed_ = false, video_ok_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace ahc::app

#endif  // AHC_APP_RENDERER_H_
