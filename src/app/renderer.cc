#include "src/app/renderer.h"

#include <GL/osmesa.h>
#include <png.h>

#include <algorithm>
#include <cstdio>

#include "src/core/params.h"

namespace ahc::app {

struct OffscreenRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height, const std::string& camera)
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
  if (m->vis.global.offwidth < width || m->vis.global.offheight < height) {
    OSMesaDestroyContext(gl_->context);
    FailConfig("render: the model's offscreen buffer (visual/global offwidth x offheight = " +
               std::to_string(m->vis.global.offwidth) + "x" +
               std::to_string(m->vis.global.offheight) + ") is smaller than the frame " +
               std::to_string(width) + "x" + std::to_string(height));
  }

  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  if (!camera.empty()) {
    const int id = mj_name2id(m, mjOBJ_CAMERA, camera.c_str());
    if (id < 0) {
      OSMesaDestroyContext(gl_->context);
      FailConfig("render.camera = \"" + camera + "\": no such camera in the model");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = id;
  }
  mjv_makeScene(m, &scene_, 4000);
  mjr_makeContext(m, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  if (gl_->context) OSMesaDestroyContext(gl_->context);
}

Image OffscreenRenderer::Render(const mjModel* m, mjData* d, const std::string& labels,
                                const std::string& values) {
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  if (!labels.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, labels.c_str(), values.c_str(),
                &context_);
  }
  Image image;
  image.width = width_;
  image.height = height_;
  std::vector<uint8_t> bottom_up(static_cast<size_t>(width_) * height_ * 3);
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &context_);
  image.rgb.resize(bottom_up.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(bottom_up.data() + (height_ - 1 - y) * row, row, image.rgb.data() + y * row);
  }
  return image;
}

std::vector<int> OffscreenRenderer::RenderSegmentation(const mjModel* m, mjData* d) {
  mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &context_);
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  std::vector<int> ids(static_cast<size_t>(width_) * height_);
  for (size_t i = 0; i < ids.size(); ++i) {
    ids[i] = rgb[3 * i] + (rgb[3 * i + 1] << 8) + (rgb[3 * i + 2] << 16);
  }
  return ids;
}

void WritePng(const std::string& path, const Image& image) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) FailConfig("cannot write \"" + path + "\"");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    FailConfig("libpng failed writing \"" + path + "\"");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.rgb.data() + static_cast<size_t>(y) *
                                                                   image.width * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace ahc::app
