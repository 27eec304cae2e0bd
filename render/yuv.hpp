#pragma once
// RGBA frames to the yuv420p (I420) that x264 codes: the Y plane, width x height, then the Cb and
// Cr planes, (width / 2) x (height / 2) each, rows top first. Done by the video encoder on its own
// thread, so that ffmpeg only copies frames and half as many bytes go to it.
//
// ITU-R BT.709 (the matrix players assume for HD video, and the one the encoder writes into the
// stream), limited range, from the gamma-encoded values as stored:
//   Y' = 0.2126 R + 0.7152 G + 0.0722 B            (R, G, B in [0, 1])
//   Y  = 16 + 219 Y',  Cb = 128 + 224 (B - Y') / 1.8556,  Cr = 128 + 224 (R - Y') / 1.5748
// rounded to the nearest integer; chroma from the mean colour of each 2x2 block (centred siting).
// The conversion runs in 16-bit fixed point: within 1 of to_ycbcr() rounded, exact for grey.

#include <cstdint>
#include <span>

namespace wmsim::render {

struct Ycbcr {
  double y = 0.0, cb = 0.0, cr = 0.0;  ///< unrounded, on the 8-bit scale
};

// The conversion of one colour with components in [0, 255], in double precision: the reference.
constexpr Ycbcr to_ycbcr(double r, double g, double b) {
  const double y = (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255.0;
  return {16.0 + 219.0 * y, 128.0 + 224.0 * (b / 255.0 - y) / 1.8556, 128.0 + 224.0 * (r / 255.0 - y) / 1.5748};
}

// `rgba`: width * height * 4 bytes (alpha ignored); `i420`: width * height * 3 / 2 bytes. Throws
// std::invalid_argument for odd or non-positive sizes and for buffers of another size.
void rgba_to_i420(std::span<const std::uint8_t> rgba, int width, int height, std::span<std::uint8_t> i420);

}  // namespace wmsim::render
