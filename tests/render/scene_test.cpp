#include "render/scene.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "render/null_backend.hpp"
#include "render/osmesa_backend.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim::render {
namespace {

using testing::fresh_dir;
using testing::write_text;

constexpr int kW = 640, kH = 360;

// Three robots and the ball standing still at known places, the truth only.
std::filesystem::path still_run(const std::string& name) {
  const auto d = fresh_dir(name);
  std::string s = "t,object,x,y,theta,vx,vy,omega\n";
  for (const char* t : {"0.000000", "0.990000"}) {
    s += std::string(t) + ",alpha,-2.0,0.0,0.0,0,0,0\n";
    s += std::string(t) + ",beta,1.0,1.5,-1.570796,0,0,0\n";
    s += std::string(t) + ",gamma,1.0,-1.5,1.570796,0,0,0\n";
    s += std::string(t) + ",ball,2.5,-2.0,0,0,0,0\n";
  }
  write_text(d / "truth.csv", s);
  return d;
}

int distance(Rgba a, const std::uint8_t* p) { return std::abs(a.r - p[0]) + std::abs(a.g - p[1]) + std::abs(a.b - p[2]); }

struct Rendered {
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(kW * kH * 3);
  const std::uint8_t* at(Px p) const {
    const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
    return &rgb[(static_cast<std::size_t>(y) * kW + x) * 3];
  }
};

TEST(Scene, MapsTheFieldIntoTheFrameBesideThePanel) {
  const auto d = still_run("scene_map");
  Scenario sc;
  const Recording rec = read_recording(d.string(), sc);
  NullBackend b(1280, 720);
  ScenePainter painter(sc, rec, b, {});
  // The walls' box (11 m x 8 m) fills the frame's height less its margins.
  EXPECT_NEAR(painter.px_per_m(), (720.0 - 2 * 18.0) / (8.0 + 0.12), 0.5);
  const Px centre = painter.to_px({0.0, 0.0});
  EXPECT_NEAR(centre.y, 360.0f, 0.5f);
  EXPECT_LT(centre.x, 640.0f);  // left of the frame's middle: the panel is on the right
  const Px up = painter.to_px({0.0, 1.0});
  EXPECT_LT(up.y, centre.y);    // +y of the field points up the screen
  const Px corner = painter.to_px({sc.field.wall_half_x(), sc.field.wall_half_y()});
  EXPECT_GT(corner.x, 0.0f);
  EXPECT_LT(corner.x, 1280.0f * 0.76f);
  EXPECT_GT(corner.y, 0.0f);
}

TEST(Scene, PixelsShowBallRobotsAndField) {
  const auto d = still_run("scene_pixels");
  Scenario sc;
  const Recording rec = read_recording(d.string(), sc);
  OsmesaBackend b(kW, kH);
  ScenePainter painter(sc, rec, b, {});
  painter.draw_static();
  painter.draw_frame(0.5);
  Rendered f;
  b.read_rgb(f.rgb);

  EXPECT_LE(distance(kBallColour, f.at(painter.to_px({2.5, -2.0}))), 6) << "ball";
  // Behind the centre: the heading line runs from the centre forwards.
  const double r = sc.robots.radius;
  EXPECT_LE(distance(robot_colour(0), f.at(painter.to_px({-2.0 - 0.4 * r, 0.0}))), 6) << "alpha, heading +x";
  EXPECT_LE(distance(robot_colour(1), f.at(painter.to_px({1.0, 1.5 + 0.4 * r}))), 6) << "beta, heading -y";
  EXPECT_LE(distance(robot_colour(2), f.at(painter.to_px({1.0, -1.5 - 0.4 * r}))), 6) << "gamma, heading +y";
  // Field elsewhere (mid-stripe, away from lines and range circles), surround beyond the lines.
  const std::uint8_t* field = f.at(painter.to_px({3.0, -0.5}));
  EXPECT_LE(std::min(distance(kFieldLight, field), distance(kFieldDark, field)), 3) << "field";
  EXPECT_LE(distance(kSurround, f.at(painter.to_px({0.6, 3.5}))), 3) << "surround";
  EXPECT_LE(distance(kBackground, f.at({2.0f, 2.0f})), 3) << "outside the walls";
}

TEST(Scene, EstimatesAreGhostsInTheObserversColour) {
  const auto d = still_run("scene_ghost");
  // Alpha believes it stands 1 m north of where it is.
  write_text(d / "estimates.csv",
             "t,observer,object,x,y,theta,vx,vy,omega\n"
             "0.000000,alpha,alpha,-2.0,1.0,0.0,0,0,0\n"
             "1.000000,alpha,alpha,-2.0,1.0,0.0,0,0,0\n");
  Scenario sc;
  sc.sensors.vision.range = 0.5;  // keeps the range circles clear of the ghost
  const Recording rec = read_recording(d.string(), sc);
  OsmesaBackend b(kW, kH);
  ScenePainter painter(sc, rec, b, {});
  painter.draw_static();
  painter.draw_frame(0.5);
  Rendered f;
  b.read_rgb(f.rgb);
  const double r = sc.robots.radius;
  // On the ghost's outline (left side, away from its heading tick), which rings the body 3 px
  // (at 720 rows; 1.5 px here) outside its radius.
  const double ghost_r = r + 1.5 / painter.px_per_m();
  EXPECT_LE(distance(robot_colour(0), f.at(painter.to_px({-2.0 - ghost_r, 1.0}))), 40) << "outline";
  // Inside the ghost the field shows through.
  const std::uint8_t* inside = f.at(painter.to_px({-2.0 - 0.5 * r, 1.0}));
  EXPECT_LE(std::min(distance(kFieldLight, inside), distance(kFieldDark, inside)), 3) << "ghost is hollow";
  // The error line to the truth is drawn in the observer's (blue) colour.
  const std::uint8_t* mid = f.at(painter.to_px({-2.0, 0.5}));
  EXPECT_GT(mid[2], mid[1]) << "error line";
}

TEST(Scene, NullBackendDrawsMoreForRicherRecordings) {
  Scenario sc;
  const auto bare_dir = fresh_dir("scene_null_bare");
  testing::RunContent bare;
  bare.estimates = bare.sensors = bare.messages = false;
  testing::write_run(bare_dir, sc, bare);
  const auto full_dir = fresh_dir("scene_null_full");
  testing::RunContent full;
  full.particles = true;
  testing::write_run(full_dir, sc, full);

  auto shapes = [&](const std::filesystem::path& dir, int focus, std::size_t* dots) {
    const Recording rec = read_recording(dir.string(), sc);
    NullBackend b(kW, kH);
    ScenePainter painter(sc, rec, b, {focus, 1.0, "run"});
    painter.draw_static();
    b.begin_frame();
    const std::size_t legend_dots = b.counts().dots;
    painter.draw_frame(1.0);  // in the bad-state third: messages in flight and lost
    if (dots) *dots = b.counts().dots - legend_dots;
    EXPECT_TRUE(b.clipped() == false);  // the panel is drawn unclipped, last
    return b.counts().total();
  };
  std::size_t dots_all = 0, dots_focus = 0;
  const std::size_t n_bare = shapes(bare_dir, -1, nullptr);
  const std::size_t n_full = shapes(full_dir, -1, &dots_all);
  const std::size_t n_focus = shapes(full_dir, 1, &dots_focus);
  EXPECT_GT(n_bare, 50u);  // field, legend, robots
  EXPECT_GT(n_full, n_bare + 50);
  EXPECT_LT(n_focus, n_full);  // detections of the focused robot only
  EXPECT_EQ(dots_all, 3u * 4u * 60u);  // every filter's latest cloud
  EXPECT_EQ(dots_focus, dots_all);     // clouds stay, faded, for the robots out of focus
}

}  // namespace
}  // namespace wmsim::render
