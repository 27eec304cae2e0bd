#pragma once
// H.264 MP4 output through the ffmpeg program: raw frames go down a local socket to
// `ffmpeg -f rawvideo -pix_fmt rgb24|bgr24 ... -c:v libx264 -pix_fmt yuv420p -movflags +faststart`,
// which writes FILE.partial; finish() checks ffmpeg's exit status and renames the file into place.

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <sys/types.h>

#include "render/backend.hpp"

namespace wmsim::render {

struct VideoSettings {
  std::string ffmpeg = "ffmpeg";  ///< program, looked up in PATH
  // x264's fastest preset: the replay is flat colour and thin lines, which it codes well anyway.
  std::string preset = "ultrafast";
  int crf = 20;  ///< constant quality, 0 (lossless) to 51; 20 keeps the text sharp
  // Byte order of the frames handed over. bgr24 takes swscale's direct path to yuv420p, about 2 ms
  // less CPU a 1280x720 frame than rgb24.
  PixelOrder input = PixelOrder::kRgb;
};

class VideoEncoder {
 public:
  // Starts ffmpeg; throws std::runtime_error when it cannot, std::invalid_argument for a bad size
  // (width and height must be even for yuv420p) or frame rate.
  VideoEncoder(std::string path, int width, int height, double fps, const VideoSettings& settings = {});
  // An unfinished video is abandoned: ffmpeg is stopped and the partial file removed.
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame, width * height * 3 bytes in the settings' byte order, top row first.
  void write_frame(std::span<const std::uint8_t> rgb);
  // Ends the stream, waits for ffmpeg and renames the file into place; throws std::runtime_error
  // with ffmpeg's own message when it failed.
  void finish();

  std::size_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  int wait_child();
  std::string log_tail() const;

  std::string path_;
  std::string partial_;
  std::size_t frame_bytes_;
  int fd_ = -1;          ///< our end of the socket that is ffmpeg's standard input
  std::FILE* log_ = nullptr;  ///< ffmpeg's standard error
  pid_t pid_ = -1;
  std::size_t frames_ = 0;
  bool finished_ = false;
};

}  // namespace wmsim::render
