#include "render/null_backend.hpp"

#include <stdexcept>
#include <string>

namespace wmsim::render {

NullBackend::NullBackend(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("NullBackend: frame size must be positive");
}

void NullBackend::begin_static(Rgba background) {
  background_ = background;
  static_ = {};
  static_texts_.clear();
  static_text_boxes_.clear();
  in_static_ = true;
  clipped_ = false;
}

void NullBackend::end_static() { in_static_ = false; }

void NullBackend::begin_frame() {
  frame_ = static_;
  frame_texts_.clear();
  frame_text_boxes_.clear();
  in_static_ = false;
  clipped_ = false;
}

void NullBackend::set_clip(int x0, int y0, int x1, int y1) {
  if (x1 < x0 || y1 < y0) throw std::invalid_argument("set_clip: the rectangle is inverted");
  clipped_ = true;
}

void NullBackend::fill_circle(Px, float, Rgba) { ++current().circles; }
void NullBackend::stroke_circle(Px, float, float, Rgba) { ++current().circles; }
void NullBackend::stroke_arc(Px, float, float, float, float, Rgba) { ++current().circles; }
void NullBackend::line(Px, Px, float, Rgba) { ++current().lines; }
void NullBackend::fill_polygon(std::span<const Px>, Rgba) { ++current().polygons; }
void NullBackend::stroke_polyline(std::span<const Px>, bool, float, Rgba) { ++current().polygons; }
void NullBackend::fill_dots(std::span<const Px> centres, float, Rgba) { current().dots += centres.size(); }
void NullBackend::text(Px baseline, std::string_view utf8, float size_px, Rgba, TextAlign align) {
  ++current().texts;
  const float w = text_width(utf8, size_px);
  const float x0 = align == TextAlign::left    ? baseline.x
                   : align == TextAlign::right ? baseline.x - w
                                               : baseline.x - w / 2;
  const TextBox box{x0, baseline.y - size_px, x0 + w, baseline.y};
  (in_static_ ? static_texts_ : frame_texts_).emplace_back(utf8);
  (in_static_ ? static_text_boxes_ : frame_text_boxes_).push_back(box);
}

float NullBackend::text_width(std::string_view utf8, float size_px) {
  // A typical advance of a proportional sans face, without a font to measure.
  return 0.55f * size_px * static_cast<float>(utf8.size());
}

void NullBackend::read_pixels(std::span<std::uint8_t> pixels, PixelFormat format) {
  const std::size_t n = frame_bytes(format, width_, height_);
  if (pixels.size() != n)
    throw std::invalid_argument("read_pixels: buffer holds " + std::to_string(pixels.size()) +
                                " bytes, the frame needs " + std::to_string(n));
  const bool bgr = format == PixelFormat::bgr;
  const std::size_t step = format == PixelFormat::rgba ? 4 : 3;
  for (std::size_t i = 0; i < n; i += step) {
    pixels[i] = bgr ? background_.b : background_.r;
    pixels[i + 1] = background_.g;
    pixels[i + 2] = bgr ? background_.r : background_.b;
    if (step == 4) pixels[i + 3] = 255;
  }
  ++frames_;
}

}  // namespace wmsim::render
