#include "render/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace wmsim::render {
namespace {

std::string number_text(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace

VideoEncoder::VideoEncoder(std::string path, int width, int height, double fps, const VideoSettings& settings)
    : path_(std::move(path)), partial_(path_ + ".partial") {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    throw std::invalid_argument("video size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": width and height must be positive and even (yuv420p)");
  if (!(fps > 0.0 && fps <= 1000.0)) throw std::invalid_argument("video frame rate must be in (0, 1000]");
  frame_bytes_ = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;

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
  std::vector<std::string> args = {settings.ffmpeg, "-hide_banner", "-nostats", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt",
                                   settings.input == PixelOrder::kBgr ? "bgr24" : "rgb24", "-s", size, "-r", rate, "-i", "-",
                                   "-an", "-c:v", "libx264", "-preset", settings.preset, "-crf", crf,
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", partial_};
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
}

VideoEncoder::~VideoEncoder() {
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    wait_child();
  }
  if (!finished_) std::remove(partial_.c_str());
  if (log_) std::fclose(log_);
}

int VideoEncoder::wait_child() {
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) { status = -1; break; }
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
  if (fd_ >= 0) { close(fd_); fd_ = -1; }
  const int status = pid_ > 0 ? wait_child() : 0;
  std::remove(partial_.c_str());
  std::string msg = path_ + ": " + what;
  if (WIFEXITED(status)) msg += " (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  else if (WIFSIGNALED(status)) msg += " (killed by signal " + std::to_string(WTERMSIG(status)) + ")";
  const std::string tail = log_tail();
  if (!tail.empty()) msg += ": " + tail;
  throw std::runtime_error(msg);
}

void VideoEncoder::write_frame(std::span<const std::uint8_t> rgb) {
  if (finished_ || fd_ < 0) throw std::logic_error("VideoEncoder: frame written after finish()");
  if (rgb.size() != frame_bytes_)
    throw std::invalid_argument("VideoEncoder: a frame of " + std::to_string(rgb.size()) + " bytes, expected " +
                                std::to_string(frame_bytes_));
  const std::uint8_t* p = rgb.data();
  std::size_t left = rgb.size();
  while (left > 0) {
    const ssize_t n = send(fd_, p, left, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("ffmpeg stopped reading frames");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (finished_) return;
  if (fd_ < 0) throw std::logic_error("VideoEncoder: finish() after a failure");
  // Closing our end is ffmpeg's end of input; it then writes the index and moves it to the front.
  close(fd_);
  fd_ = -1;
  const int status = wait_child();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    pid_ = -1;
    std::string msg = path_ + ": ffmpeg failed";
    if (WIFEXITED(status)) msg += " (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    else if (WIFSIGNALED(status)) msg += " (killed by signal " + std::to_string(WTERMSIG(status)) + ")";
    const std::string tail = log_tail();
    if (!tail.empty()) msg += ": " + tail;
    std::remove(partial_.c_str());
    throw std::runtime_error(msg);
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    std::remove(partial_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the finished video into place (" + std::strerror(e) + ")");
  }
  finished_ = true;
}

}  // namespace wmsim::render
