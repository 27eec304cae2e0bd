#include "render/null_backend.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace wmsim::render {
namespace {

TEST(NullBackend, CountsShapesWithTheStaticPictureInEveryFrame) {
  NullBackend b(64, 48);
  EXPECT_EQ(b.width(), 64);
  EXPECT_EQ(b.height(), 48);
  b.begin_static({10, 20, 30, 255});
  b.fill_circle({1, 1}, 2, {});
  b.line({0, 0}, {5, 5}, 1, {});
  b.end_static();

  b.begin_frame();
  EXPECT_EQ(b.counts().circles, 1u);
  EXPECT_EQ(b.counts().lines, 1u);
  b.stroke_circle({1, 1}, 2, 1, {});
  b.stroke_arc({1, 1}, 2, 0, 1, 1, {});
  const Px pts[3] = {{0, 0}, {4, 0}, {0, 4}};
  b.fill_polygon(pts, {});
  b.stroke_polyline(pts, true, 1, {});
  b.fill_dots(pts, 1, {});
  b.text({0, 10}, "hello", 12, {}, TextAlign::left);
  EXPECT_EQ(b.counts().circles, 3u);
  EXPECT_EQ(b.counts().polygons, 2u);
  EXPECT_EQ(b.counts().dots, 3u);
  EXPECT_EQ(b.counts().texts, 1u);
  EXPECT_EQ(b.counts().total(), 10u);

  // The next frame starts again from the static picture only.
  b.begin_frame();
  EXPECT_EQ(b.counts().total(), 2u);
}

TEST(NullBackend, ReadsBackTheBackground) {
  NullBackend b(8, 4);
  std::vector<std::uint8_t> rgb(8 * 4 * 3, 7);
  b.begin_frame();
  b.read_rgb(rgb);
  EXPECT_EQ(rgb[0], 0);  // black before any static picture
  b.begin_static({10, 20, 30, 255});
  b.end_static();
  b.begin_frame();
  b.read_rgb(rgb);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    ASSERT_EQ(rgb[i], 10);
    ASSERT_EQ(rgb[i + 1], 20);
    ASSERT_EQ(rgb[i + 2], 30);
  }
  EXPECT_EQ(b.frames(), 2u);
  std::vector<std::uint8_t> wrong(5);
  EXPECT_THROW(b.read_rgb(wrong), std::invalid_argument);
}

TEST(NullBackend, ClipsAndMeasures) {
  NullBackend b(8, 4);
  EXPECT_FALSE(b.clipped());
  b.set_clip(0, 0, 4, 4);
  EXPECT_TRUE(b.clipped());
  b.reset_clip();
  EXPECT_FALSE(b.clipped());
  EXPECT_THROW(b.set_clip(4, 0, 0, 4), std::invalid_argument);
  EXPECT_GT(b.text_width("abc", 10), b.text_width("ab", 10));
  EXPECT_THROW(NullBackend(0, 4), std::invalid_argument);
}

}  // namespace
}  // namespace wmsim::render
