#include "render/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmsim::render {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// Coverage summed over the pixel centres of a w x h frame, as the fragment shader would: each
// pixel counts once per triangle that covers its centre, so overlapping quads would show up.
double covered_area(const Mesh& mesh, int w, int h) {
  const auto v = mesh.vertices();
  double total = 0.0;
  for (std::size_t t = 0; t + 2 < v.size(); t += 3) {
    const Vertex &a = v[t], &b = v[t + 1], &c = v[t + 2];
    const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (area == 0.0) continue;
    const int x0 = static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))),
              x1 = static_cast<int>(std::ceil(std::max({a.x, b.x, c.x})));
    const int y0 = static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))),
              y1 = static_cast<int>(std::ceil(std::max({a.y, b.y, c.y})));
    for (int y = std::max(y0, 0); y <= std::min(y1, h - 1); ++y)
      for (int x = std::max(x0, 0); x <= std::min(x1, w - 1); ++x) {
        const double px = x + 0.5, py = y + 0.5;
        // Barycentric weights; a centre on a shared edge counts for one triangle only.
        const double l1 = ((c.x - b.x) * (py - b.y) - (c.y - b.y) * (px - b.x)) / area;
        const double l2 = ((a.x - c.x) * (py - c.y) - (a.y - c.y) * (px - c.x)) / area;
        const double l3 = 1.0 - l1 - l2;
        if (l1 < 0 || l2 < 0 || l3 < 0 || l1 == 0 || l2 == 0) continue;
        float s[4];
        for (int k = 0; k < 4; ++k) s[k] = static_cast<float>(l1 * a.s[k] + l2 * b.s[k] + l3 * c.s[k]);
        const double alpha = (l1 * a.colour.a + l2 * b.colour.a + l3 * c.colour.a) / 255.0;
        total += alpha * coverage(static_cast<ShapeKind>(a.kind), s);
      }
  }
  return total;
}

TEST(Mesh, CoverageIsBoxFilteredDistance) {
  const float inside[4] = {0.0f, 0.0f, 5.0f, 0.0f}, edge[4] = {5.0f, 0.0f, 5.0f, 0.0f},
              out[4] = {5.6f, 0.0f, 5.0f, 0.0f};
  EXPECT_FLOAT_EQ(coverage(ShapeKind::disc, inside), 1.0f);
  EXPECT_FLOAT_EQ(coverage(ShapeKind::disc, edge), 0.5f);
  EXPECT_FLOAT_EQ(coverage(ShapeKind::disc, out), 0.0f);
  // A 0.5 px line centred on a pixel covers half of it; a 2 px one all of it.
  const float thin[4] = {3.0f, 0.0f, 10.0f, 0.25f}, wide[4] = {3.0f, 0.0f, 10.0f, 1.0f};
  EXPECT_FLOAT_EQ(coverage(ShapeKind::line, thin), 0.5f);
  EXPECT_FLOAT_EQ(coverage(ShapeKind::line, wide), 1.0f);
  const float end[4] = {10.0f, 0.0f, 10.0f, 1.0f};
  EXPECT_FLOAT_EQ(coverage(ShapeKind::line, end), 0.5f);
  const float on_ring[4] = {0.0f, 8.0f, 8.0f, 1.0f}, in_hole[4] = {0.0f, 4.0f, 8.0f, 1.0f};
  EXPECT_FLOAT_EQ(coverage(ShapeKind::ring, on_ring), 1.0f);
  EXPECT_FLOAT_EQ(coverage(ShapeKind::ring, in_hole), 0.0f);
}

TEST(Mesh, DiscIsOneQuadCoveringItsArea) {
  Atlas atlas;
  Mesh m(atlas);
  m.fill_circle({50.3f, 40.7f}, 20.0f, {255, 0, 0, 255});
  EXPECT_EQ(m.vertices().size(), 6u);
  EXPECT_NEAR(covered_area(m, 100, 100), kPiD * 400.0, 0.005 * kPiD * 400.0);
}

TEST(Mesh, RingsCoverTheirAnnulusSmallOrLarge) {
  Atlas atlas;
  for (const float r : {10.0f, 300.0f}) {
    Mesh m(atlas);
    m.stroke_circle({400.0f, 400.0f}, r, 2.0f, {255, 255, 255, 255});
    const double expected = 2.0 * kPiD * r * 2.0;
    EXPECT_NEAR(covered_area(m, 800, 800), expected, 0.01 * expected) << "radius " << r;
  }
  Mesh big(atlas);
  big.stroke_circle({400.0f, 400.0f}, 300.0f, 2.0f, {255, 255, 255, 255});
  EXPECT_LT(big.vertices().size(), 6u * 128u);  // a band of quads, not thousands of slivers
}

TEST(Mesh, ArcCoversItsShareOfTheRing) {
  Atlas atlas;
  Mesh m(atlas);
  m.stroke_arc({200.0f, 200.0f}, 100.0f, 0.0f, static_cast<float>(kPiD / 2), 3.0f, {0, 0, 255, 255});
  const double expected = 0.25 * 2.0 * kPiD * 100.0 * 3.0;
  EXPECT_NEAR(covered_area(m, 400, 400), expected, 0.02 * expected);
}

TEST(Mesh, LineCoversLengthTimesWidth) {
  Atlas atlas;
  Mesh m(atlas);
  m.line({10.0f, 10.0f}, {90.0f, 70.0f}, 3.0f, {0, 255, 0, 255});  // 100 px long
  EXPECT_NEAR(covered_area(m, 100, 100), 300.0, 6.0);
  Mesh half(atlas);
  half.line({10.0f, 10.0f}, {90.0f, 70.0f}, 3.0f, Rgba{0, 255, 0, 255}.faded(0.5));
  EXPECT_NEAR(covered_area(half, 100, 100), 150.0, 4.0);
}

TEST(Mesh, PolygonAndPolylineCoverTheirArea) {
  Atlas atlas;
  Mesh m(atlas);
  // Corners off the pixel grid, so that no pixel centre falls on an edge of a rim triangle.
  const Px square[4] = {{10.3f, 10.3f}, {60.3f, 10.3f}, {60.3f, 40.3f}, {10.3f, 40.3f}};
  m.fill_polygon(square, {255, 255, 255, 255});
  EXPECT_NEAR(covered_area(m, 100, 100), 1500.0, 15.0);
  // Reversed winding gives the same.
  Mesh r(atlas);
  const Px reversed[4] = {{10.3f, 40.3f}, {60.3f, 40.3f}, {60.3f, 10.3f}, {10.3f, 10.3f}};
  r.fill_polygon(reversed, {255, 255, 255, 255});
  EXPECT_NEAR(covered_area(r, 100, 100), 1500.0, 15.0);
  // A closed 2 px outline of the same square: perimeter x width.
  Mesh o(atlas);
  o.stroke_polyline(square, true, 2.0f, {255, 255, 255, 255});
  EXPECT_NEAR(covered_area(o, 100, 100), 160.0 * 2.0, 8.0);
}

TEST(Mesh, NothingForDegenerateOrInvisibleShapes) {
  Atlas atlas;
  Mesh m(atlas);
  m.fill_circle({1, 1}, 0.0f, {255, 0, 0, 255});
  m.fill_circle({1, 1}, 5.0f, {255, 0, 0, 0});
  m.line({1, 1}, {1, 1}, 2.0f, {255, 0, 0, 255});
  m.stroke_arc({1, 1}, 5.0f, 1.0f, 1.0f, 2.0f, {255, 0, 0, 255});
  const Px two[2] = {{0, 0}, {1, 1}};
  m.fill_polygon(two, {255, 0, 0, 255});
  m.text({0, 0}, "", 12.0f, {255, 255, 255, 255}, TextAlign::left);
  EXPECT_TRUE(m.vertices().empty());
}

TEST(Mesh, TextIsOneQuadPerInkedGlyphAndAligns) {
  Atlas atlas;
  Mesh m(atlas);
  m.text({100.0f, 50.0f}, "a b", 16.0f, {255, 255, 255, 255}, TextAlign::left);
  EXPECT_EQ(m.vertices().size(), 12u);  // the space has no bitmap
  const float w = m.text_width("a b", 16.0f);
  EXPECT_GT(w, 16.0f);
  Mesh right(atlas);
  right.text({100.0f, 50.0f}, "a b", 16.0f, {255, 255, 255, 255}, TextAlign::right);
  float max_x = 0.0f;
  for (const Vertex& v : right.vertices()) max_x = std::max(max_x, v.x);
  EXPECT_NEAR(max_x, 100.0f, 3.0f);
}

TEST(Mesh, DotsAreSpritesCentredOnTheirPoints) {
  Atlas atlas;
  Mesh m(atlas);
  const Px dots[3] = {{10, 10}, {20.5f, 30.25f}, {50, 5}};
  m.fill_dots(dots, 1.5f, {255, 255, 255, 200});
  ASSERT_EQ(m.vertices().size(), 18u);
  for (int i = 0; i < 3; ++i) {
    float cx = 0.0f, cy = 0.0f;
    for (int k = 0; k < 6; ++k) {
      cx += m.vertices()[i * 6 + k].x / 6.0f;
      cy += m.vertices()[i * 6 + k].y / 6.0f;
    }
    EXPECT_NEAR(cx, dots[i].x, 1e-4);
    EXPECT_NEAR(cy, dots[i].y, 1e-4);
  }
}

}  // namespace
}  // namespace wmsim::render
