#pragma once
// The off-screen OpenGL backend: Mesa's OSMesa software rasterizer (llvmpipe), GL 2.1 with a
// framebuffer object. Shapes become a Mesh (render/mesh.hpp) whose quads a small GLSL 1.20
// fragment shader covers analytically (discs, rings, lines) or from the Atlas (text, dots,
// polygons), with "over" blending, one vertex buffer and a draw call per clip rectangle. The static picture is drawn
// once and kept as an image; each frame starts by copying it into the render target, which costs a memcpy where
// redrawing the field would cost a full software fill of the frame. This is the only file pair that sees GL headers.

#include <memory>
#include <string>
#include <vector>

#include "render/atlas.hpp"
#include "render/backend.hpp"
#include "render/mesh.hpp"

namespace wmsim::render {

class OsmesaBackend final : public RenderBackend {
 public:
  // Creates the GL context; throws std::runtime_error when OSMesa cannot, or when the font cannot
  // be loaded.
  OsmesaBackend(int width, int height, const std::string& font_path = kDefaultFontPath);
  ~OsmesaBackend() override;
  OsmesaBackend(const OsmesaBackend&) = delete;
  OsmesaBackend& operator=(const OsmesaBackend&) = delete;

  int width() const override { return width_; }
  int height() const override { return height_; }
  void begin_static(Rgba background) override;
  void end_static() override;
  void begin_frame() override;
  void set_clip(int x0, int y0, int x1, int y1) override;
  void reset_clip() override;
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

  // The GL renderer string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;
  // Triangles drawn for the last frame read back (the static picture's not included).
  std::size_t last_triangles() const { return last_triangles_; }

 private:
  struct Batch {
    std::size_t first = 0;  ///< first vertex
    bool clipped = false;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  void make_current();
  void draw(const Mesh& mesh, const std::vector<Batch>& batches);
  struct Gl;

  int width_;
  int height_;
  std::unique_ptr<Gl> gl_;
  Atlas atlas_;
  Mesh mesh_;
  std::vector<Batch> batches_;
  bool in_static_ = false;
  Rgba background_;
  std::vector<std::uint8_t> static_rgba_;  ///< the static picture, top row first
  std::size_t last_triangles_ = 0;
};

}  // namespace wmsim::render
