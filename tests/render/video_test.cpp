#include "render/video.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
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
  s.input = PixelOrder::kBgr;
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
}

}  // namespace
}  // namespace wmsim::render
