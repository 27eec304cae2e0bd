#include "render/render_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>

#include "base/errors.hpp"
#include "render/png.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim {
namespace {

using render::testing::fresh_dir;
namespace fs = std::filesystem;

fs::path recorded_run(const std::string& name, double duration = 1.2) {
  const auto d = fresh_dir(name);
  render::testing::RunContent c;
  c.duration = duration;
  c.particles = true;
  render::testing::write_run(d, Scenario{}, c);
  return d;
}

RenderOptions small() {
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  return o;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderRun, FrameTimesFollowFpsAndSpeed) {
  RenderOptions o;
  o.fps = 30;
  o.speed = 2;
  o.t_from = 1.0;
  EXPECT_DOUBLE_EQ(frame_time(o, 0), 1.0);
  EXPECT_DOUBLE_EQ(frame_time(o, 3), 1.2);
  EXPECT_EQ(frame_count(o, 2.0), 16u);  // 1.0, 1.0667, ..., 2.0
  o.t_to = 1.5;
  EXPECT_EQ(frame_count(o, 2.0), 8u);
  EXPECT_EQ(frame_count(o, 0.5), 0u);
}

TEST(RenderRun, WritesAnH264VideoOfTheRun) {
  const auto run = recorded_run("run_video");
  const auto out = fresh_dir("run_video_out") / "replay.mp4";
  RenderOptions o = small();
  o.t_to = 1.0;
  render_run(Scenario{}, run.string(), o, out.string(), "");
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  auto p = render::testing::probe(out);
  EXPECT_EQ(p["codec_name"], "h264");
  EXPECT_EQ(p["pix_fmt"], "yuv420p");
  EXPECT_EQ(p["width"], "320");
  EXPECT_EQ(p["height"], "180");
  EXPECT_EQ(p["nb_read_frames"], "31");  // 0 s to 1 s at 30 fps, both ends
  EXPECT_NEAR(std::atof(p["duration"].c_str()), 31.0 / 30.0, 0.01);
  const std::string boxes = render::testing::top_level_boxes(out);
  EXPECT_LT(boxes.find("moov"), boxes.find("mdat")) << boxes;
}

TEST(RenderRun, WritesNumberedPngFrames) {
  const auto run = recorded_run("run_frames");
  const auto frames = fresh_dir("run_frames_out") / "frames";
  RenderOptions o = small();
  o.t_from = 0.5;
  o.t_to = 0.6;
  o.focus = "beta";
  render_run(Scenario{}, run.string(), o, "", frames.string());
  for (int k = 0; k < 4; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    ASSERT_TRUE(fs::exists(frames / name)) << name;
    const render::RgbImage img = render::read_png((frames / name).string());
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 180);
  }
  EXPECT_FALSE(fs::exists(frames / "frame_000004.png"));
  EXPECT_FALSE(fs::exists(frames.string() + ".partial"));
  // Frames differ as the robots move.
  EXPECT_NE(render::read_png((frames / "frame_000000.png").string()).rgb,
            render::read_png((frames / "frame_000003.png").string()).rgb);
}

TEST(RenderRun, BadRecordingsAreInputErrorsAndLeaveNoOutput) {
  const auto run = fresh_dir("run_bad");
  const auto out = fresh_dir("run_bad_out") / "replay.mp4";
  const auto frames = fresh_dir("run_bad_frames") / "frames";
  std::string msg = input_error([&] { render_run(Scenario{}, run.string(), small(), out.string(), ""); });
  EXPECT_NE(msg.find("truth.csv"), std::string::npos) << msg;
  render::testing::write_text(run / "truth.csv", "t,object,x,y,theta,vx,vy,omega\n0,alpha,0,0,0,0,0,0\n0,beta,1,1");
  msg = input_error([&] { render_run(Scenario{}, run.string(), small(), "", frames.string()); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  EXPECT_FALSE(fs::exists(frames));
  EXPECT_FALSE(fs::exists(frames.string() + ".partial"));
}

TEST(RenderRun, BadOptionsAreInputErrors) {
  const auto run = recorded_run("run_options", 0.3);
  const auto dir = fresh_dir("run_options_out");
  const std::string out = (dir / "v.mp4").string();
  auto fails_with = [&](RenderOptions o, const char* expect, const std::string& mp4, const std::string& frames) {
    const std::string msg = input_error([&] { render_run(Scenario{}, run.string(), o, mp4, frames); });
    EXPECT_NE(msg.find(expect), std::string::npos) << "'" << msg << "' lacks '" << expect << "'";
  };
  RenderOptions o = small();
  fails_with(o, "exactly one", "", "");
  fails_with(o, "exactly one", out, (dir / "f").string());
  o.width = 321;
  fails_with(o, "even", out, "");
  o = small();
  o.width = 4;
  fails_with(o, "--size", out, "");
  o = small();
  o.fps = 0;
  fails_with(o, "--fps", out, "");
  o = small();
  o.speed = -1;
  fails_with(o, "--speed", out, "");
  o = small();
  o.t_from = 1.0;
  o.t_to = 0.5;
  fails_with(o, "--to", out, "");
  o = small();
  o.quality = "best";
  fails_with(o, "--quality best: allowed: small, fast", out, "");
  o = small();
  o.t_from = 10.0;
  fails_with(o, "after the end", out, "");
  o = small();
  o.focus = "delta";
  fails_with(o, "alpha, beta, gamma", out, "");
  // A frames folder with something in it is not overwritten.
  const auto full = dir / "full";
  fs::create_directories(full);
  render::testing::write_text(full / "keep.txt", "mine");
  fails_with(small(), "not empty", "", full.string());
  EXPECT_TRUE(fs::exists(full / "keep.txt"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace wmsim
