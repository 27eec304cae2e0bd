#include "render/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "render/yuv.hpp"

extern char** environ;

namespace wmsim::render {
namespace {

std::string number_text(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace

bool named_video_settings(std::string_view name, VideoSettings* settings) {
  const VideoSettings defaults;
  if (name == "small") {
    settings->preset = defaults.preset;
    settings->crf = defaults.crf;
    settings->x264_params = defaults.x264_params;
    return true;
  }
  if (name == "fast") {
    settings->preset = "ultrafast";
    settings->crf = 20;
    settings->x264_params.clear();
    return true;
  }
  return false;
}

VideoEncoder::VideoEncoder(std::string path, int width, int height, double fps, const VideoSettings& settings)
    : path_(std::move(path)), partial_(path_ + ".partial"), width_(width), height_(height), input_(settings.input) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    throw std::invalid_argument("video size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": width and height must be positive and even (yuv420p)");
  if (!(fps > 0.0 && fps <= 1000.0)) throw std::invalid_argument("video frame rate must be in (0, 1000]");
  frame_bytes_ = frame_bytes(settings.input, width, height);
  // The buffers first: if they cannot be had, there is no ffmpeg yet to stop.
  for (auto& slot : slots_) slot.resize(frame_bytes_);
  if (settings.input == PixelFormat::rgba)
    yuv_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3 / 2);

  // A socket rather than a pipe: send(MSG_NOSIGNAL) reports a dead ffmpeg as EPIPE without
  // raising SIGPIPE in the whole process.
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw std::runtime_error(std::string("cannot create the socket to ffmpeg: ") + std::strerror(errno));
  const int buffer_bytes = 1 << 22;
  setsockopt(sv[0], SOL_SOCKET, SO_SNDBUF, &buffer_bytes, sizeof buffer_bytes);
  log_ = std::tmpfile();
  if (!log_) {
    close(sv[0]);
    close(sv[1]);
    throw std::runtime_error(std::string("cannot create ffmpeg's log file: ") + std::strerror(errno));
  }
  fcntl(fileno(log_), F_SETFD, FD_CLOEXEC);

  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = number_text(fps), crf = std::to_string(settings.crf);
  const bool convert_here = settings.input == PixelFormat::rgba;
  const char* input = convert_here ? "yuv420p" : settings.input == PixelFormat::bgr ? "bgr24" : "rgb24";
  std::vector<std::string> args = {
      settings.ffmpeg, "-hide_banner", "-nostats", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt",
      input,           "-s",           size,       "-r",        rate,    "-i", "-",  "-an"};
  if (!convert_here) {
    for (const char* a : {"-vf", "scale=out_color_matrix=bt709:out_range=tv"}) args.emplace_back(a);
  }
  for (const char* a : {"-c:v",
                        "libx264",
                        "-preset",
                        settings.preset.c_str(),
                        "-crf",
                        crf.c_str(),
                        "-pix_fmt",
                        "yuv420p",
                        "-colorspace",
                        "bt709",
                        "-color_primaries",
                        "bt709",
                        "-color_trc",
                        "iec61966-2-1",
                        "-color_range",
                        "tv",
                        "-movflags",
                        "+faststart",
                        "-f",
                        "mp4"})
    args.emplace_back(a);
  if (!settings.x264_params.empty()) {
    args.emplace_back("-x264-params");
    args.push_back(settings.x264_params);
  }
  args.push_back(partial_);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, sv[1], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fileno(log_), 2);
  const int rc = posix_spawnp(&pid_, settings.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(sv[1]);
  if (rc != 0) {
    close(sv[0]);
    std::fclose(log_);
    pid_ = -1;
    throw std::runtime_error("cannot start '" + settings.ffmpeg + "': " + std::strerror(rc) + " (install ffmpeg)");
  }
  fd_ = sv[0];
  try {
    thread_ = std::thread([this] { writer(); });
  } catch (...) {
    // No thread: the destructor will not run, so undo what it would.
    close(fd_);
    kill(pid_, SIGTERM);
    wait_child();
    std::remove(partial_.c_str());
    std::fclose(log_);
    throw;
  }
}

VideoEncoder::~VideoEncoder() {
  // Unblocks a send() in progress, so the writer can end.
  if (fd_ >= 0) shutdown(fd_, SHUT_RDWR);
  stop_writer();
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    wait_child();
  }
  if (!finished_) std::remove(partial_.c_str());
  if (log_) std::fclose(log_);
}

bool VideoEncoder::send_all(const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = send(fd_, p, n, MSG_NOSIGNAL);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

void VideoEncoder::writer() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return queued_ > 0 || closing_; });
    if (queued_ == 0) return;  // closing, and everything sent
    const std::vector<std::uint8_t>& frame = slots_[head_];
    lock.unlock();
    bool ok;
    if (input_ == PixelFormat::rgba) {
      rgba_to_i420(frame, width_, height_, yuv_);
      ok = send_all(yuv_.data(), yuv_.size());
    } else {
      ok = send_all(frame.data(), frame.size());
    }
    lock.lock();
    head_ = (head_ + 1) % kSlots;
    --queued_;
    if (!ok) broken_ = true;
    changed_.notify_all();
    if (!ok) return;
  }
}

void VideoEncoder::stop_writer() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void VideoEncoder::check_writer() {
  bool broken;
  {
    std::lock_guard lock(mutex_);
    broken = broken_;
  }
  if (broken) {
    stop_writer();
    fail("ffmpeg stopped reading frames");
  }
}

int VideoEncoder::wait_child() {
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) {
      status = -1;
      break;
    }
  }
  pid_ = -1;
  return status;
}

std::string VideoEncoder::log_tail() const {
  if (!log_) return "";
  std::fflush(log_);
  const long end = std::ftell(log_);
  const long start = end > 2000 ? end - 2000 : 0;
  std::fseek(log_, start, SEEK_SET);
  std::string s(static_cast<std::size_t>(end - start), '\0');
  s.resize(std::fread(s.data(), 1, s.size(), log_));
  std::fseek(log_, 0, SEEK_END);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

void VideoEncoder::fail(const std::string& what) {
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
  fail_with(what, pid_ > 0 ? wait_child() : 0);
}

void VideoEncoder::fail_with(const std::string& what, int status) {
  std::remove(partial_.c_str());
  std::string msg = path_ + ": " + what;
  if (WIFEXITED(status))
    msg += " (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  else if (WIFSIGNALED(status))
    msg += " (killed by signal " + std::to_string(WTERMSIG(status)) + ")";
  const std::string tail = log_tail();
  if (!tail.empty()) msg += ": " + tail;
  throw std::runtime_error(msg);
}

std::span<std::uint8_t> VideoEncoder::next_frame() {
  if (finished_ || fd_ < 0) throw std::logic_error("VideoEncoder: frame written after finish()");
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return queued_ < kSlots || broken_; });
  const bool broken = broken_;
  const std::size_t slot = (head_ + queued_) % kSlots;
  lock.unlock();
  if (broken) check_writer();
  return slots_[slot];
}

void VideoEncoder::submit_frame() {
  if (finished_ || fd_ < 0) throw std::logic_error("VideoEncoder: frame written after finish()");
  {
    std::lock_guard lock(mutex_);
    if (queued_ == kSlots) throw std::logic_error("VideoEncoder: submit_frame() without next_frame()");
    ++queued_;
  }
  changed_.notify_all();
  ++frames_;
  check_writer();
}

void VideoEncoder::write_frame(std::span<const std::uint8_t> frame) {
  if (frame.size() != frame_bytes_)
    throw std::invalid_argument("VideoEncoder: a frame of " + std::to_string(frame.size()) + " bytes, expected " +
                                std::to_string(frame_bytes_));
  const std::span<std::uint8_t> slot = next_frame();
  std::copy(frame.begin(), frame.end(), slot.begin());
  submit_frame();
}

void VideoEncoder::finish() {
  if (finished_) return;
  if (fd_ < 0) throw std::logic_error("VideoEncoder: finish() after a failure");
  stop_writer();
  check_writer();
  // Closing our end is ffmpeg's end of input; it then writes the index and moves it to the front.
  close(fd_);
  fd_ = -1;
  const int status = wait_child();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) fail_with("ffmpeg failed", status);
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    std::remove(partial_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the finished video into place (" + std::strerror(e) + ")");
  }
  finished_ = true;
}

}  // namespace wmsim::render
