#pragma once
// The drawing surface the replay paints on: pixel coordinates (origin at the top-left corner, x to
// the right, y down), straight (non-premultiplied) RGBA colours blended "over" what is below, and
// a read-back of the finished frame as packed RGB or RGBA rows, top row first.
//
// What is drawn between begin_static() and end_static() is the static picture (field, walls,
// panel, legend): the backend keeps it, and every frame starts as a copy of it, so the picture
// code draws it once per video and each frame pays only for what moves.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "replay/palette.hpp"

namespace wmsim::render {

// Colours (Rgba) are the replay's (replay/palette.hpp), shared with the MCAP export.
using replay::Rgba;

// A point in pixels.
struct Px {
  float x = 0.0f;
  float y = 0.0f;
};

enum class TextAlign { left, center, right };

// Layout of read-back pixels, top row first: kRgb and kBgr pack 3 bytes a pixel (images; ffmpeg
// converts bgr24 to yuv420p about twice as fast as rgb24); kRgba is 4 bytes a pixel with alpha
// 255, the GL target's own layout, which it reads back without converting (video frames, which
// the encoder turns into yuv420p itself: render/yuv.hpp).
enum class PixelFormat { rgb, bgr, rgba };

// Bytes of one frame in that layout.
constexpr std::size_t frame_bytes(PixelFormat f, int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * (f == PixelFormat::rgba ? 4 : 3);
}

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;

  virtual int width() const = 0;
  virtual int height() const = 0;

  // Starts the static picture afresh on an opaque background; until the first begin_static() the
  // static picture is black.
  virtual void begin_static(Rgba background) = 0;
  virtual void end_static() = 0;
  // Starts a frame as a copy of the static picture.
  virtual void begin_frame() = 0;

  // Clips what follows to the pixels with x0 <= x < x1 and y0 <= y < y1 (whole pixels), until
  // the next clip, reset_clip(), begin_frame() or begin_static().
  virtual void set_clip(int x0, int y0, int x1, int y1) = 0;
  virtual void reset_clip() = 0;

  virtual void fill_circle(Px centre, float radius_px, Rgba colour) = 0;
  virtual void stroke_circle(Px centre, float radius_px, float width_px, Rgba colour) = 0;
  // An arc from angle a0 to a1 (rad, counter-clockwise as seen on screen, from the +x axis).
  virtual void stroke_arc(Px centre, float radius_px, float a0, float a1, float width_px, Rgba colour) = 0;
  virtual void line(Px a, Px b, float width_px, Rgba colour) = 0;
  // A convex polygon, either winding.
  virtual void fill_polygon(std::span<const Px> points, Rgba colour) = 0;
  // A polyline with mitred joins; `closed` joins the last point back to the first.
  virtual void stroke_polyline(std::span<const Px> points, bool closed, float width_px, Rgba colour) = 0;
  // Many small filled discs of one radius and colour (particle clouds).
  virtual void fill_dots(std::span<const Px> centres, float radius_px, Rgba colour) = 0;
  // UTF-8 text; `baseline` is the left, centre or right end of its baseline as `align` says.
  virtual void text(Px baseline, std::string_view utf8, float size_px, Rgba colour, TextAlign align) = 0;
  // Advance width of the text in pixels.
  virtual float text_width(std::string_view utf8, float size_px) = 0;

  // Finishes the frame and copies it into `pixels`, frame_bytes(format, width, height) bytes;
  // throws std::invalid_argument for another size.
  virtual void read_pixels(std::span<std::uint8_t> pixels, PixelFormat format) = 0;
  void read_rgb(std::span<std::uint8_t> rgb) { read_pixels(rgb, PixelFormat::rgb); }
};

}  // namespace wmsim::render
