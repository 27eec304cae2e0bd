#pragma once
// PNG checks for the figure tests: the signature and IHDR by hand, the pixels through libpng.

#include <png.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "fake_run.hpp"

namespace wmsim::testing {

struct PngInfo {
  bool signature_ok = false;
  std::uint32_t width = 0, height = 0;
  std::size_t distinct_colours = 0;  ///< 0 when libpng could not decode it
};

inline std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t x = 0;
  for (int i = 0; i < 4; ++i) x = (x << 8) | static_cast<unsigned char>(s[at + i]);
  return x;
}

inline PngInfo inspect_png(const std::string& path) {
  PngInfo info;
  const std::string bytes = slurp(path);
  static const char kSig[] = "\x89PNG\r\n\x1a\n";
  info.signature_ok =
      bytes.size() > 33 && bytes.compare(0, 8, std::string(kSig, 8)) == 0 && bytes.compare(12, 4, "IHDR") == 0;
  if (!info.signature_ok) return info;
  info.width = be32(bytes, 16);
  info.height = be32(bytes, 20);

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return info;
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return info;
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 3 < pixels.size(); i += 4) {
    colours.insert(static_cast<std::uint32_t>(pixels[i]) << 24 | static_cast<std::uint32_t>(pixels[i + 1]) << 16 |
                   static_cast<std::uint32_t>(pixels[i + 2]) << 8 | pixels[i + 3]);
  }
  info.distinct_colours = colours.size();
  return info;
}

}  // namespace wmsim::testing
