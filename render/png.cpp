#include "render/png.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace wmsim::render {

void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::invalid_argument(path + ": image size and pixel buffer do not match");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  // Speed over size: frames are many and mostly flat colour, which compresses well anyway.
  image.flags = PNG_IMAGE_FLAG_FAST;
  const std::string partial = path + ".partial";
  const int ok = png_image_write_to_file(&image, partial.c_str(), 0, rgb.data(), width * 3, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!ok) {
    std::remove(partial.c_str());
    throw std::runtime_error(path + ": cannot write the PNG (" + message + ")");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error(path + ": cannot rename the finished PNG into place (" + std::strerror(errno) + ")");
  }
}

RgbImage read_png(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw std::runtime_error(path + ": cannot read the PNG (" + std::string(image.message) + ")");
  image.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error(path + ": cannot decode the PNG (" + message + ")");
  }
  return out;
}

}  // namespace wmsim::render
