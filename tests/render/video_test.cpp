#include "render/video.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "render/png.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim::render {
namespace {

using testing::fresh_dir;
using testing::probe;

std::vector<std::uint8_t> solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
  return rgb;
}

TEST(Video, NamedQualities) {
  VideoSettings s;
  s.ffmpeg = "my-ffmpeg";
  s.input = PixelFormat::rgba;
  ASSERT_TRUE(named_video_settings("fast", &s));
  EXPECT_EQ(s.preset, "ultrafast");
  EXPECT_EQ(s.crf, 20);
  EXPECT_EQ(s.x264_params, "");
  ASSERT_TRUE(named_video_settings("small", &s));  // the defaults
  const VideoSettings defaults;
  EXPECT_EQ(s.preset, defaults.preset);
  EXPECT_EQ(s.crf, defaults.crf);
  EXPECT_EQ(s.x264_params, defaults.x264_params);
  EXPECT_EQ(s.x264_params, "mbtree=1:rc-lookahead=10:cabac=1:bframes=3:deblock=0,0");
  // The program and the input layout stay.
  EXPECT_EQ(s.ffmpeg, "my-ffmpeg");
  EXPECT_EQ(s.input, PixelFormat::rgba);
  EXPECT_FALSE(named_video_settings("best", &s));
}

TEST(Video, WritesAPlayableH264Mp4) {
  const auto d = fresh_dir("video_ok");
  const std::string path = (d / "v.mp4").string();
  const int w = 96, h = 64;
  {
    VideoEncoder enc(path, w, h, 25.0);
    const auto grey = solid(w, h, 90, 160, 200);
    for (int k = 0; k < 12; ++k) enc.write_frame(grey);
    EXPECT_EQ(enc.frames(), 12u);
    EXPECT_FALSE(std::filesystem::exists(path));  // under its temporary name until finished
    enc.finish();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  auto p = probe(path);
  EXPECT_EQ(p["codec_name"], "h264");
  EXPECT_EQ(p["pix_fmt"], "yuv420p");
  EXPECT_EQ(p["width"], "96");
  EXPECT_EQ(p["height"], "64");
  EXPECT_EQ(p["nb_read_frames"], "12");
  EXPECT_EQ(p["color_space"], "bt709");
  EXPECT_EQ(p["color_range"], "tv");
  EXPECT_NEAR(std::atof(p["duration"].c_str()), 12.0 / 25.0, 0.005);
  // +faststart: the index (moov) comes before the media data.
  const std::string boxes = testing::top_level_boxes(path);
  EXPECT_LT(boxes.find("moov"), boxes.find("mdat")) << boxes;

  // The colour survives the encoding, to within yuv420p's rounding.
  const std::string png = (d / "f.png").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + path + "' -frames:v 1 '" + png + "'").c_str()), 0);
  const RgbImage img = read_png(png);
  const std::uint8_t* px = img.at(48, 32);
  EXPECT_NEAR(px[0], 90, 6);
  EXPECT_NEAR(px[1], 160, 6);
  EXPECT_NEAR(px[2], 200, 6);
}

TEST(Video, TakesBgrFrames) {
  const auto d = fresh_dir("video_bgr");
  const std::string path = (d / "v.mp4").string();
  VideoSettings s;
  s.input = PixelFormat::bgr;
  {
    VideoEncoder enc(path, 32, 32, 30.0, s);
    const auto frame = solid(32, 32, 200, 160, 90);  // blue, green, red
    for (int k = 0; k < 3; ++k) enc.write_frame(frame);
    enc.finish();
  }
  const std::string png = (d / "f.png").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + path + "' -frames:v 1 '" + png + "'").c_str()), 0);
  const RgbImage img = read_png(png);
  EXPECT_NEAR(img.at(16, 16)[0], 90, 6);
  EXPECT_NEAR(img.at(16, 16)[2], 200, 6);
}

// RGBA frames, converted to yuv420p on the encoder's thread, filled in place through
// next_frame(): every frame arrives, in order, in its colours.
TEST(Video, TakesRgbaFramesInPlace) {
  const auto d = fresh_dir("video_rgba");
  const std::string path = (d / "v.mp4").string();
  VideoSettings s;
  s.input = PixelFormat::rgba;
  const int w = 64, h = 48, n = 20;
  {
    VideoEncoder enc(path, w, h, 10.0, s);
    for (int k = 0; k < n; ++k) {
      const std::span<std::uint8_t> f = enc.next_frame();
      ASSERT_EQ(f.size(), static_cast<std::size_t>(w * h * 4));
      // Frame k is a grey of level 10 k, so the order can be read back.
      for (std::size_t i = 0; i < f.size(); i += 4) {
        f[i] = f[i + 1] = f[i + 2] = static_cast<std::uint8_t>(10 * k);
        f[i + 3] = 255;
      }
      enc.submit_frame();
    }
    EXPECT_EQ(enc.frames(), static_cast<std::size_t>(n));
    enc.finish();
  }
  auto p = probe(path);
  EXPECT_EQ(p["pix_fmt"], "yuv420p");
  EXPECT_EQ(p["nb_read_frames"], std::to_string(n));
  EXPECT_EQ(p["color_space"], "bt709");
  for (const int k : {0, 7, 19}) {
    const std::string png = (d / ("f" + std::to_string(k) + ".png")).string();
    const std::string cmd =
        "ffmpeg -v error -y -i '" + path + "' -vf 'select=eq(n\\," + std::to_string(k) + ")' -frames:v 1 '" + png + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const RgbImage img = read_png(png);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(32, 24)[c], 10 * k, 3) << "frame " << k;
  }
  // A colour, through the whole chain (BT.709 both ways).
  const std::string colour_path = (d / "c.mp4").string();
  {
    VideoEncoder enc(colour_path, w, h, 10.0, s);
    std::vector<std::uint8_t> f(static_cast<std::size_t>(w * h * 4));
    for (std::size_t i = 0; i < f.size(); i += 4) {
      f[i] = 200;
      f[i + 1] = 160;
      f[i + 2] = 90;
      f[i + 3] = 255;
    }
    for (int k = 0; k < 3; ++k) enc.write_frame(f);
    enc.finish();
  }
  const std::string png = (d / "c.png").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + colour_path + "' -frames:v 1 '" + png + "'").c_str()), 0);
  const RgbImage img = read_png(png);
  EXPECT_NEAR(img.at(32, 24)[0], 200, 6);
  EXPECT_NEAR(img.at(32, 24)[1], 160, 6);
  EXPECT_NEAR(img.at(32, 24)[2], 90, 6);
}

TEST(Video, AbandonedVideoLeavesNothing) {
  const auto d = fresh_dir("video_abandon");
  const std::string path = (d / "v.mp4").string();
  {
    VideoEncoder enc(path, 32, 32, 30.0);
    enc.write_frame(solid(32, 32, 1, 2, 3));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(Video, FfmpegFailureIsReportedWithItsMessage) {
  const auto d = fresh_dir("video_fail");
  const std::string path = (d / "v.mp4").string();
  VideoSettings bad;
  bad.preset = "no-such-preset";
  try {
    VideoEncoder enc(path, 32, 32, 30.0, bad);
    for (int k = 0; k < 50; ++k) enc.write_frame(solid(32, 32, 1, 2, 3));
    enc.finish();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("exit status"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(Video, BadArgumentsAndMissingProgram) {
  const auto d = fresh_dir("video_args");
  const std::string path = (d / "v.mp4").string();
  EXPECT_THROW(VideoEncoder(path, 33, 32, 30.0), std::invalid_argument);  // yuv420p needs even sizes
  EXPECT_THROW(VideoEncoder(path, 32, 32, 0.0), std::invalid_argument);
  VideoSettings missing;
  missing.ffmpeg = "wmsim-no-such-ffmpeg";
  try {
    VideoEncoder enc(path, 32, 32, 30.0, missing);
    // posix_spawnp may only fail in the child: then writing or finishing fails.
    enc.write_frame(solid(32, 32, 1, 2, 3));
    enc.finish();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
  VideoEncoder enc(path, 32, 32, 30.0);
  const std::vector<std::uint8_t> wrong(10);
  EXPECT_THROW(enc.write_frame(wrong), std::invalid_argument);
  enc.finish();
  EXPECT_THROW(enc.next_frame(), std::logic_error);
}

// ffmpeg that stops reading while frames are still queued: the next call reports it, and the
// encoder can still be destroyed (its writer thread blocked in send() is released).
TEST(Video, FfmpegDyingMidStreamIsReported) {
  const auto d = fresh_dir("video_dies");
  const std::string path = (d / "v.mp4").string();
  const std::string fake = (d / "fake-ffmpeg").string();
  {
    std::ofstream script(fake);
    script << "#!/bin/sh\nhead -c 5000 >/dev/null\necho 'fake ffmpeg gives up' >&2\nexit 3\n";
  }
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  VideoSettings s;
  s.ffmpeg = fake;
  s.input = PixelFormat::rgba;
  try {
    VideoEncoder enc(path, 64, 64, 30.0, s);
    for (int k = 0; k < 100; ++k) {
      enc.next_frame();
      enc.submit_frame();
    }
    enc.finish();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("exit status 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("fake ffmpeg gives up"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  // Abandoned while the writer is blocked on a reader that never reads.
  const std::string stuck = (d / "stuck-ffmpeg").string();
  {
    std::ofstream script(stuck);
    script << "#!/bin/sh\nexec sleep 30\n";
  }
  std::filesystem::permissions(stuck, std::filesystem::perms::owner_all);
  s.ffmpeg = stuck;
  {
    VideoEncoder enc(path, 640, 480, 30.0, s);
    for (int k = 0; k < 2; ++k) {
      enc.next_frame();
      enc.submit_frame();
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

}  // namespace
}  // namespace wmsim::render
