#pragma once
// A backend that draws nothing: it counts what it is asked to draw and reads back frames filled
// with the static picture's background colour. It needs no GL and no font, so the picture code can always be built
// and exercised.

#include <cstddef>
#include <string>
#include <vector>

#include "render/backend.hpp"

namespace wmsim::render {

class NullBackend final : public RenderBackend {
 public:
  // Shapes requested since the last begin_frame(), static layer included.
  struct Counts {
    std::size_t circles = 0;  ///< filled and outlined
    std::size_t lines = 0;
    std::size_t polygons = 0;  ///< filled polygons and polylines
    std::size_t dots = 0;
    std::size_t texts = 0;
    std::size_t total() const { return circles + lines + polygons + dots + texts; }
  };

  NullBackend(int width, int height);

  int width() const override { return width_; }
  int height() const override { return height_; }
  void begin_static(Rgba background) override;
  void end_static() override;
  void begin_frame() override;
  void set_clip(int x0, int y0, int x1, int y1) override;
  void reset_clip() override { clipped_ = false; }
  void fill_circle(Px centre, float radius_px, Rgba colour) override;
  void stroke_circle(Px centre, float radius_px, float width_px, Rgba colour) override;
  void stroke_arc(Px centre, float radius_px, float a0, float a1, float width_px, Rgba colour) override;
  void line(Px a, Px b, float width_px, Rgba colour) override;
  void fill_polygon(std::span<const Px> points, Rgba colour) override;
  void stroke_polyline(std::span<const Px> points, bool closed, float width_px, Rgba colour) override;
  void fill_dots(std::span<const Px> centres, float radius_px, Rgba colour) override;
  void text(Px baseline, std::string_view utf8, float size_px, Rgba colour, TextAlign align) override;
  float text_width(std::string_view utf8, float size_px) override;
  void read_pixels(std::span<std::uint8_t> pixels, PixelFormat format) override;

  const Counts& counts() const { return frame_; }
  // The text drawn since the last begin_frame() (not the static layer's), in drawing order.
  const std::vector<std::string>& frame_texts() const { return frame_texts_; }
  // The static layer's text (since the last begin_static()), in drawing order, and its boxes.
  const std::vector<std::string>& static_texts() const { return static_texts_; }
  // Where each of those was drawn: the box from its baseline up by its size, text_width wide,
  // placed by its alignment.
  struct TextBox {
    float x0, y0, x1, y1;
  };
  const std::vector<TextBox>& frame_text_boxes() const { return frame_text_boxes_; }
  const std::vector<TextBox>& static_text_boxes() const { return static_text_boxes_; }
  bool clipped() const { return clipped_; }
  std::size_t frames() const { return frames_; }

 private:
  Counts& current() { return in_static_ ? static_ : frame_; }
  int width_;
  int height_;
  bool in_static_ = false;
  bool clipped_ = false;
  Counts static_;
  Counts frame_;
  std::vector<std::string> frame_texts_;
  std::vector<std::string> static_texts_;
  std::vector<TextBox> frame_text_boxes_;
  std::vector<TextBox> static_text_boxes_;
  Rgba background_;
  std::size_t frames_ = 0;
};

}  // namespace wmsim::render
