#include "render/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace wmsim::render {
namespace {

constexpr Rgba kPanel{30, 35, 41, 255};
constexpr Rgba kPanelEdge{52, 58, 66, 255};
constexpr Rgba kLine{236, 240, 236, 255};
constexpr Rgba kWall{150, 156, 162, 255};
constexpr Rgba kLandmark{255, 224, 96, 255};
constexpr Rgba kInk{12, 14, 16, 255};
constexpr Rgba kText{232, 236, 240, 255};
constexpr Rgba kMuted{150, 158, 168, 255};
constexpr Rgba kGood{92, 204, 110, 255};
constexpr Rgba kVision{255, 255, 255, 255};

constexpr double kWallThickness = 0.06;       // m, drawn outside the walls' inner faces
constexpr double kLostShowS = 0.3;            // s a lost message stays drawn, fading
constexpr double kLostWindowS = 1.0;          // s over which the panel counts lost messages
constexpr float kOthersAlpha = 0.35f;         // messages not to the focus robot, when there is one
constexpr Rgba kWaiting{255, 255, 255, 255};  // a message the focus robot is waiting for

// Whether dark ink reads better than white on this colour.
bool is_light(Rgba c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b > 150.0; }

Px px_add(Px a, Px b) { return {a.x + b.x, a.y + b.y}; }

}  // namespace

ScenePainter::ScenePainter(const Scenario& scenario, const Recording& recording, RenderBackend& backend,
                           SceneOptions options)
    : scenario_(scenario), rec_(recording), out_(backend), options_(std::move(options)) {
  const double w = backend.width(), h = backend.height();
  ui_ = static_cast<float>(h / 720.0);
  text_ui_ = std::max(ui_, 0.8f);
  const double margin = 0.025 * h;
  // The panel takes a quarter of the width, but no less than its text needs.
  const double panel_w = std::round(std::min(std::max(0.24 * w, 300.0 * text_ui_), 0.45 * w));
  panel_x_ = static_cast<float>(w - panel_w);
  const double hx = scenario.field.wall_half_x() + kWallThickness, hy = scenario.field.wall_half_y() + kWallThickness;
  const double avail_w = std::max(w - panel_w - 2.0 * margin, 1.0), avail_h = std::max(h - 2.0 * margin, 1.0);
  scale_ = std::min(avail_w / (2.0 * hx), avail_h / (2.0 * hy));
  origin_x_ = margin + 0.5 * avail_w;
  origin_y_ = 0.5 * h;
  const std::size_t n = rec_.robots.size();
  dots_.reserve(4096);
  in_flight_.assign(n * n, 0);
  lost_age_.assign(n * n, 0.0);
  waiting_.reserve(256);
  done_.reserve(kInboxRows);
}

bool ScenePainter::true_pose(double t, int object, Pose2* pose) const {
  // Truth covers the whole run; the nearest sample stands in at its ends.
  return rec_.truth[object].at(t, INFINITY, pose);
}

void ScenePainter::label(Px baseline, const char* s, float size_px, Rgba colour, TextAlign align) {
  if (align != TextAlign::left || baseline.x < panel_x_) {
    out_.text(baseline, s, size_px, colour, align);
    return;
  }
  // Down to 70 % of its size (the faces come in whole sizes, so the width is measured again after
  // each step), then cut at a character with an ellipsis.
  const float room = static_cast<float>(out_.width()) - ts(12.0f) - baseline.x, floor = 0.7f * size_px;
  std::string_view text(s);
  float w = out_.text_width(text, size_px);
  for (int k = 0; k < 8 && w > room && size_px > floor; ++k) {
    size_px = std::max(floor, std::min(size_px * room / w, size_px - 0.5f));
    w = out_.text_width(text, size_px);
  }
  if (w <= room) {
    out_.text(baseline, text, size_px, colour, align);
    return;
  }
  static constexpr std::string_view kEllipsis = "\xE2\x80\xA6";
  const float ellipsis = out_.text_width(kEllipsis, size_px);
  std::size_t keep = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t next = i + 1;  // past the whole UTF-8 sequence of the character at i
    while (next < text.size() && (static_cast<unsigned char>(text[next]) & 0xC0) == 0x80) ++next;
    if (out_.text_width(text.substr(0, next), size_px) + ellipsis > room) break;
    keep = i = next;
  }
  cut_.assign(text.substr(0, keep));
  cut_ += kEllipsis;
  out_.text(baseline, cut_, size_px, colour, align);
}

void ScenePainter::dashed_line(Px a, Px b, float dash_px, float gap_px, float width_px, Rgba colour) {
  const float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  if (!(len > 0.5f)) return;
  const float ux = dx / len, uy = dy / len;
  for (float s = 0.0f; s < len; s += dash_px + gap_px) {
    const float e = std::min(s + dash_px, len);
    out_.line({a.x + ux * s, a.y + uy * s}, {a.x + ux * e, a.y + uy * e}, width_px, colour);
  }
}

void ScenePainter::dashed_circle(Px c, float radius_px, int dashes, float phase, float width_px, Rgba colour) {
  const float step = static_cast<float>(2.0 * kPi) / static_cast<float>(dashes);
  for (int i = 0; i < dashes; ++i) {
    const float a0 = step * (static_cast<float>(i) + phase);
    out_.stroke_arc(c, radius_px, a0, a0 + 0.6f * step, width_px, colour);
  }
}

void ScenePainter::draw_field() {
  const FieldParams& f = scenario_.field;
  const double hl = 0.5 * f.length, hw = 0.5 * f.width;
  auto rect = [&](double x0, double y0, double x1, double y1, Rgba c) {
    const Px p[4] = {to_px({x0, y0}), to_px({x1, y0}), to_px({x1, y1}), to_px({x0, y1})};
    out_.fill_polygon(p, c);
  };
  // Surround out to the walls, then the field with mown stripes 1 m wide (drawn over one dark
  // base so that stripe edges never let the surround show through).
  rect(-f.wall_half_x(), -f.wall_half_y(), f.wall_half_x(), f.wall_half_y(), kSurround);
  rect(-hl, -hw, hl, hw, kFieldDark);
  const int stripes = std::max(1, static_cast<int>(std::lround(f.length)));
  const double sw = f.length / stripes;
  for (int i = 0; i < stripes; i += 2) rect(-hl + i * sw, -hw, -hl + (i + 1) * sw, hw, kFieldLight);

  // Lines (docs/thesis.md §1): outer lines, halfway line, centre circle r = 1 m, penalty areas 1 m x 4 m.
  const float lw = static_cast<float>(std::clamp(0.03 * scale_, 1.5, 6.0));
  const Px outer[4] = {to_px({-hl, -hw}), to_px({hl, -hw}), to_px({hl, hw}), to_px({-hl, hw})};
  out_.stroke_polyline(outer, true, lw, kLine);
  out_.line(to_px({0.0, -hw}), to_px({0.0, hw}), lw, kLine);
  out_.stroke_circle(to_px({0.0, 0.0}), static_cast<float>(std::min(1.0, hw) * scale_), lw, kLine);
  out_.fill_circle(to_px({0.0, 0.0}), 1.2f * lw, kLine);
  const double depth = std::min(1.0, hl), half_width = std::min(2.0, hw);
  for (const double side : {-1.0, 1.0}) {
    const double x_goal = side * hl, x_in = side * (hl - depth);
    const Px area[4] = {to_px({x_goal, -half_width}), to_px({x_in, -half_width}), to_px({x_in, half_width}),
                        to_px({x_goal, half_width})};
    out_.stroke_polyline(area, false, lw, kLine);
  }

  // Landmarks: small diamonds.
  const float lm = std::max(3.5f, u(5.0f));
  for (const Vec2& p : scenario_.sensors.vision.landmarks) {
    const Px c = to_px(p);
    const Px outline[4] = {
        {c.x, c.y - lm - 1.5f}, {c.x + lm + 1.5f, c.y}, {c.x, c.y + lm + 1.5f}, {c.x - lm - 1.5f, c.y}};
    const Px inside[4] = {{c.x, c.y - lm}, {c.x + lm, c.y}, {c.x, c.y + lm}, {c.x - lm, c.y}};
    out_.fill_polygon(outline, kInk.faded(0.8));
    out_.fill_polygon(inside, kLandmark);
  }
}

void ScenePainter::draw_walls() {
  const FieldParams& f = scenario_.field;
  // Walls: a band just outside the surround.
  const double t = kWallThickness;
  const float wall_px = static_cast<float>(std::max(t * scale_, 2.0));
  const double wx = f.wall_half_x() + 0.5 * wall_px / scale_, wy = f.wall_half_y() + 0.5 * wall_px / scale_;
  const Px walls[4] = {to_px({-wx, -wy}), to_px({wx, -wy}), to_px({wx, wy}), to_px({-wx, wy})};
  out_.stroke_polyline(walls, true, wall_px, kWall);
}

void ScenePainter::draw_legend(float x, float y_top, float y_bottom) {
  float row = ts(21.0f);
  const float fs = ts(13.0f), icon = ts(9.0f);
  const float tx = x + ts(28.0f);
  struct Item {
    int kind;
    int robot;
    const char* text;
  };
  // Robots and the ball first, then what each mark means.
  std::vector<Item> items;
  // A team of more than four is one row: each robot's colour is beside its name in the table.
  const int n = static_cast<int>(rec_.robots.size());
  if (n <= 4) {
    for (int i = 0; i < n; ++i) items.push_back({0, i, rec_.robots[i].c_str()});
  } else {
    items.push_back({14, 0, "robots, each in its own colour"});
  }
  items.push_back({1, 0, "ball"});
  if (!rec_.opponents.empty()) items.push_back({11, 0, "opponents"});
  items.push_back({2, 0, "landmark"});
  // A crowd without a focus shows the robots' own estimates only (crowded()).
  const bool whole = !crowded() || options_.focus >= 0;
  items.push_back({3, 0, "own pose estimate"});
  if (whole) items.push_back({4, 0, "estimate of a teammate / ball"});
  items.push_back({5, 0, "estimate error (to truth)"});
  if (rec_.has_opponent_tracks && whole) items.push_back({12, 0, "opponent track #id, velocity"});
  // "1 m" for the default cut-off (evaluation.gospa.cutoff).
  char untracked[64];
  std::snprintf(untracked, sizeof untracked, "opponent with no track within %g m", scenario_.evaluation.gospa.cutoff);
  if (shows_tracks()) items.push_back({13, 0, untracked});
  if (rec_.has_particles) items.push_back({6, 0, "particles"});
  if (whole) {
    items.push_back({7, 0, "vision range, detections"});
    items.push_back({8, 0, "message in flight"});
    items.push_back({9, 0, "message lost"});
  }
  if (options_.focus >= 0 && rec_.has_messages) items.push_back({10, 0, "message to the focus, age so far"});
  // Rows close up to 17 px (at 720 rows) to fit; then what still does not fit below the panel's
  // live part is left out, explanations first.
  while (!items.empty()) {
    const float fit = (y_bottom - ts(40.0f) - y_top) / static_cast<float>(items.size());
    if (fit >= ts(17.0f)) {
      row = std::min(row, fit);
      break;
    }
    items.pop_back();
  }
  if (items.empty()) return;
  const Rgba c0 = robot_colour(0);
  float y = y_bottom - row * static_cast<float>(items.size());
  label({x, y - ts(10.0f)}, "LEGEND", ts(12.0f), kMuted, TextAlign::left);
  for (const Item& it : items) {
    const Px c{x + ts(10.0f), y + row * 0.5f};
    switch (it.kind) {
      case 0:
        out_.fill_circle(c, icon * 0.85f, robot_colour(it.robot));
        out_.stroke_circle(c, icon * 0.85f, 1.2f, kInk);
        break;
      case 1:
        out_.fill_circle(c, icon * 0.55f, kBallColour);
        out_.stroke_circle(c, icon * 0.55f, 1.0f, kInk);
        break;
      case 2: {
        const float s = icon * 0.55f;
        const Px d[4] = {{c.x, c.y - s}, {c.x + s, c.y}, {c.x, c.y + s}, {c.x - s, c.y}};
        out_.fill_polygon(d, kLandmark);
        break;
      }
      case 3:
        out_.stroke_circle(c, icon * 0.85f, 3.5f, kInk.faded(0.7));
        out_.stroke_circle(c, icon * 0.85f, 1.8f, c0);
        out_.line(c, {c.x + icon * 0.85f, c.y}, 1.8f, c0);
        break;
      case 4:
        dashed_circle(c, icon * 0.85f, 6, 0.0f, 1.6f, c0);
        break;
      case 5:
        out_.line({c.x - icon, c.y + icon * 0.4f}, {c.x + icon, c.y - icon * 0.4f}, 1.2f, c0.faded(0.8));
        break;
      case 6: {
        dots_.clear();
        const float o[6][2] = {{-0.6f, -0.3f}, {0.2f, -0.6f}, {0.7f, 0.1f}, {-0.2f, 0.4f}, {0.4f, 0.6f}, {-0.8f, 0.5f}};
        for (const auto& p : o) dots_.push_back({c.x + p[0] * icon, c.y + p[1] * icon});
        out_.fill_dots(dots_, 1.5f, c0.faded(0.8));
        break;
      }
      case 7:
        out_.stroke_circle(c, icon * 0.95f, 1.0f, kVision.faded(0.6));
        out_.line({c.x - icon * 0.3f, c.y + icon * 0.3f}, {c.x + icon * 0.55f, c.y - icon * 0.45f}, 1.0f,
                  kVision.faded(0.7));
        out_.fill_circle({c.x - icon * 0.3f, c.y + icon * 0.3f}, 1.8f, kVision.faded(0.8));
        break;
      case 8:
        out_.line({c.x - icon, c.y}, {c.x + icon, c.y}, 1.5f, c0.faded(0.7));
        out_.fill_circle({c.x + icon * 0.2f, c.y}, 2.5f, c0);
        break;
      case 9:
        dashed_line({c.x - icon, c.y}, {c.x + icon, c.y}, ts(4.0f), ts(3.0f), 1.5f, kLostColour.faded(0.85));
        break;
      case 10:
        out_.line({c.x - icon, c.y}, {c.x + icon, c.y}, 1.5f, c0.faded(0.7));
        out_.fill_circle({c.x + icon * 0.2f, c.y}, 2.5f, c0);
        out_.stroke_circle({c.x + icon * 0.2f, c.y}, icon * 0.55f, 1.3f, kWaiting);
        break;
      case 11:
        out_.fill_circle(c, icon * 0.85f, kOpponentColour);
        out_.stroke_circle(c, icon * 0.85f, 1.2f, kOpponentRim.faded(0.85));
        break;
      case 12: {
        const float s = icon * 0.9f;
        const std::array<Px, 4> d{Px{c.x, c.y - s}, Px{c.x + s, c.y}, Px{c.x, c.y + s}, Px{c.x - s, c.y}};
        out_.stroke_polyline(d, true, 1.7f, c0);
        out_.line(c, {c.x + icon * 0.9f, c.y - icon * 0.6f}, 1.4f, c0.faded(0.85));
        break;
      }
      case 13:
        out_.fill_circle(c, icon * 0.6f, kOpponentColour);
        dashed_circle(c, icon * 0.95f, 8, 0.0f, 1.7f, kLostColour);
        break;
      case 14:
        for (int k = 0; k < 3; ++k) {
          const Px d{c.x + icon * (0.75f * static_cast<float>(k) - 0.75f), c.y};
          out_.fill_circle(d, icon * 0.45f, robot_colour(k));
          out_.stroke_circle(d, icon * 0.45f, 1.0f, kInk);
        }
        break;
    }
    label({tx, y + row * 0.5f + fs * 0.36f}, it.text, fs, kText, TextAlign::left);
    y += row;
  }
}

void ScenePainter::draw_static() {
  out_.begin_static(kBackground);
  draw_field();
  draw_walls();
  const float w = static_cast<float>(out_.width()), h = static_cast<float>(out_.height());
  const Px panel[4] = {{panel_x_, 0.0f}, {w, 0.0f}, {w, h}, {panel_x_, h}};
  out_.fill_polygon(panel, kPanel);
  out_.line({panel_x_ + 0.5f, 0.0f}, {panel_x_ + 0.5f, h}, 1.0f, kPanelEdge);

  const float x = panel_x_ + ts(20.0f);
  float y = ts(40.0f);
  label({x, y}, "wmsim replay", ts(21.0f), kText, TextAlign::left);
  y += ts(21.0f);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s", options_.title.c_str());
  label({x, y}, buf, ts(13.0f), kMuted, TextAlign::left);
  y += ts(19.0f);
  if (options_.focus >= 0)
    std::snprintf(buf, sizeof buf, "focus: %s", rec_.robots[options_.focus].c_str());
  else
    std::snprintf(buf, sizeof buf, "focus: all robots");
  label({x, y}, buf, ts(13.0f), kMuted, TextAlign::left);
  if (crowded()) {
    y += ts(17.0f);
    std::snprintf(buf, sizeof buf, "%zu robots: %s", rec_.robots.size(),
                  options_.focus >= 0 ? "the others' own estimates only" : "own estimates (--focus: one in full)");
    label({x, y}, buf, ts(12.0f), kMuted, TextAlign::left);
  }
  panel_y_ = y + ts(14.0f);
  // The live part below: time, network and one row of errors per robot (see draw_panel).
  const float live_bottom = panel_y_ + ts(172.0f) + ts(20.0f) * static_cast<float>(error_rows()) + inbox_height();
  draw_legend(x, live_bottom, h - ts(16.0f));
  out_.end_static();
}

void ScenePainter::draw_vision(double t, int robot, double alpha) {
  Pose2 pose;
  if (!true_pose(t, robot, &pose)) return;
  const Px c = to_px(pose.p);
  const float range_px = static_cast<float>(scenario_.sensors.vision.range * scale_);
  out_.stroke_circle(c, range_px, 1.2f, kVision.faded(0.4 * alpha));
  std::size_t b = 0, e = 0;
  if (!latest_detections(rec_, robot, t, 1.5 * scenario_.period, &b, &e)) return;
  const auto& v = rec_.vision[robot];
  // Measured positions are relative to the robot's pose when it looked.
  Pose2 at_sensing;
  if (!true_pose(v[b].t, robot, &at_sensing)) return;
  const Px from = to_px(at_sensing.p);
  for (std::size_t i = b; i < e; ++i) {
    const Detection& d = v[i];
    const Px to = to_px(to_parent(at_sensing, d.measured_in_robot));
    Rgba col = kVision;
    if (d.kind == DetectionKind::ball) col = kBallColour;
    if (d.kind == DetectionKind::teammate) col = robot_colour(robot);
    if (d.kind == DetectionKind::opponent) col = kOpponentColour;
    const double a = d.kind == DetectionKind::landmark ? 0.45 : 0.8;
    out_.line(from, to, 1.1f, col.faded(a * alpha));
    out_.stroke_circle(to, u(4.0f), 1.3f, col.faded(std::min(1.0, 1.2 * a) * alpha));
  }
}

bool ScenePainter::message_dot(double t, const MessageRow& msg, Px* dot) {
  Pose2 ps, pr;
  if (!true_pose(t, msg.sender, &ps) || !true_pose(t, msg.receiver, &pr)) return false;
  const double f = msg.latency_s > 0.0 ? (t - msg.sent_t) / msg.latency_s : 1.0;
  const Px a = to_px(ps.p), b = to_px(pr.p);
  const float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  if (len < 1.0f) return false;
  // On its direction's lane (see draw_messages).
  const float lane = u(3.0f);
  *dot = {a.x + static_cast<float>(f) * dx - dy / len * lane, a.y + static_cast<float>(f) * dy + dx / len * lane};
  return true;
}

void ScenePainter::draw_messages(double t) {
  if (!rec_.has_messages || rec_.messages.empty()) return;
  const int n = static_cast<int>(rec_.robots.size());
  const int focus = options_.focus;
  // A crowd shows the focus robot's own messages only, and none without a focus (crowded()).
  if (crowded() && focus < 0) return;
  // With a focus robot, what is sent to it stands out; the rest fades.
  auto alpha_to = [focus](int receiver) { return focus < 0 || receiver == focus ? 1.0 : kOthersAlpha; };
  std::fill(in_flight_.begin(), in_flight_.end(), 0);
  std::fill(lost_age_.begin(), lost_age_.end(), INFINITY);
  const auto& m = rec_.messages;
  const double window = std::max(rec_.max_latency_s, kLostShowS);
  auto first =
      std::lower_bound(m.begin(), m.end(), t - window, [](const MessageRow& r, double x) { return r.sent_t < x; });
  Pose2 ps, pr;
  // Lanes: each direction of a pair drawn a little to its own right, so both stay visible.
  const float lane = u(3.0f);
  const auto shown = [this, focus](int sender, int receiver) {
    return !crowded() || sender == focus || receiver == focus;
  };
  for (auto it = first; it != m.end() && it->sent_t <= t; ++it) {
    if (!shown(it->sender, it->receiver)) continue;
    const int pair = it->sender * n + it->receiver;
    if (it->delivered) {
      if (t < it->sent_t + it->latency_s) ++in_flight_[pair];
    } else if (t - it->sent_t < kLostShowS) {
      lost_age_[pair] = std::min(lost_age_[pair], t - it->sent_t);
    }
  }
  for (int s = 0; s < n; ++s)
    for (int r = 0; r < n; ++r) {
      const int pair = s * n + r;
      if (in_flight_[pair] == 0 && !std::isfinite(lost_age_[pair])) continue;
      if (!true_pose(t, s, &ps) || !true_pose(t, r, &pr)) continue;
      Px a = to_px(ps.p), b = to_px(pr.p);
      const float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
      if (len < 1.0f) continue;
      const Px off{-dy / len * lane, dx / len * lane};
      a = px_add(a, off);
      b = px_add(b, off);
      const double alpha = alpha_to(r);
      if (in_flight_[pair] > 0) out_.line(a, b, 1.4f, robot_colour(s).faded(0.55 * alpha));
      if (std::isfinite(lost_age_[pair]))
        dashed_line(a, b, u(7.0f), u(5.0f), 1.6f,
                    kLostColour.faded(0.9 * alpha * (1.0 - lost_age_[pair] / kLostShowS)));
    }
  // A dot per delivered message, at the fraction of its latency already spent.
  for (auto it = first; it != m.end() && it->sent_t <= t; ++it) {
    if (!it->delivered || t >= it->sent_t + it->latency_s || !shown(it->sender, it->receiver)) continue;
    Px p;
    if (!message_dot(t, *it, &p)) continue;
    const double alpha = alpha_to(it->receiver);
    out_.fill_circle(p, u(3.2f), kInk.faded(0.6 * alpha));
    out_.fill_circle(p, u(2.4f), robot_colour(it->sender).faded(alpha));
  }
}

void ScenePainter::draw_waiting_ages(double t) {
  // The focus robot's awaited messages: a ring round each dot and, where there is room, its age
  // so far, oldest first (labels that would overlap one already placed are left out).
  std::array<Px, 24> placed;
  std::size_t n_placed = 0;
  const float fs = ts(12.0f), w = ts(46.0f), h = ts(15.0f);
  char buf[32];
  for (const std::size_t i : waiting_) {
    const MessageRow& msg = rec_.messages[i];
    Px p;
    if (!message_dot(t, msg, &p)) continue;
    out_.stroke_circle(p, u(5.0f), 2.6f, kInk.faded(0.6));
    out_.stroke_circle(p, u(5.0f), 1.3f, kWaiting);
    const Px at{p.x + u(7.0f), p.y - u(5.0f)};
    bool clear = n_placed < placed.size();
    for (std::size_t k = 0; k < n_placed && clear; ++k)
      clear = std::fabs(placed[k].x - at.x) >= w || std::fabs(placed[k].y - at.y) >= h;
    if (!clear) continue;
    placed[n_placed++] = at;
    std::snprintf(buf, sizeof buf, "%.0f ms", 1e3 * (t - msg.sent_t));
    label({at.x + 1.0f, at.y + 1.0f}, buf, fs, kInk.faded(0.85), TextAlign::left);
    label(at, buf, fs, kWaiting, TextAlign::left);
  }
}

void ScenePainter::draw_body(Px c, float r, double theta, Rgba fill, Rgba rim, const char* name, float name_lift) {
  const float fs = ts(13.0f);
  out_.fill_circle({c.x + 1.5f, c.y + 2.0f}, r + 1.0f, kInk.faded(0.35));
  out_.fill_circle(c, r, fill);
  out_.stroke_circle(c, r, std::max(1.5f, u(1.6f)), rim);
  const Px tip{c.x + static_cast<float>(std::cos(theta)) * r * 0.92f,
               c.y - static_cast<float>(std::sin(theta)) * r * 0.92f};
  out_.line(c, tip, std::max(2.0f, 0.14f * r), is_light(fill) ? kInk : Rgba{255, 255, 255, 255});
  const Px at{c.x, c.y - r - u(6.0f) - name_lift};
  label({at.x + 1.0f, at.y + 1.0f}, name, fs, kInk.faded(0.8), TextAlign::center);
  label(at, name, fs, kText, TextAlign::center);
}

void ScenePainter::draw_truth(double t) {
  Pose2 pose;
  // The opponents first: the team's robots are the picture's subject.
  const float opp_r = static_cast<float>(scenario_.opponents.radius * scale_);
  // Opponent names clear of the track diamonds round the bodies (draw_tracks).
  const float lift =
      rec_.has_opponent_tracks ? u(3.0f) * static_cast<float>(std::min(static_cast<int>(rec_.robots.size()), 4)) : 0.0f;
  for (std::size_t k = 0; k < rec_.opponents.size(); ++k) {
    if (!rec_.opponent_truth[k].at(t, INFINITY, &pose)) continue;
    draw_body(to_px(pose.p), opp_r, pose.theta, kOpponentColour, kOpponentRim.faded(0.85), rec_.opponents[k].c_str(),
              lift);
  }
  const float r = static_cast<float>(scenario_.robots.radius * scale_);
  for (int i = 0; i < static_cast<int>(rec_.robots.size()); ++i) {
    if (!true_pose(t, i, &pose)) continue;
    draw_body(to_px(pose.p), r, pose.theta, robot_colour(i), kInk.faded(0.75), rec_.robots[i].c_str(), 0.0f);
  }
  // The ball last: it is small, and never hidden under a robot.
  if (true_pose(t, rec_.ball(), &pose)) {
    const Px c = to_px(pose.p);
    const float br = static_cast<float>(scenario_.ball.radius * scale_);
    out_.fill_circle({c.x + 1.0f, c.y + 1.5f}, br + 1.0f, kInk.faded(0.35));  // shadow
    out_.fill_circle(c, br, kBallColour);
    out_.stroke_circle(c, br, 1.2f, kInk.faded(0.7));
  }
}

bool ScenePainter::tracked(double t, Vec2 p) const {
  const double hold = 2.0 * scenario_.period;
  for (int o = 0; o < static_cast<int>(rec_.robots.size()); ++o) {
    if (options_.focus >= 0 && o != options_.focus) continue;
    const OpponentReport* report = latest_opponent_report(rec_, o, t, hold);
    if (!report) continue;
    for (std::size_t i = report->begin; i < report->end; ++i)
      // Within the cut-off of the evaluator's GOSPA (evaluation.gospa.cutoff), beyond which a
      // track counts as missing its target.
      if (norm(rec_.opponent_tracks[i].p - p) <= scenario_.evaluation.gospa.cutoff) return true;
  }
  return false;
}

void ScenePainter::draw_untracked(double t) {
  // A red dashed ring round each true opponent that no track (of the focus robot, or of any robot)
  // comes within the GOSPA cut-off of, and the word under it.
  if (!shows_tracks()) return;
  const float r = static_cast<float>(scenario_.opponents.radius * scale_) + u(7.0f);
  const float fs = ts(12.0f);
  Pose2 pose;
  for (std::size_t k = 0; k < rec_.opponents.size(); ++k) {
    if (!rec_.opponent_truth[k].at(t, INFINITY, &pose) || tracked(t, pose.p)) continue;
    const Px c = to_px(pose.p);
    dashed_circle(c, r, 12, 0.0f, 4.6f, kInk.faded(0.5));
    dashed_circle(c, r, 12, 0.0f, 2.6f, kLostColour);
    const Px at{c.x, c.y + r + fs + u(2.0f)};
    label({at.x + 1.0f, at.y + 1.0f}, "untracked", fs, kInk.faded(0.85), TextAlign::center);
    label(at, "untracked", fs, kLostColour, TextAlign::center);
  }
}

void ScenePainter::draw_tracks(double t, int observer, double alpha) {
  // The observer's opponent tracks: a diamond each (the observers' nested, so that tracks of one
  // opponent by several robots all show), the velocity for the next half second, the 2-sigma
  // ellipse and the track's id beside it.
  const OpponentReport* report = latest_opponent_report(rec_, observer, t, 2.0 * scenario_.period);
  if (!report) return;
  const Rgba col = robot_colour(observer);
  const int n = static_cast<int>(rec_.robots.size());
  const int rank = observer % 4;
  const float d =
      static_cast<float>(scenario_.opponents.radius * scale_) + u(3.0f) + u(3.0f) * static_cast<float>(rank);
  const float fs = ts(12.0f), step = ts(13.0f);
  char buf[16];
  for (std::size_t i = report->begin; i < report->end; ++i) {
    const RecordedOpponentTrack& track = rec_.opponent_tracks[i];
    if (!std::isnan(track.xx)) covariance_ellipse(track.p, {report->t, track.xx, track.xy, track.yy}, col, alpha);
    const Px c = to_px(track.p);
    const std::array<Px, 4> diamond{Px{c.x, c.y - d}, Px{c.x + d, c.y}, Px{c.x, c.y + d}, Px{c.x - d, c.y}};
    out_.stroke_polyline(diamond, true, 3.8f, kInk.faded(0.45 * alpha));
    out_.stroke_polyline(diamond, true, 1.9f, col.faded(alpha));
    if (std::isfinite(track.v.x) && std::isfinite(track.v.y))
      out_.line(c, to_px(track.p + 0.5 * track.v), 1.6f, col.faded(0.85 * alpha));
    // The ids of several observers' tracks of one opponent stack beside it, in team order; a label
    // that would cover one already placed moves down or up a row, and on until it is clear.
    std::snprintf(buf, sizeof buf, "#%d", track.id);
    const float stack =
        options_.focus >= 0 ? 0.0f : static_cast<float>(rank) - 0.5f * static_cast<float>(std::min(n, 4) - 1);
    // With many observers a crowd of tracks has no room for every id: a label still not clear
    // after eight moves is left out rather than drawn over the others.
    Px at{c.x + d + u(3.0f), c.y + 0.36f * fs + step * stack};
    const float w = out_.text_width(buf, fs) + u(3.0f), y0 = at.y;
    bool clear = false;
    for (int k = 1; k <= 9 && !clear; ++k) {
      clear = true;
      for (std::size_t j = 0; j < track_labels_.size() && clear; ++j)
        clear = !(std::fabs(track_labels_[j].p.y - at.y) < step && at.x < track_labels_[j].p.x + track_labels_[j].w &&
                  track_labels_[j].p.x < at.x + w);
      if (!clear) at.y = y0 + step * static_cast<float>(k % 2 == 1 ? (k + 1) / 2 : -(k / 2));
    }
    if (!clear) continue;
    track_labels_.push_back({at, w});
    label({at.x + 1.0f, at.y + 1.0f}, buf, fs, kInk.faded(0.85 * alpha), TextAlign::left);
    label(at, buf, fs, col.faded(alpha), TextAlign::left);
  }
}

void ScenePainter::draw_particles(double t, int observer, double alpha) {
  if (!rec_.has_particles) return;
  const Rgba col = robot_colour(observer);
  for (int k = 0; k < rec_.objects(); ++k) {
    if (k != observer && !shows_whole_model(observer)) continue;
    const ParticleCloud* cloud = latest_cloud(rec_, observer, k, t, 2.0 * scenario_.period);
    if (!cloud) continue;
    dots_.clear();
    for (std::size_t i = cloud->begin; i < cloud->end; ++i)
      dots_.push_back(to_px({rec_.particles[i].x, rec_.particles[i].y}));
    out_.fill_dots(dots_, std::max(1.0f, u(1.4f)), col.faded(0.5 * alpha));
  }
}

void ScenePainter::draw_estimates(double t, int observer, double alpha) {
  const Rgba col = robot_colour(observer);
  const double hold = 2.0 * scenario_.period;
  const float robot_r = static_cast<float>(scenario_.robots.radius * scale_);
  const float ball_r = static_cast<float>(scenario_.ball.radius * scale_);
  for (int k = 0; k < rec_.objects(); ++k) {
    if (!rec_.has_estimates) continue;
    if (k != observer && !shows_whole_model(observer)) continue;
    Pose2 est, truth;
    if (!rec_.estimate(observer, k).at(t, hold, &est)) continue;
    const Px c = to_px(est.p);
    if (true_pose(t, k, &truth)) out_.line(c, to_px(truth.p), 1.2f, col.faded(0.75 * alpha));
    if (rec_.has_covariances) {
      if (const CovarianceTrack::Sample* cov = rec_.covariance(observer, k).at(t, hold))
        covariance_ellipse(est.p, *cov, col, alpha);
    }
    const bool ball = k == rec_.ball();
    // Ghosts ring the body just outside its outline, so that a good estimate still shows.
    const float r = (ball ? ball_r : robot_r) + u(3.0f);
    if (k == observer) {
      out_.stroke_circle(c, r, 4.0f, kInk.faded(0.55 * alpha));
      out_.stroke_circle(c, r, 2.2f, col.faded(alpha));
      const Px tip{c.x + static_cast<float>(std::cos(est.theta)) * r,
                   c.y - static_cast<float>(std::sin(est.theta)) * r};
      out_.line(c, tip, 2.2f, col.faded(alpha));
    } else {
      // Each observer's dashes fall in their own gaps, so that several ghosts in one place interleave.
      const int dashes = ball ? 6 : 10;
      const float phase =
          static_cast<float>(observer) / static_cast<float>(std::max<std::size_t>(rec_.robots.size(), 1));
      dashed_circle(c, r, dashes, phase, 3.6f, kInk.faded(0.45 * alpha));
      dashed_circle(c, r, dashes, phase, 1.8f, col.faded(alpha));
      if (!ball) {
        const Px tip{c.x + static_cast<float>(std::cos(est.theta)) * r,
                     c.y - static_cast<float>(std::sin(est.theta)) * r};
        out_.line(c, tip, 1.4f, col.faded(0.8 * alpha));
      }
    }
  }
}

void ScenePainter::covariance_ellipse(Vec2 centre, const CovarianceTrack::Sample& c, Rgba col, double alpha) {
  // The 2-sigma ellipse (base/geometry.hpp). Too small to see, or not a covariance: nothing.
  const TwoSigmaEllipse e = two_sigma_ellipse(c.xx, c.xy, c.yy);
  if (!e.valid) return;
  const double a = e.a, b = e.b;
  if (a * scale_ < 2.0) return;
  const double phi = e.phi;
  const double cp = std::cos(phi), sp = std::sin(phi);
  constexpr int kPoints = 40;
  std::array<Px, kPoints> pts;
  for (int i = 0; i < kPoints; ++i) {
    const double u = 2.0 * kPi * i / kPoints;
    const double ex = a * std::cos(u), ey = b * std::sin(u);
    pts[static_cast<std::size_t>(i)] = to_px({centre.x + cp * ex - sp * ey, centre.y + sp * ex + cp * ey});
  }
  out_.stroke_polyline(pts, true, 1.3f, col.faded(0.7 * alpha));
}

int ScenePainter::error_row_robot(int row) const {
  const int n = static_cast<int>(rec_.robots.size());
  if (n <= kMaxErrorRows) return row;
  if (row == kMaxErrorRows - 1) return -1;
  // The focus robot takes the last robot row when it would not be listed.
  const int focus = options_.focus;
  if (focus >= kMaxErrorRows - 1 && row == kMaxErrorRows - 2) return focus;
  return row;
}

void ScenePainter::draw_panel(double t) {
  const float x = panel_x_ + ts(20.0f), right = static_cast<float>(out_.width()) - ts(20.0f);
  float y = panel_y_ + ts(36.0f);
  char buf[128];
  std::snprintf(buf, sizeof buf, "t = %.2f s", t);
  label({x, y}, buf, ts(30.0f), kText, TextAlign::left);
  y += ts(20.0f);
  std::snprintf(buf, sizeof buf, "run %.2f \xE2\x80\x93 %.2f s  \xC2\xB7  speed %gx", rec_.t_begin, rec_.t_end,
                options_.speed);
  label({x, y}, buf, ts(13.0f), kMuted, TextAlign::left);

  y += ts(34.0f);
  label({x, y}, "NETWORK", ts(12.0f), kMuted, TextAlign::left);
  y += ts(22.0f);
  const auto& m = rec_.messages;
  const auto later =
      std::upper_bound(m.begin(), m.end(), t, [](double x0, const MessageRow& r) { return x0 < r.sent_t; });
  if (!rec_.has_messages) {
    label({x, y}, "no messages recorded", ts(15.0f), kMuted, TextAlign::left);
  } else if (later == m.begin()) {
    label({x, y}, "no message sent yet", ts(15.0f), kMuted, TextAlign::left);
  } else {
    const MessageRow& last = *(later - 1);
    const Rgba sc = last.state == SentState::bad ? kLostColour : last.state == SentState::good ? kGood : kMuted;
    out_.fill_circle({x + ts(6.0f), y - ts(5.0f)}, ts(6.0f), sc);
    std::snprintf(buf, sizeof buf, "%s",
                  last.state == SentState::bad     ? "bad state"
                  : last.state == SentState::good  ? "good state"
                  : last.state == SentState::trace ? "measured trace"
                                                   : "ns-3 WiFi");
    label({x + ts(20.0f), y}, buf, ts(16.0f), sc, TextAlign::left);
    int flying = 0, lost = 0;
    for (auto it = std::lower_bound(m.begin(), later, t - std::max(rec_.max_latency_s, kLostWindowS),
                                    [](const MessageRow&r, double x0) { return r.sent_t < x0; });
         it != later; ++it) {
      if (it->delivered && t < it->sent_t + it->latency_s) ++flying;
      if (!it->delivered && t - it->sent_t <= kLostWindowS) ++lost;
    }
    y += ts(20.0f);
    std::snprintf(buf, sizeof buf, "%d in flight  \xC2\xB7  %d lost in the last second", flying, lost);
    label({x, y}, buf, ts(13.0f), kText, TextAlign::left);
  }

  if (rec_.has_estimates) {
    y += ts(34.0f);
    // (Shorter beside the tracks column, which needs the room.)
    label({x, y}, shows_tracks() ? "ERROR (m)" : "ESTIMATE ERROR (m)", ts(12.0f), kMuted, TextAlign::left);
    // With opponents, a column more: how many opponents the robot tracks.
    const float c_tracks = right, shift = shows_tracks() ? ts(64.0f) : 0.0f;
    const float c_self = right - ts(70.0f) - shift, c_ball = right - shift;
    label({c_self, y}, "self", ts(12.0f), kMuted, TextAlign::right);
    label({c_ball, y}, "ball", ts(12.0f), kMuted, TextAlign::right);
    if (shows_tracks()) label({c_tracks, y}, "tracks", ts(12.0f), kMuted, TextAlign::right);
    const float row = ts(20.0f);
    const double hold = 2.0 * scenario_.period;
    for (int r = 0; r < error_rows(); ++r) {
      y += row;
      const int i = error_row_robot(r);
      if (i < 0) {
        const int n = static_cast<int>(rec_.robots.size());
        std::snprintf(buf, sizeof buf, "+ %d more robots", n - (kMaxErrorRows - 1));
        label({x + ts(20.0f), y}, buf, ts(13.0f), kMuted, TextAlign::left);
        continue;
      }
      out_.fill_circle({x + ts(6.0f), y - ts(4.5f)}, ts(5.5f), robot_colour(i));
      label({x + ts(20.0f), y}, rec_.robots[i].c_str(), ts(14.0f), kText, TextAlign::left);
      for (const int k : {i, rec_.ball()}) {
        Pose2 est, truth;
        if (rec_.estimate(i, k).at(t, hold, &est) && true_pose(t, k, &truth))
          std::snprintf(buf, sizeof buf, "%.3f", norm(est.p - truth.p));
        else
          std::snprintf(buf, sizeof buf, "\xE2\x80\x93");
        label({k == i ? c_self : c_ball, y}, buf, ts(14.0f), kText, TextAlign::right);
      }
      if (shows_tracks()) {
        if (const OpponentReport* report = latest_opponent_report(rec_, i, t, hold))
          std::snprintf(buf, sizeof buf, "%zu / %zu", report->end - report->begin, rec_.opponents.size());
        else
          std::snprintf(buf, sizeof buf, "\xE2\x80\x93");
        label({c_tracks, y}, buf, ts(14.0f), kText, TextAlign::right);
      }
    }
  }
  if (options_.focus >= 0 && rec_.has_messages) draw_inbox(t, x, right, y);
}

float ScenePainter::inbox_height() const {
  if (options_.focus < 0 || !rec_.has_messages) return 0.0f;
  return ts(30.0f) + ts(18.0f) + ts(16.0f) + ts(17.0f) * static_cast<float>(kInboxRows);
}

void ScenePainter::draw_inbox(double t, float x, float right, float y) {
  // The focus robot's messages: how many it is waiting for, and the last few that arrived (with
  // their latency) or were lost. waiting_ and done_ hold them for this frame (draw_frame).
  const int focus = options_.focus;
  char buf[128];
  y += ts(30.0f);
  std::snprintf(buf, sizeof buf, "MESSAGES TO %s", rec_.robots[focus].c_str());
  label({x, y}, buf, ts(12.0f), kMuted, TextAlign::left);
  y += ts(18.0f);
  const Px icon{x + ts(6.0f), y - ts(4.5f)};
  if (waiting_.empty()) {
    label({x + ts(20.0f), y}, "none in flight", ts(13.0f), kMuted, TextAlign::left);
  } else {
    const MessageRow& oldest = rec_.messages[waiting_.front()];
    out_.stroke_circle(icon, ts(5.0f), 1.3f, kWaiting);
    std::snprintf(buf, sizeof buf, "%zu in flight  \xC2\xB7  oldest %.0f ms", waiting_.size(),
                  1e3 * (t - oldest.sent_t));
    label({x + ts(20.0f), y}, buf, ts(13.0f), kWaiting, TextAlign::left);
  }
  y += ts(16.0f);
  const float c_sent = right - ts(80.0f);
  label({x + ts(20.0f), y}, "from", ts(11.0f), kMuted, TextAlign::left);
  label({c_sent, y}, "sent (s)", ts(11.0f), kMuted, TextAlign::right);
  label({right, y}, "latency", ts(11.0f), kMuted, TextAlign::right);
  for (const InboxEvent& ev : done_) {
    y += ts(17.0f);
    const MessageRow& msg = rec_.messages[ev.message];
    out_.fill_circle({x + ts(6.0f), y - ts(4.5f)}, ts(5.0f), robot_colour(msg.sender));
    label({x + ts(20.0f), y}, rec_.robots[msg.sender].c_str(), ts(13.0f), kText, TextAlign::left);
    std::snprintf(buf, sizeof buf, "%.2f", msg.sent_t);
    label({c_sent, y}, buf, ts(13.0f), kText, TextAlign::right);
    if (msg.delivered)
      std::snprintf(buf, sizeof buf, "%.0f ms", 1e3 * msg.latency_s);
    else
      std::snprintf(buf, sizeof buf, "lost");
    label({right, y}, buf, ts(13.0f), msg.delivered ? kText : kLostColour, TextAlign::right);
  }
  if (done_.empty()) label({x + ts(20.0f), y + ts(17.0f)}, "none received yet", ts(13.0f), kMuted, TextAlign::left);
}

void ScenePainter::draw_frame(double t) {
  out_.begin_frame();
  // What moves stays inside the walls (vision range circles reach beyond them).
  const FieldParams& f = scenario_.field;
  const Px lo = to_px({-f.wall_half_x(), f.wall_half_y()}), hi = to_px({f.wall_half_x(), -f.wall_half_y()});
  out_.set_clip(static_cast<int>(std::floor(lo.x)), static_cast<int>(std::floor(lo.y)),
                static_cast<int>(std::ceil(hi.x)), static_cast<int>(std::ceil(hi.y)));
  const int n = static_cast<int>(rec_.robots.size());
  const int focus = options_.focus;
  if (focus >= 0) inbox_at(rec_, focus, t, kInboxRows, kInboxLookbackS, &waiting_, &done_);
  for (int i = 0; i < n; ++i)
    if (shows_sensing(i)) draw_vision(t, i, focus < 0 ? 0.45 : 1.0);
  draw_messages(t);
  // Particles under the bodies, the estimates' outlines over them.
  for (int i = 0; i < n; ++i)
    if (i != focus) draw_particles(t, i, focus < 0 ? 1.0 : 0.3);
  if (focus >= 0) draw_particles(t, focus, 1.0);
  draw_truth(t);
  draw_untracked(t);
  // The focused world model on top, the others faded beneath it; opponent tracks of the focus
  // robot only.
  for (int i = 0; i < n; ++i)
    if (i != focus) draw_estimates(t, i, focus < 0 ? 1.0 : 0.3);
  if (focus >= 0) draw_estimates(t, focus, 1.0);
  track_labels_.clear();
  if (rec_.has_opponent_tracks)
    for (int i = 0; i < n; ++i)
      if (shows_sensing(i)) draw_tracks(t, i, 1.0);
  // The ages of the messages the focus robot waits for, over everything on the field.
  if (focus >= 0) draw_waiting_ages(t);
  out_.reset_clip();
  draw_panel(t);
}

}  // namespace wmsim::render
