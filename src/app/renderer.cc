#include "src/app/renderer.h"

#include <GL/osmesa.h>
#include <png.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include "src/app/output.h"
#include "src/core/base/params.h"

namespace ahc::app {

namespace {

struct QualityPreset {
  RenderQuality quality;
  const char* name;
  bool shadows;
  int shadowsize, offsamples, numslices, numstacks;
};
// llvmpipe's cost is mostly per triangle (a 320x180 frame costs as much as a 640x360 one), so the
// tessellation is the lever; MuJoCo's defaults (28 x 16) are for GPUs.
constexpr QualityPreset kPresets[] = {
    {RenderQuality::kFast, "fast", false, 1024, 0, 12, 6},
    {RenderQuality::kHigh, "high", true, 1024, 4, 16, 8},
};

const QualityPreset& PresetOf(RenderQuality q) {
  for (const QualityPreset& p : kPresets) {
    if (p.quality == q) return p;
  }
  return kPresets[0];
}

}  // namespace

RenderQuality ParseRenderQuality(const std::string& name) {
  for (const QualityPreset& p : kPresets) {
    if (name == p.name) return p.quality;
  }
  FailConfig("render.quality = \"" + name + "\": allowed: fast | high");
}

const char* RenderQualityName(RenderQuality q) { return PresetOf(q).name; }

void CheckRenderSettings(const mjModel* m, const RenderSettings& s) {
  if (!s.camera.empty() && mj_name2id(m, mjOBJ_CAMERA, s.camera.c_str()) < 0) {
    FailConfig("render.camera = \"" + s.camera + "\": no such camera in the model");
  }
  if (m->vis.global.offwidth < s.width || m->vis.global.offheight < s.height) {
    FailConfig("render: the model's offscreen buffer (visual/global offwidth x offheight = " +
               std::to_string(m->vis.global.offwidth) + "x" +
               std::to_string(m->vis.global.offheight) + ") is smaller than the frame " +
               std::to_string(s.width) + "x" + std::to_string(s.height));
  }
}

// ---- SceneView

SceneView::SceneView(const mjModel* m, const RenderSettings& s) : quality_(s.quality) {
  CheckRenderSettings(m, s);
  model_.reset(mj_copyModel(nullptr, m));
  const QualityPreset& p = PresetOf(s.quality);
  mjVisual& v = model_->vis;
  v.quality.shadowsize = p.shadowsize;
  v.quality.offsamples = p.offsamples;
  v.quality.numslices = p.numslices;
  v.quality.numstacks = p.numstacks;
  // The offscreen buffer of the frame's size: mjr_makeContext allocates it per canvas (4x
  // multisampled), and a frame clears all of it.
  v.global.offwidth = s.width;
  v.global.offheight = s.height;
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  if (!s.camera.empty()) {
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = mj_name2id(m, mjOBJ_CAMERA, s.camera.c_str());
  }
}

void SceneView::MakeScene(mjvScene* scene) const {
  mjv_defaultScene(scene);
  mjv_makeScene(model_.get(), scene, 4000);
}

void SceneView::Update(const mjData* d, mjvScene* scene) {
  // mjv_updateScene takes mjData* for the plugins' visualize callbacks, which only read it.
  mjv_updateScene(model_.get(), const_cast<mjData*>(d), &option_, nullptr, &camera_, mjCAT_ALL,
                  scene);
  scene->flags[mjRND_SHADOW] = PresetOf(quality_).shadows;
  scene->flags[mjRND_SEGMENT] = 0;
  scene->flags[mjRND_IDCOLOR] = 0;
}

// ---- GlCanvas

struct GlCanvas::Gl {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;
};

GlCanvas::GlCanvas(const mjModel* render_model, int width, int height)
    : gl_(new Gl), width_(width), height_(height) {
  // The GL context must be current before mjr_makeContext.
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) FailConfig("render: OSMesaCreateContextExt failed");
  gl_->buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(gl_->context);
    FailConfig("render: OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
               std::to_string(height));
  }
  mjr_defaultContext(&context_);
  mjr_makeContext(render_model, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  bottom_up_.resize(static_cast<size_t>(width) * height * 3);
}

GlCanvas::~GlCanvas() {
  // mjr_freeContext frees the GL objects of the current context: make it this one.
  OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjr_freeContext(&context_);
  if (gl_->context) OSMesaDestroyContext(gl_->context);
}

void GlCanvas::MakeCurrent() {
  // Another canvas on this thread may have been made current since (or destroyed).
  OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
}

void GlCanvas::Draw(mjvScene* scene, const std::string& labels, const std::string& values,
                    Image* image) {
  MakeCurrent();
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, scene, &context_);
  if (!labels.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, labels.c_str(), values.c_str(),
                &context_);
  }
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  image->width = width_;
  image->height = height_;
  image->rgb.resize(bottom_up_.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(bottom_up_.data() + (height_ - 1 - y) * row, row, image->rgb.data() + y * row);
  }
}

std::vector<int> GlCanvas::DrawSegmentation(mjvScene* scene) {
  MakeCurrent();
  scene->flags[mjRND_SEGMENT] = 1;
  scene->flags[mjRND_IDCOLOR] = 1;
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, scene, &context_);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  scene->flags[mjRND_SEGMENT] = 0;
  scene->flags[mjRND_IDCOLOR] = 0;
  std::vector<int> ids(static_cast<size_t>(width_) * height_);
  const uint8_t* rgb = bottom_up_.data();
  for (size_t i = 0; i < ids.size(); ++i) {
    ids[i] = rgb[3 * i] + (rgb[3 * i + 1] << 8) + (rgb[3 * i + 2] << 16);
  }
  return ids;
}

// ---- OffscreenRenderer

OffscreenRenderer::OffscreenRenderer(const mjModel* m, const RenderSettings& s)
    : view_(m, s), scene_(), canvas_(view_.model(), s.width, s.height) {
  view_.MakeScene(&scene_);
}

OffscreenRenderer::~OffscreenRenderer() { mjv_freeScene(&scene_); }

Image OffscreenRenderer::Render(const mjData* d, const std::string& labels,
                                const std::string& values) {
  view_.Update(d, &scene_);
  Image image;
  canvas_.Draw(&scene_, labels, values, &image);
  return image;
}

std::vector<int> OffscreenRenderer::RenderSegmentation(const mjData* d) {
  view_.Update(d, &scene_);
  return canvas_.DrawSegmentation(&scene_);
}

// ---- PNG

void WritePng(const std::string& path, const Image& image) {
  OutputFile out(path);  // complete or not there: a full disk leaves no half frame
  std::FILE* f = out.stream();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    FailOutput(path, "libpng failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Rendered frames are mostly flat colour: unfiltered rows at level 3 are smaller than
  // libpng's adaptive filters at level 6 and take a quarter of the time (4 ms at 640x360).
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.rgb.data() + static_cast<size_t>(y) *
                                                                   image.width * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.Commit();
}

// ---- FrameWriter

FrameWriter::FrameWriter(const mjModel* m, const RenderSettings& s, int threads,
                         const std::string& video, double fps)
    : view_(m, s) {
  threads = std::max(1, threads);
  // Two scenes per worker: one drawn while the simulation fills the next.
  slots_.resize(2 * threads);
  for (size_t i = 0; i < slots_.size(); ++i) {
    view_.MakeScene(&slots_[i].scene);
    free_.push_back(static_cast<int>(i));
  }
  if (!video.empty()) {
    // Raw RGB straight from the canvas: no PNG decoding, and the video is done with the frames.
    // x264 on one thread at "veryfast": a third of its default CPU, beside the drawing workers.
    video_pid_ = SpawnWithInput(
        {"ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
         std::to_string(s.width) + "x" + std::to_string(s.height), "-framerate",
         FormatNumber(fps), "-i", "pipe:0", "-c:v", "libx264", "-preset", "veryfast", "-threads",
         "1", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4",
         video},
        &video_fd_);
    video_failed_ = video_pid_ < 0;
  }
  for (int i = 0; i < threads; ++i) {
    workers_.emplace_back([this, w = s.width, h = s.height] { Work(w, h); });
  }
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return started_ == threads; });
    error = error_;
  }
  if (error) {
    // No destructor runs after a throwing constructor: stop, join and free here.
    try {
      Finish();
    } catch (...) {
    }
    for (Slot& slot : slots_) mjv_freeScene(&slot.scene);
    std::rethrow_exception(error);
  }
}

FrameWriter::~FrameWriter() {
  try {
    Finish();
  } catch (...) {
    // An error here was already reported by Write or Finish, or the run is being unwound.
  }
  for (Slot& slot : slots_) mjv_freeScene(&slot.scene);
}

void FrameWriter::Work(int width, int height) {
  std::unique_ptr<GlCanvas> canvas;
  try {
    canvas = std::make_unique<GlCanvas>(view_.model(), width, height);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++started_;
  }
  changed_.notify_all();
  if (!canvas) return;
  Image image;
  for (;;) {
    int index;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !queued_.empty(); });
      if (queued_.empty()) return;  // stop_ and nothing left
      index = queued_.front();
      queued_.pop_front();
    }
    Slot& slot = slots_[index];
    bool drawn = false;
    try {
      canvas->Draw(&slot.scene, slot.labels, slot.values, &image);
      drawn = true;
      WritePng(slot.png, image);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (video_pid_ >= 0) SendToVideo(slot.frame, drawn ? &image : nullptr);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(index);
      --busy_;
    }
    changed_.notify_all();
  }
}

void FrameWriter::SendToVideo(int frame, const Image* image) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return video_next_ == frame; });
  }
  // Only the worker whose turn it is gets here; the lock hand-over orders the writes.
  if (!image) video_failed_ = true;
  const char* p = reinterpret_cast<const char*>(image ? image->rgb.data() : nullptr);
  size_t left = image ? image->rgb.size() : 0;
  while (!video_failed_ && left > 0) {
    const ssize_t n = send(video_fd_, p, left, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      video_failed_ = true;  // ffmpeg has gone: the frames still go on
      break;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++video_next_;
  }
  changed_.notify_all();
}

void FrameWriter::RethrowLocked() {
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void FrameWriter::Write(const mjData* d, std::string labels, std::string values,
                        std::string png) {
  int index;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stop_) throw std::logic_error("FrameWriter::Write after Finish");
    RethrowLocked();
    changed_.wait(lock, [&] { return !free_.empty() || error_; });
    RethrowLocked();
    index = free_.back();
    free_.pop_back();
  }
  // The slot is ours until queued: fill it outside the lock.
  Slot& slot = slots_[index];
  view_.Update(d, &slot.scene);
  slot.labels = std::move(labels);
  slot.values = std::move(values);
  slot.png = std::move(png);
  slot.frame = frames_++;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.push_back(index);
    ++busy_;
  }
  changed_.notify_all();
}

void FrameWriter::Finish() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return busy_ == 0; });
    stop_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : workers_) {
    if (t.joinable()) t.join();
  }
  if (video_fd_ >= 0) {
    close(video_fd_);  // end of input
    video_fd_ = -1;
  }
  if (video_pid_ >= 0) {
    video_ok_ = WaitProgram(video_pid_) == 0 && !video_failed_;
    video_pid_ = -1;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  RethrowLocked();
}

}  // namespace ahc::app
