#pragma once
// H.264 MP4 output through the ffmpeg program: raw frames go down a local socket to
// `ffmpeg -f rawvideo -pix_fmt yuv420p|rgb24|bgr24 ... -c:v libx264 -pix_fmt yuv420p -movflags
// +faststart`, which writes FILE.partial; finish() checks ffmpeg's exit status and renames the file
// into place. The stream is tagged with what it holds, so players show the colours drawn: the
// BT.709 matrix in limited range, and sRGB primaries (BT.709's) and transfer curve, as the frames
// are sRGB pictures.
//
// A writer thread of the encoder's own converts RGBA frames to yuv420p (render/yuv.hpp) and sends
// them, from a ring of two frame buffers, so the caller draws frame k + 1 while frame k is converted
// and sent and ffmpeg codes frame k - 1.

#include <sys/types.h>

#include <array>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "render/backend.hpp"

namespace wmsim::render {

struct VideoSettings {
  std::string ffmpeg = "ffmpeg";  ///< program, looked up in PATH
  // x264's settings: the "small" quality (named_video_settings). The frames are flat colour and
  // thin lines on a static field; what moves is small and antialiased, which motion search
  // predicts poorly, so each coded frame costs much unless the static background is coded once
  // well and then skipped: x264's macroblock tree (mbtree, which needs a lookahead) does that.
  // On ultrafast's cheap motion search, with CABAC, three B-frames and the deblocking filter
  // (which ultrafast leaves off) back: as small as superfast at crf 26 for about 2 ms less CPU a
  // frame (docs/performance.md).
  std::string preset = "ultrafast";
  int crf = 28;  ///< constant quality, 0 (lossless) to 51
  std::string x264_params = "mbtree=1:rc-lookahead=10:cabac=1:bframes=3:deblock=0,0";  ///< -x264-params, empty for none
  // Layout of the frames handed over. kRgba frames are converted here, on the writer thread, and
  // reach ffmpeg as yuv420p, which it only copies: half the bytes of RGB and no work on
  // ffmpeg's side. kRgb and kBgr go as they are and ffmpeg converts them (bgr24 the faster).
  PixelFormat input = PixelFormat::rgb;
};

// The encoder settings `wmsim render --quality NAME` chooses, on top of `base` (program and
// input layout kept): "small" (the default: x264 ultrafast with a macroblock tree over a 10-frame
// lookahead, CABAC, 3 B-frames and deblocking, crf 28; under 30 MB for 3 minutes at 1280x720) or
// "fast" (x264 ultrafast, crf 20: the earlier default, about 4.5 times the size for a little less
// CPU). False for another name.
bool named_video_settings(std::string_view name, VideoSettings* settings);
inline constexpr const char* kVideoQualities = "small, fast";

class VideoEncoder {
 public:
  // Starts ffmpeg and the writer thread; throws std::runtime_error when it cannot,
  // std::invalid_argument for a bad size (width and height must be even for yuv420p) or frame rate.
  VideoEncoder(std::string path, int width, int height, double fps, const VideoSettings& settings = {});
  // An unfinished video is abandoned: ffmpeg is stopped and the partial file removed.
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // The buffer the next frame goes into, frame_bytes(settings.input, width, height) bytes, top row
  // first; the caller fills it, then calls submit_frame(). Waits while the writer thread holds
  // both buffers.
  std::span<std::uint8_t> next_frame();
  // Hands the frame filled through next_frame() to the writer thread and returns.
  void submit_frame();
  // Copies a frame into next_frame() and submits it.
  void write_frame(std::span<const std::uint8_t> frame);
  // Sends what is still queued, ends the stream, waits for ffmpeg and renames the file into
  // place; throws std::runtime_error with ffmpeg's own message when it failed.
  void finish();

  std::size_t frames() const { return frames_; }

 private:
  static constexpr std::size_t kSlots = 2;
  void writer();
  bool send_all(const std::uint8_t* p, std::size_t n);
  void stop_writer();
  void check_writer();
  // Stops ffmpeg (end of input), then fail_with() how it ended.
  [[noreturn]] void fail(const std::string& what);
  // Removes the partial file and throws std::runtime_error: what, ffmpeg's exit status and the
  // end of its log.
  [[noreturn]] void fail_with(const std::string& what, int status);
  int wait_child();
  std::string log_tail() const;

  std::string path_;
  std::string partial_;
  int width_, height_;
  PixelFormat input_;
  std::size_t frame_bytes_;
  int fd_ = -1;               ///< our end of the socket that is ffmpeg's standard input
  std::FILE* log_ = nullptr;  ///< ffmpeg's standard error
  pid_t pid_ = -1;
  std::size_t frames_ = 0;
  bool finished_ = false;

  // The ring between the caller and the writer: slots [head_, head_ + queued_) hold frames to
  // send, oldest first; the caller fills slot (head_ + queued_) % kSlots. Guarded by mutex_.
  std::array<std::vector<std::uint8_t>, kSlots> slots_;
  std::vector<std::uint8_t> yuv_;  ///< the writer's converted frame
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t head_ = 0, queued_ = 0;
  bool closing_ = false;  ///< no more frames: the writer sends what is queued and ends
  bool broken_ = false;   ///< the writer could not send (ffmpeg stopped reading)
  std::thread thread_;
};

}  // namespace wmsim::render
