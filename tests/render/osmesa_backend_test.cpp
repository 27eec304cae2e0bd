#include "render/osmesa_backend.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace wmsim::render {
namespace {

constexpr int kW = 160, kH = 120;

struct Frame {
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(kW * kH * 3);
  Rgba at(int x, int y) const {
    const std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * kW + x) * 3];
    return {p[0], p[1], p[2], 255};
  }
};

void expect_near(Rgba got, Rgba want, int tol, const char* what) {
  EXPECT_LE(std::abs(got.r - want.r), tol) << what << ": r " << int(got.r) << " vs " << int(want.r);
  EXPECT_LE(std::abs(got.g - want.g), tol) << what << ": g " << int(got.g) << " vs " << int(want.g);
  EXPECT_LE(std::abs(got.b - want.b), tol) << what << ": b " << int(got.b) << " vs " << int(want.b);
}

// Software rendering must work wherever the renderer is built: a context failure is a test
// failure (the constructor throws), never a skip.
TEST(OsmesaBackend, CreatesAContext) {
  OsmesaBackend b(kW, kH);
  EXPECT_FALSE(b.renderer().empty());
  EXPECT_EQ(b.width(), kW);
  EXPECT_EQ(b.height(), kH);
}

TEST(OsmesaBackend, DrawsShapesWhereAsked) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({0, 0, 80, 255});
  b.end_static();
  b.begin_frame();
  b.fill_circle({40.0f, 30.0f}, 10.0f, {255, 0, 0, 255});
  b.line({100.0f, 10.0f}, {100.0f, 60.0f}, 4.0f, {0, 255, 0, 255});
  const Px tri[3] = {{10, 100}, {50, 100}, {10, 80}};
  b.fill_polygon(tri, {255, 255, 0, 255});
  b.stroke_circle({120.0f, 90.0f}, 15.0f, 3.0f, {255, 255, 255, 255});
  b.read_rgb(f.rgb);
  expect_near(f.at(40, 30), {255, 0, 0, 255}, 0, "disc centre");
  expect_near(f.at(40, 45), {0, 0, 80, 255}, 0, "outside the disc");
  expect_near(f.at(100, 35), {0, 255, 0, 255}, 0, "line");
  expect_near(f.at(104, 35), {0, 0, 80, 255}, 0, "beside the line");
  expect_near(f.at(15, 97), {255, 255, 0, 255}, 0, "polygon");
  expect_near(f.at(120, 75), {255, 255, 255, 255}, 0, "ring");
  expect_near(f.at(120, 90), {0, 0, 80, 255}, 0, "ring's hole");
  // Rows come top first: y = 30 is near the top.
  EXPECT_EQ(f.at(40, kH - 1 - 30).r, 0);
}

TEST(OsmesaBackend, EdgesAreAntialiased) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({0, 0, 0, 255});
  b.end_static();
  b.begin_frame();
  // A vertical edge through the middle of pixel column 60.
  const Px rect[4] = {{20.0f, 20.0f}, {60.5f, 20.0f}, {60.5f, 80.0f}, {20.0f, 80.0f}};
  b.fill_polygon(rect, {255, 255, 255, 255});
  b.read_rgb(f.rgb);
  EXPECT_EQ(f.at(59, 50).r, 255);
  EXPECT_NEAR(f.at(60, 50).r, 128, 12);
  EXPECT_EQ(f.at(61, 50).r, 0);
}

TEST(OsmesaBackend, BlendsOver) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({0, 0, 255, 255});
  b.end_static();
  b.begin_frame();
  b.fill_circle({80.0f, 60.0f}, 30.0f, Rgba{255, 0, 0, 255}.faded(0.5));
  b.read_rgb(f.rgb);
  expect_near(f.at(80, 60), {128, 0, 127, 255}, 2, "half red over blue");
}

TEST(OsmesaBackend, FramesStartFromTheStaticPicture) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({10, 20, 30, 255});
  b.fill_circle({20.0f, 20.0f}, 8.0f, {255, 255, 255, 255});
  b.end_static();
  for (int k = 0; k < 2; ++k) {
    b.begin_frame();
    if (k == 0) b.fill_circle({100.0f, 60.0f}, 8.0f, {255, 0, 0, 255});
    b.read_rgb(f.rgb);
    expect_near(f.at(20, 20), {255, 255, 255, 255}, 0, "static shape");
    expect_near(f.at(5, 100), {10, 20, 30, 255}, 0, "static background");
    // What the first frame drew is gone from the second.
    expect_near(f.at(100, 60), k == 0 ? Rgba{255, 0, 0, 255} : Rgba{10, 20, 30, 255}, 0, "frame shape");
  }
}

TEST(OsmesaBackend, ClipsToTheRectangle) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({0, 0, 0, 255});
  b.end_static();
  b.begin_frame();
  b.set_clip(0, 0, 80, kH);
  b.fill_circle({80.0f, 60.0f}, 20.0f, {255, 255, 255, 255});
  b.reset_clip();
  b.fill_circle({20.0f, 100.0f}, 5.0f, {255, 255, 255, 255});
  b.read_rgb(f.rgb);
  EXPECT_EQ(f.at(75, 60).r, 255);
  EXPECT_EQ(f.at(85, 60).r, 0);
  EXPECT_EQ(f.at(20, 100).r, 255);
}

TEST(OsmesaBackend, DrawsText) {
  OsmesaBackend b(kW, kH);
  Frame f;
  b.begin_static({0, 0, 0, 255});
  b.end_static();
  b.begin_frame();
  b.text({10.0f, 40.0f}, "Wmsim", 20.0f, {255, 255, 255, 255}, TextAlign::left);
  b.read_rgb(f.rgb);
  int ink = 0, outside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool in_box = x >= 8 && x < 10 + b.text_width("Wmsim", 20.0f) + 2 && y >= 20 && y <= 44;
      (in_box ? ink : outside) += f.at(x, y).r > 128;
    }
  EXPECT_GT(ink, 60);
  EXPECT_EQ(outside, 0);
}

TEST(OsmesaBackend, ReadsBackInEitherByteOrder) {
  OsmesaBackend b(kW, kH);
  b.begin_static({10, 20, 30, 255});
  b.end_static();
  b.begin_frame();
  Frame f;
  b.read_pixels(f.rgb, PixelFormat::bgr);
  expect_near(f.at(7, 7), {30, 20, 10, 255}, 0, "bgr");
  std::vector<std::uint8_t> rgba(kW * kH * 4);
  b.begin_frame();
  b.fill_circle({40, 40}, 10, {200, 100, 50, 255});
  b.read_pixels(rgba, PixelFormat::rgba);
  const std::uint8_t* in = &rgba[(40 * kW + 40) * 4];
  const std::uint8_t* out = &rgba[(7 * kW + 7) * 4];
  EXPECT_EQ(in[0], 200);
  EXPECT_EQ(in[1], 100);
  EXPECT_EQ(in[2], 50);
  EXPECT_EQ(in[3], 255);
  EXPECT_EQ(out[0], 10);
  EXPECT_EQ(out[2], 30);
  EXPECT_EQ(out[3], 255);
  EXPECT_THROW(b.read_pixels(f.rgb, PixelFormat::rgba), std::invalid_argument);
}

TEST(OsmesaBackend, ChecksTheBufferSize) {
  OsmesaBackend b(kW, kH);
  std::vector<std::uint8_t> wrong(10);
  b.begin_frame();
  EXPECT_THROW(b.read_rgb(wrong), std::invalid_argument);
  EXPECT_THROW(OsmesaBackend(0, 10), std::invalid_argument);
}

TEST(OsmesaBackend, TwoBackendsKeepTheirOwnPictures) {
  OsmesaBackend a(kW, kH), b(kW, kH);
  Frame fa, fb;
  a.begin_static({255, 0, 0, 255});
  a.end_static();
  b.begin_static({0, 255, 0, 255});
  b.end_static();
  a.begin_frame();
  b.begin_frame();
  a.read_rgb(fa.rgb);
  b.read_rgb(fb.rgb);
  expect_near(fa.at(3, 3), {255, 0, 0, 255}, 0, "first");
  expect_near(fb.at(3, 3), {0, 255, 0, 255}, 0, "second");
}

}  // namespace
}  // namespace wmsim::render
