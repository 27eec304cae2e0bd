#pragma once
// PNG files of frames (libpng's simplified API): 8-bit RGB, rows top first.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace wmsim::render {

// Writes `path` under a temporary name and renames it when complete; throws std::runtime_error
// naming the file when it cannot.
void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, top row first

  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// Reads any PNG as 8-bit RGB; throws std::runtime_error naming the file when it cannot.
RgbImage read_png(const std::string& path);

}  // namespace wmsim::render
