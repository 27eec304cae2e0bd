#include "render/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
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

// estimates.csv's header, up to the covariances these tests give.
const char* const kEstimatesHeader =
    "t,observer,object,x,y,theta,vx,vy,omega,cov_xx,cov_xy,cov_yy,cov_theta,cov_vxvx,cov_vxvy,cov_vyvy,cov_omega\n";

// truth.csv of a scene that stands still: every robot and opponent at its start, the ball at
// `ball`, at 0 and 0.99 s.
std::string standing_truth(const Scenario& sc, Vec2 ball) {
  std::string truth = "t,object,x,y,theta,vx,vy,omega\n";
  char row[256];
  for (const char* t : {"0.000000", "0.990000"}) {
    for (const auto* team : {&sc.robots.team, &sc.opponents.team}) {
      for (const RobotSpec& r : *team) {
        std::snprintf(row, sizeof row, "%s,%s,%.2f,%.2f,%.6f,0,0,0\n", t, r.name.c_str(), r.start.p.x, r.start.p.y,
                      r.start.theta);
        truth += row;
      }
    }
    std::snprintf(row, sizeof row, "%s,ball,%.2f,%.2f,0,0,0,0\n", t, ball.x, ball.y);
    truth += row;
  }
  return truth;
}

// An estimates.csv row of opponent track `id` at p reported by `observer` at t.
std::string track_row(const char* t, const std::string& observer, int id, Vec2 p) {
  char row[256];
  std::snprintf(row, sizeof row, "%s,%s,opponent:%d,%.3f,%.3f,0,0,0,0,0.01,0,0.01,,1,0,1,\n", t, observer.c_str(), id,
                p.x, p.y);
  return row;
}

int distance(Rgba a, const std::uint8_t* p) {
  return std::abs(a.r - p[0]) + std::abs(a.g - p[1]) + std::abs(a.b - p[2]);
}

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
  EXPECT_LT(up.y, centre.y);  // +y of the field points up the screen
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
  EXPECT_LT(n_focus, n_full);          // detections of the focused robot only
  EXPECT_EQ(dots_all, 3u * 4u * 60u);  // every filter's latest cloud
  EXPECT_EQ(dots_focus, dots_all);     // clouds stay, faded, for the robots out of focus
}

// Three robots standing in a row (alpha at x = -2 m, beta at 0, gamma at 2) and the ball, with
// hand-written messages; no files.
Recording inbox_recording() {
  Recording rec;
  rec.robots = {"alpha", "beta", "gamma"};
  rec.truth.resize(4);
  for (int k = 0; k < 4; ++k) {
    const Pose2 p{{-2.0 + 2.0 * k, k == 3 ? -2.0 : 0.0}, 0.0};
    rec.truth[static_cast<std::size_t>(k)].add(0.0, p);
    rec.truth[static_cast<std::size_t>(k)].add(2.0, p);
  }
  rec.t_end = 2.0;
  rec.has_messages = true;
  auto msg = [&](double sent, int from, int to, double latency) {
    const bool delivered = !std::isnan(latency);
    rec.messages.push_back({sent, from, to, replay::SentState::good, delivered, latency});
    if (delivered) rec.max_latency_s = std::max(rec.max_latency_s, latency);
  };
  const double lost = NAN;
  msg(0.00, 1, 0, 0.06);  // 0: beta to alpha, arrives 0.06
  msg(0.00, 2, 0, lost);  // 1
  msg(0.10, 1, 0, 0.40);  // 2: arrives 0.50
  msg(0.10, 2, 0, 0.08);  // 3: arrives 0.18
  msg(0.10, 0, 1, 0.50);  // 4: alpha to beta, arrives 0.60
  msg(0.20, 1, 0, 0.03);  // 5: arrives 0.23
  msg(0.20, 2, 0, lost);  // 6
  msg(0.30, 2, 0, 0.12);  // 7: arrives 0.42
  msg(0.34, 1, 2, 0.25);  // 8: beta to gamma
  index_messages(rec);
  return rec;
}

std::vector<std::size_t> messages_of(const std::vector<InboxEvent>& events) {
  std::vector<std::size_t> v;
  for (const InboxEvent& e : events) v.push_back(e.message);
  return v;
}

TEST(SceneInbox, ListsTheMessagesInFlightToTheRobotAndTheLatestArrivals) {
  const Recording rec = inbox_recording();
  std::vector<std::size_t> waiting;
  std::vector<InboxEvent> done;
  inbox_at(rec, 0, 0.36, 10, 10.0, &waiting, &done);
  EXPECT_EQ(waiting, (std::vector<std::size_t>{2, 7}));
  // Latest first; a lost message counts at its sent time.
  EXPECT_EQ(messages_of(done), (std::vector<std::size_t>{5, 6, 3, 0, 1}));
  EXPECT_DOUBLE_EQ(done[0].t, 0.20 + 0.03);
  EXPECT_DOUBLE_EQ(done[1].t, 0.20);
  inbox_at(rec, 0, 0.36, 3, 10.0, &waiting, &done);
  EXPECT_EQ(messages_of(done), (std::vector<std::size_t>{5, 6, 3}));
  inbox_at(rec, 0, 0.36, 10, 0.16, &waiting, &done);  // back to 0.20 s
  EXPECT_EQ(messages_of(done), (std::vector<std::size_t>{5, 6}));
  // At the moment it arrives, a message is no longer waited for and heads the list.
  inbox_at(rec, 0, 0.30 + 0.12, 10, 10.0, &waiting, &done);
  EXPECT_EQ(waiting, (std::vector<std::size_t>{2}));
  EXPECT_EQ(done.front().message, 7u);
  // Beta waits for alpha's message only; gamma for beta's from 0.34 s on.
  inbox_at(rec, 1, 0.36, 10, 10.0, &waiting, &done);
  EXPECT_EQ(waiting, (std::vector<std::size_t>{4}));
  EXPECT_TRUE(done.empty());
  inbox_at(rec, 2, 0.33, 10, 10.0, &waiting, &done);
  EXPECT_TRUE(waiting.empty());
  inbox_at(rec, 2, 0.34, 10, 10.0, &waiting, &done);
  EXPECT_EQ(waiting, (std::vector<std::size_t>{8}));
  // Before anything was sent, and with no messages recorded.
  inbox_at(rec, 0, -1.0, 10, 10.0, &waiting, &done);
  EXPECT_TRUE(waiting.empty() && done.empty());
  Recording none = inbox_recording();
  none.has_messages = false;
  inbox_at(none, 0, 0.36, 10, 10.0, &waiting, &done);
  EXPECT_TRUE(waiting.empty() && done.empty());
}

TEST(SceneInbox, MatchesTheDefinitionOnARandomTraffic) {
  // 3000 messages over 30 s among four robots, a fifth of them lost; deterministic.
  Recording rec;
  rec.robots = {"a", "b", "c", "d"};
  rec.has_messages = true;
  std::mt19937 g(7);
  auto unit = [&g] { return static_cast<double>(g()) / 4294967296.0; };
  for (int k = 0; k < 3000; ++k) {
    const int from = static_cast<int>(g() % 4), to = (from + 1 + static_cast<int>(g() % 3)) % 4;
    const bool delivered = unit() > 0.2;
    const double latency = delivered ? 0.8 * unit() * unit() : NAN;
    rec.messages.push_back({0.01 * k, from, to, replay::SentState::good, delivered, latency});
    if (delivered) rec.max_latency_s = std::max(rec.max_latency_s, latency);
  }
  index_messages(rec);
  std::vector<std::size_t> waiting, want_waiting;
  std::vector<InboxEvent> done, want_done;
  for (int q = 0; q < 400; ++q) {
    const double t = 31.0 * unit();
    const int robot = q % 4;
    const std::size_t max_done = 1 + static_cast<std::size_t>(q % 7);
    const double lookback = q % 3 == 0 ? 0.5 : 10.0;
    inbox_at(rec, robot, t, max_done, lookback, &waiting, &done);
    want_waiting.clear();
    want_done.clear();
    for (std::size_t i = 0; i < rec.messages.size(); ++i) {
      const MessageRow& m = rec.messages[i];
      if (m.receiver != robot || m.sent_t > t) continue;
      const double e = m.delivered ? m.sent_t + m.latency_s : m.sent_t;
      if (m.delivered && t < e)
        want_waiting.push_back(i);
      else if (e >= t - lookback)
        want_done.push_back({i, e});
    }
    std::sort(want_done.begin(), want_done.end(),
              [](const InboxEvent& a, const InboxEvent& b) { return a.t != b.t ? a.t > b.t : a.message > b.message; });
    if (want_done.size() > max_done) want_done.resize(max_done);
    ASSERT_EQ(waiting, want_waiting) << "t " << t << " robot " << robot;
    ASSERT_EQ(messages_of(done), messages_of(want_done)) << "t " << t << " robot " << robot;
  }
}

// The texts of `want` appear in `texts` in this order (others may come between).
void expect_in_order(const std::vector<std::string>& texts, const std::vector<std::string>& want) {
  std::size_t k = 0;
  for (const std::string& s : texts)
    if (k < want.size() && s == want[k]) ++k;
  EXPECT_EQ(k, want.size()) << "missing from the frame's texts: \"" << (k < want.size() ? want[k] : "") << "\"";
}

TEST(SceneInbox, TheFocusPanelListsWaitingArrivedAndLostMessages) {
  const Recording rec = inbox_recording();
  Scenario sc;
  NullBackend b(1280, 720);
  ScenePainter painter(sc, rec, b, {0, 1.0, "run"});
  painter.draw_static();
  painter.draw_frame(0.36);
  const std::vector<std::string>& texts = b.frame_texts();
  // On the field: the age so far of both messages alpha waits for, the oldest first.
  expect_in_order(texts, {"260 ms", "60 ms", "MESSAGES TO alpha", "2 in flight  \xC2\xB7  oldest 260 ms"});
  // The panel's rows: sender, sent time, latency or lost; the latest four first.
  expect_in_order(texts, {"MESSAGES TO alpha", "beta", "0.20", "30 ms", "gamma", "0.20", "lost", "gamma", "0.10",
                          "80 ms", "beta", "0.00", "60 ms"});
  EXPECT_EQ(std::count(texts.begin(), texts.end(), std::string("lost")), 1);
  // Without a focus there is no inbox.
  NullBackend all(1280, 720);
  ScenePainter all_painter(sc, rec, all, {-1, 1.0, "run"});
  all_painter.draw_static();
  all_painter.draw_frame(0.36);
  EXPECT_EQ(std::count(all.frame_texts().begin(), all.frame_texts().end(), std::string("MESSAGES TO alpha")), 0);
  EXPECT_EQ(std::count(all.frame_texts().begin(), all.frame_texts().end(), std::string("260 ms")), 0);
  // Beta at the same time: alpha's message on its way, nothing arrived yet.
  NullBackend beta(1280, 720);
  ScenePainter beta_painter(sc, rec, beta, {1, 1.0, "run"});
  beta_painter.draw_static();
  beta_painter.draw_frame(0.36);
  expect_in_order(beta.frame_texts(),
                  {"260 ms", "MESSAGES TO beta", "1 in flight  \xC2\xB7  oldest 260 ms", "none received yet"});
}

TEST(Scene, EveryCovarianceDrawsAnEllipseEvenASingularOne) {
  Recording rec = inbox_recording();
  rec.has_messages = false;
  rec.has_estimates = rec.has_covariances = true;
  rec.estimates.assign(12, {});
  rec.covariances.assign(12, {});
  auto polygons = [&](std::vector<CovarianceTrack::Sample> covs) {
    // Alpha's estimate of the ball, 1 m off, with the given covariances.
    Recording r = rec;
    r.estimates[3] = {};
    r.estimates[3].add(0.0, {{1.0, -1.0}, 0.0});
    r.estimates[3].add(2.0, {{1.0, -1.0}, 0.0});
    for (const auto& c : covs) r.covariances[3].add(c);
    Scenario sc;
    NullBackend b(1280, 720);
    ScenePainter painter(sc, r, b, {});
    painter.draw_static();
    b.begin_frame();
    const std::size_t before = b.counts().polygons;
    painter.draw_frame(1.0);
    return b.counts().polygons - before;
  };
  const std::size_t none = polygons({});
  EXPECT_EQ(polygons({{1.0, 0.04, 0.0, 0.04}}), none + 1);
  // xx yy = xy^2: the smaller eigenvalue comes out -7e-18.
  EXPECT_EQ(polygons({{1.0, 0.09, 0.03, 0.01}}), none + 1);
  // Not a covariance: nothing.
  EXPECT_EQ(polygons({{1.0, -0.04, 0.0, 0.04}}), none);
  EXPECT_EQ(polygons({{1.0, NAN, 0.0, 0.04}}), none);
}

// Three against three, standing still (still_run and three opponents), with opponent tracks:
// alpha tracks opp1 (#4) and opp2 (#9), beta opp1 (#2), gamma a track 1.3 m from opp3 (#5), so
// that no track comes within 1 m of opp3.
Scenario match_scenario() {
  Scenario sc;
  sc.opponents.team = {{"opp1", {{3.0, 0.5}, kPi}}, {"opp2", {{-2.0, 2.2}, 0.0}}, {"opp3", {{-2.5, -2.0}, kPi / 2}}};
  sc.sensors.vision.range = 0.5;  // keeps the range circles clear of the opponents
  return sc;
}

std::filesystem::path match_run(const std::string& name, bool estimates = true) {
  const auto d = still_run(name);
  std::string truth = testing::read_text(d / "truth.csv");
  for (const char* t : {"0.000000", "0.990000"}) {
    truth += std::string(t) + ",opp1,3.0,0.5,3.141593,0,0,0\n";
    truth += std::string(t) + ",opp2,-2.0,2.2,0.0,0,0,0\n";
    truth += std::string(t) + ",opp3,-2.5,-2.0,1.570796,0,0,0\n";
  }
  write_text(d / "truth.csv", truth);
  if (!estimates) return d;
  std::string e = kEstimatesHeader;
  for (const char* t : {"0.480000", "0.510000"}) {
    const std::string row = std::string(t) + ",";
    e += row + "alpha,self,-2.0,0.0,0.0,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n";
    e += row + "alpha,opponent:4,3.05,0.45,0,0.2,0,0,0.04,0,0.04,,1,0,1,\n";
    e += row + "alpha,opponent:9,-2.0,2.2,0,0,0,0,0.02,0,0.02,,1,0,1,\n";
    e += row + "beta,self,1.0,1.5,-1.570796,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n";
    e += row + "beta,opponent:2,3.0,0.6,0,0,0,0,0.03,0,0.03,,1,0,1,\n";
    e += row + "gamma,self,1.0,-1.5,1.570796,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n";
    e += row + "gamma,opponent:5,-2.5,-0.7,0,0,0,0,0.02,0,0.02,,1,0,1,\n";
  }
  write_text(d / "estimates.csv", e);
  return d;
}

// The smallest colour distance to `c` within `radius` px of p.
int nearest(const Rendered& f, Px p, Rgba c, int radius = 2) {
  int best = 1 << 20;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) best = std::min(best, distance(c, f.at({p.x + dx, p.y + dy})));
  return best;
}

TEST(SceneOpponents, OpponentsInTheirColourAndARedRingWhereNoTrackIsNear) {
  const auto d = match_run("scene_opponents");
  const Scenario sc = match_scenario();
  const Recording rec = read_recording(d.string(), sc);
  // How many of the 12 dashes of an untracked ring round an opponent show red in their middle.
  auto red_dashes = [&](const ScenePainter& painter, const Rendered& f, Vec2 centre) {
    const Px c = painter.to_px(centre);
    const double ring = sc.opponents.radius * painter.px_per_m() + 7.0 * kH / 720.0;
    int red = 0;
    for (int i = 0; i < 12; ++i) {
      const double a = (i + 0.3) * 2.0 * kPi / 12.0;
      const Px p{static_cast<float>(c.x + ring * std::cos(a)), static_cast<float>(c.y - ring * std::sin(a))};
      if (nearest(f, p, kLostColour, 1) <= 40) ++red;
    }
    return red;
  };
  for (const int focus : {-1, 1}) {
    OsmesaBackend b(kW, kH);
    ScenePainter painter(sc, rec, b, {focus, 1.0, "match"});
    painter.draw_static();
    painter.draw_frame(0.5);
    Rendered f;
    b.read_rgb(f.rgb);
    const double r = sc.opponents.radius;
    // The bodies, behind their centres (the heading line runs forwards).
    EXPECT_LE(distance(kOpponentColour, f.at(painter.to_px({3.0 + 0.4 * r, 0.5}))), 6) << "opp1, heading -x";
    EXPECT_LE(distance(kOpponentColour, f.at(painter.to_px({-2.0 - 0.4 * r, 2.2}))), 6) << "opp2, heading +x";
    EXPECT_LE(distance(kOpponentColour, f.at(painter.to_px({-2.5, -2.0 - 0.4 * r}))), 6) << "opp3, heading +y";
    // opp3 has no track within 1 m; opp1 has; opp2 has alpha's only.
    EXPECT_GE(red_dashes(painter, f, {-2.5, -2.0}), 10) << "opp3 untracked, focus " << focus;
    EXPECT_EQ(red_dashes(painter, f, {3.0, 0.5}), 0) << "opp1 tracked, focus " << focus;
    if (focus < 0)
      EXPECT_EQ(red_dashes(painter, f, {-2.0, 2.2}), 0) << "opp2 tracked by alpha";
    else
      EXPECT_GE(red_dashes(painter, f, {-2.0, 2.2}), 10) << "opp2 untracked by beta";
  }
}

TEST(SceneOpponents, TracksAreLabelledByIdAndTheFocusShowsOnlyItsOwn) {
  const auto d = match_run("scene_tracks");
  const Scenario sc = match_scenario();
  const Recording rec = read_recording(d.string(), sc);
  auto texts_at = [&](int focus, double t) {
    NullBackend b(1280, 720);
    ScenePainter painter(sc, rec, b, {focus, 1.0, "match"});
    painter.draw_static();
    painter.draw_frame(t);
    return b.frame_texts();
  };
  // Labels on the field are drawn twice, their shadow and then themselves.
  auto count = [](const std::vector<std::string>& texts, const char* s) {
    return std::count(texts.begin(), texts.end(), std::string(s)) / 2;
  };
  const auto all = texts_at(-1, 0.52);
  for (const char* id : {"#4", "#9", "#2", "#5"}) EXPECT_EQ(count(all, id), 1) << id;
  EXPECT_EQ(count(all, "untracked"), 1);
  for (const char* name : {"opp1", "opp2", "opp3"}) EXPECT_EQ(count(all, name), 1) << name;
  // The panel's tracks column: how many of the three opponents each robot tracks.
  expect_in_order(all, {"tracks", "alpha", "2 / 3", "beta", "1 / 3", "gamma", "1 / 3"});
  const auto beta = texts_at(1, 0.52);
  EXPECT_EQ(count(beta, "#2"), 1);
  for (const char* id : {"#4", "#9", "#5"}) EXPECT_EQ(count(beta, id), 0) << id;
  EXPECT_EQ(count(beta, "untracked"), 2);
  // Tracks are shown up to two periods after their report, then not: all three untracked.
  const auto late = texts_at(-1, 0.51 + 2.5 * sc.period);
  EXPECT_EQ(count(late, "#4"), 0);
  EXPECT_EQ(count(late, "untracked"), 3);
  expect_in_order(late, {"tracks", "alpha", "\xE2\x80\x93"});
  // Without estimates nothing is tracked, and nothing is marked untracked.
  const auto bare_dir = match_run("scene_tracks_bare", false);
  const Recording bare = read_recording(bare_dir.string(), sc);
  NullBackend b(1280, 720);
  ScenePainter painter(sc, bare, b, {-1, 1.0, "match"});
  painter.draw_static();
  painter.draw_frame(0.5);
  EXPECT_EQ(count(b.frame_texts(), "untracked"), 0);
  EXPECT_EQ(count(b.frame_texts(), "opp3"), 1);
}

// Eleven a side, every robot tracking every opponent: the track ids that have no room are left
// out instead of drawn over each other, and the panel lists the robots that fit, the focus robot
// among them, and how many more there are.
TEST(SceneTeams, ElevenASideKeepsItsLabelsApartAndItsPanelInItsRoom) {
  const auto d = fresh_dir("scene_eleven");
  Scenario sc;
  sc.robots.team.clear();
  sc.opponents.team.clear();
  std::string est = kEstimatesHeader;
  char row[256];
  for (int i = 0; i < 11; ++i) {
    const Vec2 r{-4.0 + 1.2 * (i % 3), -2.5 + 0.5 * i}, o{0.5 + 1.5 * (i % 3), -2.5 + 0.5 * i};
    sc.robots.team.push_back({"r" + std::to_string(i + 1), {r, 0.0}});
    sc.opponents.team.push_back({"o" + std::to_string(i + 1), {o, kPi}});
  }
  const std::string truth = standing_truth(sc, {0.0, 0.0});
  for (const char* t : {"0.480000", "0.510000"}) {
    for (int i = 0; i < 11; ++i) {
      const RobotSpec& r = sc.robots.team[static_cast<std::size_t>(i)];
      std::snprintf(row, sizeof row, "%s,%s,self,%.2f,%.2f,0,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n", t, r.name.c_str(),
                    r.start.p.x, r.start.p.y);
      est += row;
      for (int k = 0; k < 11; ++k) {
        const Vec2 o = sc.opponents.team[static_cast<std::size_t>(k)].start.p;
        est += track_row(t, r.name, 100 * i + k, {o.x + 0.01 * i, o.y});
      }
    }
  }
  write_text(d / "truth.csv", truth);
  write_text(d / "estimates.csv", est);
  const Recording rec = read_recording(d.string(), sc);
  auto frame = [&](int focus, NullBackend& b) {
    ScenePainter painter(sc, rec, b, {focus, 1.0, "eleven"});
    painter.draw_static();
    painter.draw_frame(0.5);
  };
  NullBackend all(1280, 720);
  frame(-1, all);
  // Track ids are drawn twice, a shadow and then the label: the labels are every second.
  std::vector<NullBackend::TextBox> ids;
  for (std::size_t i = 0, seen = 0; i < all.frame_texts().size(); ++i) {
    if (all.frame_texts()[i].rfind('#', 0) != 0) continue;
    if (seen++ % 2 == 1) ids.push_back(all.frame_text_boxes()[i]);
  }
  EXPECT_GE(ids.size(), 11u) << "at least one id beside each opponent";
  EXPECT_LT(ids.size(), 121u) << "121 tracks cannot all be labelled beside 11 opponents";
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b) {
      const bool overlap =
          ids[a].x0 < ids[b].x1 && ids[b].x0 < ids[a].x1 && ids[a].y0 < ids[b].y1 && ids[b].y0 < ids[a].y1;
      EXPECT_FALSE(overlap) << "labels " << a << " and " << b << " overlap";
    }
  auto count = [](const std::vector<std::string>& texts, const char* s) {
    return std::count(texts.begin(), texts.end(), std::string(s));
  };
  EXPECT_EQ(count(all.frame_texts(), "+ 4 more robots"), 1);
  // Every text of the panel ends inside the frame (long counts and lines are set smaller).
  for (std::size_t i = 0; i < all.frame_text_boxes().size(); ++i) {
    const NullBackend::TextBox& box = all.frame_text_boxes()[i];
    if (box.x0 >= 0.7f * 1280.0f) {
      EXPECT_LE(box.x1, 1280.0f) << "'" << all.frame_texts()[i] << "' runs out";
    }
  }
  // With the focus on r10 its row replaces r7's.
  NullBackend focus(1280, 720);
  frame(9, focus);
  EXPECT_EQ(count(focus.frame_texts(), "+ 4 more robots"), 1);
  EXPECT_EQ(count(focus.frame_texts(), "r10"), count(all.frame_texts(), "r10") + 1);
  EXPECT_EQ(count(focus.frame_texts(), "r7"), count(all.frame_texts(), "r7") - 1);
}

// A long run name and five-digit counts stay inside the frame: set smaller, then cut.
TEST(SceneTeams, PanelTextThatWouldRunPastTheEdgeIsSetSmallerOrCut) {
  Scenario sc;
  const auto d = fresh_dir("scene_long_text");
  testing::RunContent content;
  content.messages = false;
  testing::write_run(d, sc, content);
  std::string messages = "sent_t,sender,receiver,network_state,delivered,latency\n";
  char row[128];
  for (int i = 0; i < 12000; ++i) {
    std::snprintf(row, sizeof row, "%.6f,%s,%s,bad,0,\n", 0.3 + 0.6 * i / 12000.0,
                  sc.robots.team[static_cast<std::size_t>(i % 3)].name.c_str(),
                  sc.robots.team[static_cast<std::size_t>((i + 1) % 3)].name.c_str());
    messages += row;
  }
  write_text(d / "messages.csv", messages);
  const Recording rec = read_recording(d.string(), sc);
  const std::string title(150, 'x');
  NullBackend b(1280, 720);
  ScenePainter painter(sc, rec, b, {-1, 1.0, title});
  painter.draw_static();
  const std::vector<std::string> static_texts = b.static_texts();
  const std::vector<NullBackend::TextBox> static_boxes = b.static_text_boxes();
  painter.draw_frame(1.0);
  std::vector<std::string> texts = static_texts;
  std::vector<NullBackend::TextBox> boxes = static_boxes;
  texts.insert(texts.end(), b.frame_texts().begin(), b.frame_texts().end());
  boxes.insert(boxes.end(), b.frame_text_boxes().begin(), b.frame_text_boxes().end());
  bool cut_title = false, counts = false;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (boxes[i].x0 >= 0.7f * 1280.0f) {
      EXPECT_LE(boxes[i].x1, 1280.0f) << "'" << texts[i] << "' runs out";
    }
    cut_title = cut_title || (texts[i].size() > 10 && texts[i].rfind("xxxxxxxxxx", 0) == 0 &&
                              texts[i].size() < title.size() && texts[i].substr(texts[i].size() - 3) == "\xE2\x80\xA6");
    counts = counts || texts[i] == "0 in flight  \xC2\xB7  12000 lost in the last second";
  }
  EXPECT_TRUE(cut_title) << "the title is cut with an ellipsis";
  EXPECT_TRUE(counts) << "the counts are drawn whole";
}

// Past kCrowdedTeam robots the view of all of them draws each robot's own estimate, not n^2 ghosts
// and n (n - 1) message lanes; a focus adds that robot's world model and its own messages only.
TEST(SceneTeams, ACrowdShowsItsOwnEstimatesAndAFocusOneWorldModel) {
  struct Drawn {
    std::size_t shapes = 0;          ///< circles and lines of the frame
    std::vector<std::string> texts;  ///< of the static layer and the frame
  };
  auto frame = [](int team, int focus) {
    Scenario sc;
    sc.robots.team.clear();
    for (int i = 0; i < team; ++i) sc.robots.team.push_back({"r" + std::to_string(i + 1), {}});  // write_run moves them
    const auto d = fresh_dir("scene_crowd_" + std::to_string(team));
    testing::write_run(d, sc, {});
    const Recording rec = read_recording(d.string(), sc);
    NullBackend b(1280, 720);
    ScenePainter painter(sc, rec, b, {focus, 1.0, "crowd"});
    painter.draw_static();
    Drawn out;
    out.texts = b.static_texts();
    b.begin_frame();
    painter.draw_frame(1.0);  // messages in flight and lost
    out.shapes = b.counts().circles + b.counts().lines;
    out.texts.insert(out.texts.end(), b.frame_texts().begin(), b.frame_texts().end());
    return out;
  };
  const int n = 2 * static_cast<int>(ScenePainter::kCrowdedTeam);
  const Drawn whole = frame(static_cast<int>(ScenePainter::kCrowdedTeam), -1);
  const Drawn crowd = frame(n, -1), crowd2 = frame(2 * n, -1);
  const Drawn focus = frame(n, 3);
  // The view of all robots draws a few shapes per robot however large the crowd; a team in full
  // draws every robot's estimates of the others and the lanes between them.
  const std::size_t k = ScenePainter::kCrowdedTeam;
  EXPECT_LT(crowd.shapes, 12u * static_cast<std::size_t>(n)) << "a body, its shadow, its own estimate and its error";
  EXPECT_LT(crowd2.shapes, 12u * static_cast<std::size_t>(2 * n));
  EXPECT_GT(whole.shapes / k, 10u * (crowd.shapes / static_cast<std::size_t>(n)));
  // A focus adds one world model and its messages: less than a team half the size draws in full.
  EXPECT_GT(focus.shapes, crowd.shapes);
  EXPECT_LT(focus.shapes, whole.shapes);
  auto has = [](const Drawn& d, const std::string& s) {
    return std::find(d.texts.begin(), d.texts.end(), s) != d.texts.end();
  };
  EXPECT_TRUE(has(crowd, std::to_string(n) + " robots: own estimates (--focus: one in full)"));
  EXPECT_TRUE(has(focus, std::to_string(n) + " robots: the others' own estimates only"));
  EXPECT_FALSE(has(whole, std::to_string(k) + " robots: own estimates (--focus: one in full)"));
  // The legend leaves out what is not drawn.
  EXPECT_FALSE(has(crowd, "estimate of a teammate / ball"));
  EXPECT_TRUE(has(focus, "estimate of a teammate / ball"));
  EXPECT_TRUE(has(whole, "estimate of a teammate / ball"));
}

// Where there is room every id is drawn, however many tracks there are: 80 opponents on a grid,
// each tracked by one robot.
TEST(SceneTeams, EveryTrackIdWithRoomIsDrawnEvenPastSixtyFour) {
  const auto d = fresh_dir("scene_many_tracks");
  Scenario sc;
  sc.opponents.team.clear();
  sc.sensors.vision.range = 0.3;
  for (int k = 0; k < 80; ++k)
    sc.opponents.team.push_back({"o" + std::to_string(k + 1), {{-4.0 + 0.8 * (k % 10), -2.8 + 0.8 * (k / 10)}, 0.0}});
  const std::string truth = standing_truth(sc, {4.4, 2.9});
  std::string est = kEstimatesHeader;
  for (const char* t : {"0.480000", "0.510000"}) {
    for (int k = 0; k < 80; ++k)
      est += track_row(t, sc.robots.team[static_cast<std::size_t>(k % 3)].name, k,
                       sc.opponents.team[static_cast<std::size_t>(k)].start.p);
  }
  write_text(d / "truth.csv", truth);
  write_text(d / "estimates.csv", est);
  const Recording rec = read_recording(d.string(), sc);
  NullBackend b(1280, 720);
  ScenePainter painter(sc, rec, b, {-1, 1.0, "many"});
  painter.draw_static();
  painter.draw_frame(0.5);
  const auto& texts = b.frame_texts();
  const auto ids = std::count_if(texts.begin(), texts.end(), [](const std::string& x) { return x.rfind('#', 0) == 0; });
  EXPECT_EQ(ids, 2 * 80) << "every id and its shadow";
}

TEST(SceneOpponents, EachTrackIsADiamondAndAnEllipse) {
  // Per track: its diamond twice (underlay and colour) and its 2-sigma ellipse.
  const auto d = match_run("scene_track_shapes");
  const Scenario sc = match_scenario();
  const Recording rec = read_recording(d.string(), sc);
  const auto bare_dir = match_run("scene_track_shapes_bare", false);
  const Recording bare = read_recording(bare_dir.string(), sc);
  auto polygons = [&](const Recording& r, int focus) {
    NullBackend b(1280, 720);
    ScenePainter painter(sc, r, b, {focus, 1.0, "match"});
    painter.draw_static();
    b.begin_frame();
    const std::size_t before = b.counts().polygons;
    painter.draw_frame(0.5);
    return b.counts().polygons - before;
  };
  // Estimates add the self ghosts' ellipses (3) and the tracks (4 tracks, 3 polylines each).
  EXPECT_EQ(polygons(rec, -1), polygons(bare, -1) + 3 + 4 * 3);
  // With the focus on beta: the three self ellipses, beta's one track.
  EXPECT_EQ(polygons(rec, 1), polygons(bare, 1) + 3 + 1 * 3);
}

}  // namespace
}  // namespace wmsim::render
