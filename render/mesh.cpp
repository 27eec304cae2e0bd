#include "render/mesh.hpp"

#include <algorithm>
#include <cmath>

namespace wmsim::render {
namespace {

constexpr float kFeather = 0.5f;         // px of a polygon's rim on each side of its edge
constexpr float kMargin = 0.51f;         // px a shape's quad reaches beyond the shape: coverage reaches 0.5
constexpr float kBandSegmentPx = 24.0f;  // px of arc per quad of a large ring
constexpr float kTwoPi = 6.28318530717958647692f;

inline Px add(Px a, Px b) { return {a.x + b.x, a.y + b.y}; }
inline Px sub(Px a, Px b) { return {a.x - b.x, a.y - b.y}; }
inline Px mul(Px a, float s) { return {a.x * s, a.y * s}; }
inline float length(Px a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline Rgba clear_of(Rgba c) { return {c.r, c.g, c.b, 0}; }

// Box-filtered coverage of a pixel whose centre is at distance d (>= 0) from the middle of a band
// of half-width h: the overlap of [d - 0.5, d + 0.5] with [-h, h].
inline float band(float d, float h) { return std::max(0.0f, std::min(d + 0.5f, h) - std::max(d - 0.5f, -h)); }
// The overlap of [x - 0.5, x + 0.5] with [0, len].
inline float span(float x, float len) { return std::max(0.0f, std::min(x + 0.5f, len) - std::max(x - 0.5f, 0.0f)); }

}  // namespace

float coverage(ShapeKind kind, const float s[4]) {
  switch (kind) {
    case ShapeKind::disc:
      return std::min(1.0f, band(std::hypot(s[0], s[1]), s[2]));
    case ShapeKind::ring:
      return std::min(1.0f, band(std::fabs(std::hypot(s[0], s[1]) - s[2]), s[3]));
    case ShapeKind::line:
      return std::min(1.0f, band(std::fabs(s[1]), s[3])) * std::min(1.0f, span(s[0], s[2]));
    case ShapeKind::atlas:
      break;
  }
  return 1.0f;  // atlas coverage needs the texture: the opaque block's
}

Mesh::Mesh(Atlas& atlas) : atlas_(atlas) {
  const AtlasRect b = atlas.opaque_block();
  opaque_u_ = (static_cast<float>(b.x) + 0.5f * static_cast<float>(b.w)) / Atlas::kWidth;
  opaque_v_ = (static_cast<float>(b.y) + 0.5f * static_cast<float>(b.h)) / Atlas::kHeight;
  vertices_.reserve(1 << 15);
  offsets_.reserve(256);
}

void Mesh::atlas_tri(Px a, Rgba ca, Px b, Rgba cb, Px c, Rgba cc) {
  const auto k = static_cast<std::uint8_t>(ShapeKind::atlas);
  vertices_.push_back({a.x, a.y, {opaque_u_, opaque_v_, 0, 0}, ca, k, {}});
  vertices_.push_back({b.x, b.y, {opaque_u_, opaque_v_, 0, 0}, cb, k, {}});
  vertices_.push_back({c.x, c.y, {opaque_u_, opaque_v_, 0, 0}, cc, k, {}});
}

void Mesh::atlas_quad(Px a, Rgba ca, Px b, Rgba cb, Px c, Rgba cc, Px d, Rgba cd) {
  atlas_tri(a, ca, b, cb, c, cc);
  atlas_tri(a, ca, c, cc, d, cd);
}

void Mesh::shape_quad(const Px p[4], const float s[4][4], ShapeKind kind, Rgba colour) {
  const auto k = static_cast<std::uint8_t>(kind);
  for (const int i : {0, 1, 2, 0, 2, 3})
    vertices_.push_back({p[i].x, p[i].y, {s[i][0], s[i][1], s[i][2], s[i][3]}, colour, k, {}});
}

void Mesh::fill_circle(Px c, float radius_px, Rgba colour) {
  if (!(radius_px > 0.0f) || colour.a == 0) return;
  const float h = radius_px + kMargin;
  const Px p[4] = {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}};
  const float s[4][4] = {{-h, -h, radius_px, 0}, {h, -h, radius_px, 0}, {h, h, radius_px, 0}, {-h, h, radius_px, 0}};
  shape_quad(p, s, ShapeKind::disc, colour);
}

void Mesh::ring_band(Px c, float r, float hw, float a0, float a1, Rgba colour) {
  // Quads between an inner polygon inside the ring and an outer one whose chords stay outside it.
  const float sweep = a1 - a0;
  const float max_step = std::min(kBandSegmentPx / std::max(r, 1.0f), kTwoPi / 8.0f);
  const int n = std::max(1, static_cast<int>(std::ceil(sweep / max_step)));
  const float step = sweep / static_cast<float>(n);
  const float r_in = std::max(r - hw - kMargin, 0.0f), r_out = (r + hw + kMargin) / std::cos(0.5f * step);
  float c0 = std::cos(a0), s0 = -std::sin(a0);
  for (int i = 1; i <= n; ++i) {
    const float a = a0 + step * static_cast<float>(i);
    const float c1 = std::cos(a), s1 = -std::sin(a);
    const Px off[4] = {
        {c0 * r_in, s0 * r_in}, {c0 * r_out, s0 * r_out}, {c1 * r_out, s1 * r_out}, {c1 * r_in, s1 * r_in}};
    Px p[4];
    float s[4][4];
    for (int k = 0; k < 4; ++k) {
      p[k] = add(c, off[k]);
      s[k][0] = off[k].x;
      s[k][1] = off[k].y;
      s[k][2] = r;
      s[k][3] = hw;
    }
    shape_quad(p, s, ShapeKind::ring, colour);
    c0 = c1;
    s0 = s1;
  }
}

void Mesh::stroke_circle(Px c, float radius_px, float width_px, Rgba colour) {
  if (!(radius_px > 0.0f) || !(width_px > 0.0f) || colour.a == 0) return;
  const float hw = 0.5f * width_px;
  const float h = radius_px + hw + kMargin;
  if (h <= kBandSegmentPx) {
    // Small rings: one quad; the hole costs fewer pixels than extra triangles would.
    const Px p[4] = {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}};
    const float s[4][4] = {
        {-h, -h, radius_px, hw}, {h, -h, radius_px, hw}, {h, h, radius_px, hw}, {-h, h, radius_px, hw}};
    shape_quad(p, s, ShapeKind::ring, colour);
    return;
  }
  ring_band(c, radius_px, hw, 0.0f, kTwoPi, colour);
}

void Mesh::stroke_arc(Px c, float radius_px, float a0, float a1, float width_px, Rgba colour) {
  if (!(radius_px > 0.0f) || !(width_px > 0.0f) || colour.a == 0 || !(a1 > a0)) return;
  ring_band(c, radius_px, 0.5f * width_px, a0, std::min(a1, a0 + kTwoPi), colour);
}

void Mesh::line(Px a, Px b, float width_px, Rgba colour) {
  if (!(width_px > 0.0f) || colour.a == 0) return;
  Px d = sub(b, a);
  const float len = length(d);
  if (!(len > 1e-4f)) return;
  d = mul(d, 1.0f / len);
  const Px n{-d.y, d.x};
  const float hw = 0.5f * width_px, e = hw + kMargin;
  const float along[4] = {-kMargin, len + kMargin, len + kMargin, -kMargin};
  const float across[4] = {-e, -e, e, e};
  Px p[4];
  float s[4][4];
  for (int k = 0; k < 4; ++k) {
    p[k] = add(a, add(mul(d, along[k]), mul(n, across[k])));
    s[k][0] = along[k];
    s[k][1] = across[k];
    s[k][2] = len;
    s[k][3] = hw;
  }
  shape_quad(p, s, ShapeKind::line, colour);
}

void Mesh::stroke_polyline(std::span<const Px> points, bool closed, float width_px, Rgba colour) {
  const std::size_t n = points.size();
  if (n < 2 || !(width_px > 0.0f) || colour.a == 0) return;
  // Miter vector at each point: the mean of the adjacent segments' normals, lengthened so the
  // offset edges stay parallel to the segments (capped for sharp corners). The strip is one
  // piece, so translucent strokes do not darken where segments meet.
  offsets_.resize(n);
  auto normal = [&](std::size_t i, std::size_t j) {
    Px d = sub(points[j], points[i]);
    const float l = length(d);
    return l > 1e-6f ? Px{-d.y / l, d.x / l} : Px{0.0f, 0.0f};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
    const Px n0 = has_prev ? normal((i + n - 1) % n, i) : Px{0, 0};
    const Px n1 = has_next ? normal(i, (i + 1) % n) : Px{0, 0};
    Px m = add(n0, n1);
    const float ml = length(m);
    if (ml < 1e-6f) {
      offsets_[i] = has_next ? n1 : n0;
      continue;
    }
    m = mul(m, 1.0f / ml);
    const Px ref = (n1.x != 0.0f || n1.y != 0.0f) ? n1 : n0;
    const float c = std::max(m.x * ref.x + m.y * ref.y, 0.3f);
    offsets_[i] = mul(m, 1.0f / c);
  }
  const float hw = 0.5f * width_px;
  float core_hw = hw - kFeather, fade = 1.0f;
  if (core_hw < 0.0f) {
    fade = width_px / (2.0f * kFeather);
    core_hw = 0.0f;
  }
  const Rgba core = colour.faded(fade), rim = clear_of(colour);
  const float across[4] = {-(core_hw + 2.0f * kFeather), -core_hw, core_hw, core_hw + 2.0f * kFeather};
  const Rgba shade[4] = {rim, core, core, rim};
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t i = s, k = (s + 1) % n;
    for (int j = 0; j < 3; ++j) {
      if (j == 1 && core_hw == 0.0f) continue;
      atlas_quad(add(points[i], mul(offsets_[i], across[j])), shade[j], add(points[k], mul(offsets_[k], across[j])),
                 shade[j], add(points[k], mul(offsets_[k], across[j + 1])), shade[j + 1],
                 add(points[i], mul(offsets_[i], across[j + 1])), shade[j + 1]);
    }
  }
}

void Mesh::fill_polygon(std::span<const Px> points, Rgba colour) {
  const std::size_t n = points.size();
  if (n < 3 || colour.a == 0) return;
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Px a = points[i], b = points[(i + 1) % n];
    area2 += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  if (area2 == 0.0) return;
  const float sign = area2 > 0.0 ? 1.0f : -1.0f;
  // Outward miter vectors; the interior is inset by the rim's half-width, the rim outset by it.
  offsets_.resize(n);
  auto outward = [&](std::size_t i, std::size_t j) {
    Px d = sub(points[j], points[i]);
    const float l = length(d);
    return l > 1e-6f ? Px{sign * d.y / l, -sign * d.x / l} : Px{0.0f, 0.0f};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Px n0 = outward((i + n - 1) % n, i), n1 = outward(i, (i + 1) % n);
    Px m = add(n0, n1);
    const float ml = length(m);
    if (ml < 1e-6f) {
      offsets_[i] = n1;
      continue;
    }
    m = mul(m, 1.0f / ml);
    const float c = std::max(m.x * n1.x + m.y * n1.y, 0.3f);
    offsets_[i] = mul(m, kFeather / c);
  }
  const Rgba rim = clear_of(colour);
  const Px p0 = sub(points[0], offsets_[0]);
  for (std::size_t i = 1; i + 1 < n; ++i)
    atlas_tri(p0, colour, sub(points[i], offsets_[i]), colour, sub(points[i + 1], offsets_[i + 1]), colour);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (i + 1) % n;
    atlas_quad(sub(points[i], offsets_[i]), colour, add(points[i], offsets_[i]), rim, add(points[k], offsets_[k]), rim,
               sub(points[k], offsets_[k]), colour);
  }
}

void Mesh::sprite(float x0, float y0, float x1, float y1, const AtlasRect& r, Rgba colour) {
  const float u0 = static_cast<float>(r.x) / Atlas::kWidth, v0 = static_cast<float>(r.y) / Atlas::kHeight;
  const float u1 = static_cast<float>(r.x + r.w) / Atlas::kWidth, v1 = static_cast<float>(r.y + r.h) / Atlas::kHeight;
  const auto k = static_cast<std::uint8_t>(ShapeKind::atlas);
  vertices_.push_back({x0, y0, {u0, v0, 0, 0}, colour, k, {}});
  vertices_.push_back({x1, y0, {u1, v0, 0, 0}, colour, k, {}});
  vertices_.push_back({x1, y1, {u1, v1, 0, 0}, colour, k, {}});
  vertices_.push_back({x0, y0, {u0, v0, 0, 0}, colour, k, {}});
  vertices_.push_back({x1, y1, {u1, v1, 0, 0}, colour, k, {}});
  vertices_.push_back({x0, y1, {u0, v1, 0, 0}, colour, k, {}});
}

void Mesh::fill_dots(std::span<const Px> centres, float radius_px, Rgba colour) {
  if (colour.a == 0) return;
  // Sprites: rasterized discs at 1:1, so a dot costs two triangles and few pixels.
  float r = 0.0f;
  const AtlasRect rect = atlas_.disc(radius_px, &r);
  const float h = 0.5f * static_cast<float>(rect.w);
  for (const Px c : centres) sprite(c.x - h, c.y - h, c.x + h, c.y + h, rect, colour);
}

float Mesh::text_width(std::string_view utf8, float size_px) {
  const int face = atlas_.face_for_size(size_px);
  float w = 0.0f;
  for (std::size_t i = 0; i < utf8.size();)
    w += atlas_.glyph(face, Atlas::next_code_point(utf8.data(), utf8.size(), i)).advance;
  return w;
}

void Mesh::text(Px baseline, std::string_view utf8, float size_px, Rgba colour, TextAlign align) {
  if (colour.a == 0 || utf8.empty()) return;
  const int face = atlas_.face_for_size(size_px);
  float pen = baseline.x;
  if (align != TextAlign::left) {
    const float w = text_width(utf8, size_px);
    pen -= align == TextAlign::center ? 0.5f * w : w;
  }
  // Glyph bitmaps land on whole pixels, one texel per pixel, so they stay as crisp as FreeType
  // drew them.
  pen = std::round(pen);
  const float y = std::round(baseline.y);
  for (std::size_t i = 0; i < utf8.size();) {
    const Glyph& g = atlas_.glyph(face, Atlas::next_code_point(utf8.data(), utf8.size(), i));
    if (g.rect.w > 0) {
      const float x0 = std::round(pen) + static_cast<float>(g.left), y0 = y - static_cast<float>(g.top);
      sprite(x0, y0, x0 + static_cast<float>(g.rect.w), y0 + static_cast<float>(g.rect.h), g.rect, colour);
    }
    pen += g.advance;
  }
}

}  // namespace wmsim::render
