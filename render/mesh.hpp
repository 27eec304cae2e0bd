#pragma once
// Shapes as triangles for a GL backend whose fragment shader computes each pixel's coverage
// analytically: a disc, ring or line is one quad (or a few along a large ring) carrying, per
// vertex, the pixel's offset in the shape's own coordinates, so that edges are antialiased exactly
// without multisampling and without the many thin rim triangles that make a software rasterizer
// slow. Text, dot sprites and polygons sample the coverage Atlas instead (polygons its opaque block,
// with a one-pixel feathered rim of their own). The whole frame is then one vertex buffer.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "render/atlas.hpp"
#include "render/backend.hpp"

namespace wmsim::render {

// How the fragment shader turns Vertex::s into coverage.
enum class ShapeKind : std::uint8_t {
  atlas = 0,  ///< s = (u, v, -, -): coverage from the atlas texel
  disc = 1,   ///< s = (dx, dy, radius, -): offset from the centre, px
  line = 2,   ///< s = (along, across, length, half_width), px
  ring = 3,   ///< s = (dx, dy, radius, half_width), px
};

struct Vertex {
  float x, y;  ///< px
  float s[4];  ///< shape coordinates, see ShapeKind
  Rgba colour;
  std::uint8_t kind;  ///< a ShapeKind
  std::uint8_t pad[3];
};

// Coverage of a pixel centre in [0, 1], as the fragment shader computes it (for tests and for
// the reference of the GL code).
float coverage(ShapeKind kind, const float s[4]);

class Mesh {
 public:
  explicit Mesh(Atlas& atlas);

  void clear() { vertices_.clear(); }
  std::span<const Vertex> vertices() const { return vertices_; }

  void fill_circle(Px centre, float radius_px, Rgba colour);
  void stroke_circle(Px centre, float radius_px, float width_px, Rgba colour);
  // An arc from angle a0 to a1 (rad, counter-clockwise on screen from +x); its ends are cut
  // radially.
  void stroke_arc(Px centre, float radius_px, float a0, float a1, float width_px, Rgba colour);
  void line(Px a, Px b, float width_px, Rgba colour);
  void fill_polygon(std::span<const Px> points, Rgba colour);
  void stroke_polyline(std::span<const Px> points, bool closed, float width_px, Rgba colour);
  void fill_dots(std::span<const Px> centres, float radius_px, Rgba colour);
  void text(Px baseline, std::string_view utf8, float size_px, Rgba colour, TextAlign align);
  float text_width(std::string_view utf8, float size_px);

 private:
  void atlas_tri(Px a, Rgba ca, Px b, Rgba cb, Px c, Rgba cc);
  void atlas_quad(Px a, Rgba ca, Px b, Rgba cb, Px c, Rgba cc, Px d, Rgba cd);
  void sprite(float x0, float y0, float x1, float y1, const AtlasRect& r, Rgba colour);
  // A quad of shape vertices: corners p[i] with shape coordinates s[i].
  void shape_quad(const Px p[4], const float s[4][4], ShapeKind kind, Rgba colour);
  void ring_band(Px centre, float radius_px, float half_width, float a0, float a1, Rgba colour);

  Atlas& atlas_;  ///< glyph sets are rasterized on first use
  float opaque_u_, opaque_v_;
  std::vector<Vertex> vertices_;
  std::vector<Px> offsets_;  ///< scratch: per-point miter vectors
};

}  // namespace wmsim::render
