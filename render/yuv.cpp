#include "render/yuv.hpp"

#include <bit>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace wmsim::render {

namespace {

// The matrix times 2^16 (Y, from one pixel) and times 2^16 / 4 (Cb, Cr, from the sum of a 2x2
// block), rounded so that each row sums exactly: 219 / 255 * 2^16 for Y, 0 for Cb and Cr (grey
// maps to 128 exactly).
constexpr std::int32_t kYr = 11966, kYg = 40255, kYb = 4064;
constexpr std::int32_t kCbR = -1649, kCbG = -5547, kCbB = 7196;
constexpr std::int32_t kCrR = 7196, kCrG = -6536, kCrB = -660;
static_assert(kYr + kYg + kYb == 56285 && kCbR + kCbG + kCbB == 0 && kCrR + kCrG + kCrB == 0);
constexpr std::int32_t kYOffset = (16 << 16) + (1 << 15), kCOffset = (128 << 16) + (1 << 15);

}  // namespace

// Built for AVX2 as well as for the baseline, chosen when the program loads: the loops below
// vectorize well only with AVX2's byte shuffles (integer arithmetic: both give the same bytes).
__attribute__((target_clones("avx2", "default"))) void rgba_to_i420(std::span<const std::uint8_t> rgba, int width,
                                                                    int height, std::span<std::uint8_t> i420) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    throw std::invalid_argument("rgba_to_i420: " + std::to_string(width) + "x" + std::to_string(height) +
                                ": width and height must be positive and even");
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  if (rgba.size() != w * h * 4 || i420.size() != w * h + w * h / 2)
    throw std::invalid_argument("rgba_to_i420: buffer sizes do not match " + std::to_string(width) + "x" +
                                std::to_string(height));
  std::uint8_t* const y_plane = i420.data();
  std::uint8_t* const cb_plane = y_plane + w * h;
  std::uint8_t* const cr_plane = cb_plane + w * h / 4;
  // Pixels are read as 32-bit words, R in the low byte (little-endian); the loops then vectorize.
  static_assert(std::endian::native == std::endian::little);
  auto pixel = [](const std::uint8_t* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  };
  for (std::size_t row = 0; row < h; ++row) {
    const std::uint8_t* p = rgba.data() + row * w * 4;
    std::uint8_t* y = y_plane + row * w;
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint32_t v = pixel(p + 4 * x);
      const std::int32_t r = v & 0xff, g = (v >> 8) & 0xff, b = (v >> 16) & 0xff;
      y[x] = static_cast<std::uint8_t>((kYr * r + kYg * g + kYb * b + kYOffset) >> 16);
    }
  }
  for (std::size_t row = 0; row < h / 2; ++row) {
    const std::uint8_t* p0 = rgba.data() + 2 * row * w * 4;
    const std::uint8_t* p1 = p0 + w * 4;
    std::uint8_t* cb = cb_plane + row * (w / 2);
    std::uint8_t* cr = cr_plane + row * (w / 2);
    for (std::size_t x = 0; x < w / 2; ++x) {
      const std::uint32_t a = pixel(p0 + 8 * x), b = pixel(p0 + 8 * x + 4), c = pixel(p1 + 8 * x),
                          d = pixel(p1 + 8 * x + 4);
      // Sums of the four pixels' components; each fits in 10 bits.
      const std::int32_t sr = (a & 0xff) + (b & 0xff) + (c & 0xff) + (d & 0xff);
      const std::int32_t sg = ((a >> 8) & 0xff) + ((b >> 8) & 0xff) + ((c >> 8) & 0xff) + ((d >> 8) & 0xff);
      const std::int32_t sb = ((a >> 16) & 0xff) + ((b >> 16) & 0xff) + ((c >> 16) & 0xff) + ((d >> 16) & 0xff);
      cb[x] = static_cast<std::uint8_t>((kCbR * sr + kCbG * sg + kCbB * sb + kCOffset) >> 16);
      cr[x] = static_cast<std::uint8_t>((kCrR * sr + kCrG * sg + kCrB * sb + kCOffset) >> 16);
    }
  }
}

}  // namespace wmsim::render
