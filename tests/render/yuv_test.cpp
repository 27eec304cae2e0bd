#include "render/yuv.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "base/rng.hpp"

namespace wmsim::render {
namespace {

int rounded(double v) { return static_cast<int>(std::floor(v + 0.5)); }

// A w x h RGBA frame with every pixel `colour(x, y)`.
template <class F>
std::vector<std::uint8_t> frame(int w, int h, F colour) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto c = colour(x, y);
      std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
      p[3] = 255;
    }
  return rgba;
}

TEST(Yuv, ReferenceValuesOfBt709LimitedRange) {
  const Ycbcr black = to_ycbcr(0, 0, 0), white = to_ycbcr(255, 255, 255);
  EXPECT_DOUBLE_EQ(black.y, 16.0);
  EXPECT_NEAR(white.y, 235.0, 1e-9);
  EXPECT_NEAR(white.cb, 128.0, 1e-9);
  EXPECT_NEAR(white.cr, 128.0, 1e-9);
  // Pure blue and red reach the ends of the chroma range.
  EXPECT_NEAR(to_ycbcr(0, 0, 255).cb, 240.0, 1e-9);
  EXPECT_NEAR(to_ycbcr(255, 0, 0).cr, 240.0, 1e-9);
  EXPECT_NEAR(to_ycbcr(255, 255, 0).cb, 16.0, 1e-9);
  EXPECT_NEAR(to_ycbcr(0, 255, 255).cr, 16.0, 1e-9);
}

TEST(Yuv, GreysAreExact) {
  for (int v = 0; v < 256; ++v) {
    const int w = 4, h = 2;
    const auto rgba = frame(w, h, [&](int, int) {
      return std::array<std::uint8_t, 3>{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)};
    });
    std::vector<std::uint8_t> out(w * h * 3 / 2);
    rgba_to_i420(rgba, w, h, out);
    for (int i = 0; i < w * h; ++i) ASSERT_EQ(out[i], rounded(to_ycbcr(v, v, v).y)) << "grey " << v;
    for (int i = w * h; i < w * h * 3 / 2; ++i) ASSERT_EQ(out[i], 128) << "grey " << v;
  }
}

// Random colours: every plane within 1 of the reference rounded, at most a few percent off by one.
TEST(Yuv, WithinOneOfTheReference) {
  const int w = 64, h = 48;
  Rng rng(7, "yuv");
  auto byte = [&] { return static_cast<std::uint8_t>(rng.next_u64() >> 56); };
  std::vector<std::array<std::uint8_t, 3>> colours(static_cast<std::size_t>(w) * h);
  for (auto& c : colours) c = {byte(), byte(), byte()};
  const auto rgba = frame(w, h, [&](int x, int y) { return colours[static_cast<std::size_t>(y) * w + x]; });
  std::vector<std::uint8_t> out(w * h * 3 / 2);
  rgba_to_i420(rgba, w, h, out);
  int off_by_one = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto& c = colours[static_cast<std::size_t>(y) * w + x];
      const int d = std::abs(out[y * w + x] - rounded(to_ycbcr(c[0], c[1], c[2]).y));
      ASSERT_LE(d, 1) << x << "," << y;
      off_by_one += d;
    }
  const std::uint8_t* cb = out.data() + w * h;
  const std::uint8_t* cr = cb + w * h / 4;
  for (int y = 0; y < h / 2; ++y)
    for (int x = 0; x < w / 2; ++x) {
      double m[3] = {0, 0, 0};
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          for (int k = 0; k < 3; ++k) m[k] += colours[static_cast<std::size_t>(2 * y + dy) * w + 2 * x + dx][k] / 4.0;
      const Ycbcr ref = to_ycbcr(m[0], m[1], m[2]);
      const int dcb = std::abs(cb[y * (w / 2) + x] - rounded(ref.cb)),
                dcr = std::abs(cr[y * (w / 2) + x] - rounded(ref.cr));
      ASSERT_LE(dcb, 1) << x << "," << y;
      ASSERT_LE(dcr, 1) << x << "," << y;
      off_by_one += dcb + dcr;
    }
  EXPECT_LT(off_by_one, w * h * 3 / 2 / 20);
}

TEST(Yuv, PlanesAreLaidOutAsI420) {
  // Left half red, right half blue: the Y plane's rows split at the middle, Cb and Cr follow it
  // at half the width.
  const int w = 8, h = 4;
  const auto rgba = frame(w, h, [](int x, int) {
    return x < 4 ? std::array<std::uint8_t, 3>{255, 0, 0} : std::array<std::uint8_t, 3>{0, 0, 255};
  });
  std::vector<std::uint8_t> out(w * h * 3 / 2);
  rgba_to_i420(rgba, w, h, out);
  const int y_red = rounded(to_ycbcr(255, 0, 0).y), y_blue = rounded(to_ycbcr(0, 0, 255).y);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(out[y * w + x], x < 4 ? y_red : y_blue) << x << "," << y;
  const std::uint8_t* cb = out.data() + w * h;
  const std::uint8_t* cr = cb + w * h / 4;
  for (int y = 0; y < h / 2; ++y)
    for (int x = 0; x < w / 2; ++x) {
      EXPECT_NEAR(cb[y * 4 + x], x < 2 ? rounded(to_ycbcr(255, 0, 0).cb) : 240, 1);
      EXPECT_NEAR(cr[y * 4 + x], x < 2 ? 240 : rounded(to_ycbcr(0, 0, 255).cr), 1);
    }
}

TEST(Yuv, RejectsOddSizesAndWrongBuffers) {
  std::vector<std::uint8_t> rgba(6 * 4 * 4), out(6 * 4 * 3 / 2);
  EXPECT_NO_THROW(rgba_to_i420(rgba, 6, 4, out));
  EXPECT_THROW(rgba_to_i420(rgba, 3, 8, out), std::invalid_argument);
  EXPECT_THROW(rgba_to_i420(rgba, 6, 4, std::span<std::uint8_t>(out.data(), out.size() - 1)), std::invalid_argument);
  EXPECT_THROW(rgba_to_i420(std::span<const std::uint8_t>(rgba.data(), 8), 6, 4, out), std::invalid_argument);
}

}  // namespace
}  // namespace wmsim::render
