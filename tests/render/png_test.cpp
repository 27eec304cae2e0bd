#include "render/png.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "tests/render/test_support.hpp"

namespace wmsim::render {
namespace {

using testing::fresh_dir;

TEST(Png, RoundTripsRgb) {
  const auto d = fresh_dir("png");
  const int w = 37, h = 11;  // odd sizes: rows are not padded
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (int i = 0; i < w * h * 3; ++i) rgb[i] = static_cast<std::uint8_t>(i * 7);
  const std::string p = (d / "a.png").string();
  write_png(p, w, h, rgb);
  EXPECT_FALSE(std::filesystem::exists(p + ".partial"));
  const RgbImage img = read_png(p);
  EXPECT_EQ(img.width, w);
  EXPECT_EQ(img.height, h);
  EXPECT_EQ(img.rgb, rgb);
  EXPECT_EQ(img.at(1, 0)[0], rgb[3]);
}

TEST(Png, ErrorsNameTheFile) {
  const auto d = fresh_dir("png_errors");
  std::vector<std::uint8_t> rgb(4 * 4 * 3);
  const std::string bad = (d / "no_such_dir" / "a.png").string();
  try {
    write_png(bad, 4, 4, rgb);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
  }
  EXPECT_THROW(write_png((d / "b.png").string(), 5, 4, rgb), std::invalid_argument);
  testing::write_text(d / "c.png", "not a png");
  EXPECT_THROW(read_png((d / "c.png").string()), std::runtime_error);
  EXPECT_THROW(read_png((d / "missing.png").string()), std::runtime_error);
}

}  // namespace
}  // namespace wmsim::render
