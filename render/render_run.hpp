#pragma once
// `wmsim render`: a recorded run replayed as an H.264 MP4 or as PNG frames.

#include <cstddef>
#include <functional>
#include <limits>
#include <string>

#include "model/params.hpp"

namespace wmsim {

struct RenderOptions {
  int width = 1280;                                       ///< px
  int height = 720;                                       ///< px
  double fps = 30;                                        ///< frames per second of the video
  double speed = 1;                                       ///< simulated seconds per second of video
  double t_from = 0;                                      ///< s of simulated time of the first frame
  double t_to = std::numeric_limits<double>::infinity();  ///< s; clipped to the end of the recording
  std::string focus;              ///< robot whose world model is shown in full; empty: all alike
  std::string quality = "small";  ///< the video's encoder settings (render::named_video_settings)
  // A render writing more frames than this is refused before the first (InputError naming
  // --max-frames): 100000 frames are 55 min of video at 30 fps.
  std::size_t max_frames = 100000;
};

// Checks the options (sizes, rates, times); InputError naming the bad one.
void validate(const RenderOptions& options, bool video);

// Number of frames from t_from to min(t_to, t_end), and the simulated time of frame k:
// t_from + k * speed / fps.
std::size_t frame_count(const RenderOptions& options, double t_end);
inline double frame_time(const RenderOptions& options, std::size_t k) {
  return options.t_from + static_cast<double>(k) * options.speed / options.fps;
}

// Reads run_dir's recordings, renders them with the OSMesa backend and writes either an MP4 (H.264,
// yuv420p, +faststart) at out_mp4 or PNG frames frame_000000.png ... into frames_dir (exactly one
// of the two non-empty). Output is written under a temporary name (FILE.partial, DIR.partial) and
// renamed when complete; a frames folder that exists must be empty. Missing, corrupt or truncated
// recordings and bad options are InputErrors naming the file and the problem; so is a recording
// whose truth times are not the scenario's periods within its duration. `on_start`, if given,
// is told the frame count and the video's length before the first frame is drawn; `on_frame`, if
// given, the number of frames done after each one is written.
void render_run(const Scenario& scenario, const std::string& run_dir, const RenderOptions& options,
                const std::string& out_mp4, const std::string& frames_dir,
                const std::function<void(std::size_t frames, double video_seconds)>& on_start = {},
                const std::function<void(std::size_t done)>& on_frame = {});

}  // namespace wmsim
