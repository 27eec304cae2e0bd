#include "export/mcap_export.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <queue>
#include <string_view>
#include <vector>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "model/run_layout.hpp"
#include "model/variants.hpp"
#include "eval/samples.hpp"
#include "export/mcap_writer.hpp"
#include "export/schemas.hpp"
#include "replay/recording.hpp"
#include "replay/inbox.hpp"
#include "replay/palette.hpp"
#include "scenarios/scenario_io.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using replay::Recording;

// Simulated seconds to log time: nanoseconds from the run's start.
std::uint64_t to_ns(double t) { return static_cast<std::uint64_t>(std::llround(t * 1e9)); }

// The schemas of wmsim's own channels.
constexpr std::string_view kErrorSchema =
    R"({"title":"wmsim.ErrorSample","description":"One sample of an error series (errors.csv): an observer's error about a target, at the message's log time","type":"object","properties":{"error":{"type":["number","null"],"description":"the error: m for position and pose, m/s for velocity and twist; null when not defined"}},"required":["error"]})";
constexpr std::string_view kSensorSchema =
    R"({"title":"wmsim.SensorReading","description":"One row of sensors.csv: a reading of a robot's sensor in its own frame, and the true value","type":"object","properties":{"kind":{"type":"string","enum":["odometry","compass","landmark","ball","teammate","opponent"]},"x":{"type":["number","null"],"description":"m"},"y":{"type":["number","null"],"description":"m"},"theta":{"type":["number","null"],"description":"rad"},"true_x":{"type":["number","null"],"description":"m"},"true_y":{"type":["number","null"],"description":"m"},"true_theta":{"type":["number","null"],"description":"rad"}},"required":["kind","x","y","theta","true_x","true_y","true_theta"]})";
constexpr std::string_view kInboxSchema =
    R"json({"title":"wmsim.Inbox","description":"What one robot is waiting for and what it last received, at a truth time (the replay's --focus panel)","type":"object","properties":{"robot":{"type":"string"},"waiting":{"type":"array","description":"messages to the robot sent and not yet delivered, in sent order","items":{"type":"object","properties":{"sender":{"type":"string"},"sent_t":{"type":"number"},"age_s":{"type":"number","description":"s since it was sent"},"latency_s":{"type":"number","description":"s from sending to its delivery, still ahead"}},"required":["sender","sent_t","age_s","latency_s"]}},"oldest_age_s":{"type":["number","null"],"description":"age of the oldest message waited for; null when none"},"last":{"type":"array","description":"the latest messages to the robot that arrived or were lost in the last 10 s, latest first","items":{"type":"object","properties":{"sender":{"type":"string"},"sent_t":{"type":"number"},"lost":{"type":"boolean"},"latency_s":{"type":["number","null"],"description":"how late it arrived; null when lost"}},"required":["sender","sent_t","lost","latency_s"]}}},"required":["robot","waiting","oldest_age_s","last"]})json";

constexpr std::string_view kOpponentTracksSchema =
    R"json({"title":"wmsim.OpponentTracks","description":"An observer's opponent tracks at one of its estimate times (the estimates.csv rows opponent:<id>); no tracks: it tracked no opponent then","type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]},"observer":{"type":"string"},"tracks":{"type":"array","description":"in id order","items":{"type":"object","properties":{"id":{"type":"integer","minimum":0,"description":"the track's id, stable while it lives; a new track gets a new one"},"x":{"type":"number","description":"m"},"y":{"type":"number","description":"m"},"vx":{"type":["number","null"],"description":"m/s; null when not reported"},"vy":{"type":["number","null"],"description":"m/s; null when not reported"},"cov_xx":{"type":["number","null"],"description":"position covariance, m^2; null when not reported"},"cov_xy":{"type":["number","null"],"description":"m^2"},"cov_yy":{"type":["number","null"],"description":"m^2"}},"required":["id","x","y","vx","vy","cov_xx","cov_xy","cov_yy"]}}},"required":["timestamp","observer","tracks"]})json";

constexpr std::string_view kMessageSchema =
    R"({"title":"wmsim.RadioMessage","description":"One row of messages.csv: a world-model message between teammates, at the time it was sent","type":"object","properties":{"sender":{"type":"string"},"receiver":{"type":"string"},"network_state":{"type":"string","enum":["good","bad","trace","ns3"],"description":"the link's state when sent; trace: a measured trace replayed; ns3: ns-3's WiFi"},"delivered":{"type":"boolean"},"latency_s":{"type":["number","null"],"description":"s from sending to delivery; null when lost"},"delivered_t":{"type":["number","null"],"description":"simulated time of delivery, s; null when lost"}},"required":["sender","receiver","network_state","delivered","latency_s","delivered_t"]})";

// The text std::to_chars gives a double, shortest (digits 0) or to a number of significant digits,
// remembered: a scene repeats its heights, sizes and colours in every message. Direct-mapped by
// the value's bits, one table per format; a value that collides replaces the one there.
class NumberMemo {
 public:
  // The text of x, valid until the next call.
  std::string_view text(double x, int digits) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    Entry& e = (digits == 0 ? shortest_ : nine_)[(bits * 0x9E3779B97F4A7C15ull) >> (64 - kLog2Size)];
    if (!e.used || e.bits != bits) {
      const char* end = digits == 0
                            ? shortest_chars(e.text, e.text + sizeof e.text, x)
                            : std::to_chars(e.text, e.text + sizeof e.text, x, std::chars_format::general, digits).ptr;
      e.size = static_cast<std::uint8_t>(end - e.text);
      e.bits = bits;
      e.used = true;
    }
    return {e.text, e.size};
  }

 private:
  static constexpr int kLog2Size = 10;
  struct Entry {
    std::uint64_t bits = 0;
    bool used = false;
    std::uint8_t size = 0;
    char text[32];
  };
  std::array<Entry, std::size_t{1} << kLog2Size> shortest_, nine_;
};

// Appends JSON text to a buffer that is kept from one message to the next.
class Json {
 public:
  std::string& s;
  explicit Json(std::string& out) : s(out) {}
  Json& raw(std::string_view v) {
    s.append(v);
    return *this;
  }
  // Shortest text that reads back as the same double; null for NaN and infinities.
  Json& num(double x) { return std::isfinite(x) ? raw(memo().text(x, 0)) : raw("null"); }
  // A float's own shortest text (particles are recorded as floats).
  Json& num(float x) { return std::isfinite(x) ? chars(x) : raw("null"); }
  // A computed value (a quaternion, an ellipse) to 9 significant digits: the files stay small.
  Json& num9(double x) { return std::isfinite(x) ? raw(memo().text(x, 9)) : raw("null"); }
  Json& integer(std::uint64_t x) { return chars(x); }
  Json& str(std::string_view v) {
    s.push_back('"');
    for (const char c : v) {
      if (c == '"' || c == '\\') {
        s.push_back('\\');
        s.push_back(c);
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        s.append(b);
      } else {
        s.push_back(c);
      }
    }
    s.push_back('"');
    return *this;
  }
  Json& time(std::uint64_t ns) {
    raw("{\"sec\":").integer(ns / 1000000000u).raw(",\"nsec\":").integer(ns % 1000000000u).raw("}");
    return *this;
  }
  Json& vec3(double x, double y, double z) {
    raw("{\"x\":").num(x).raw(",\"y\":").num(y).raw(",\"z\":").num(z).raw("}");
    return *this;
  }
  Json& size9(double x, double y, double z) {  // computed sizes (ellipses), 9 significant digits
    raw("{\"x\":").num9(x).raw(",\"y\":").num9(y).raw(",\"z\":").num9(z).raw("}");
    return *this;
  }
  Json& yaw(double theta) {  // a quaternion about z
    raw("{\"x\":0,\"y\":0,\"z\":").num9(std::sin(0.5 * theta)).raw(",\"w\":").num9(std::cos(0.5 * theta)).raw("}");
    return *this;
  }
  Json& pose(double x, double y, double z, double theta) {
    raw("{\"position\":").vec3(x, y, z).raw(",\"orientation\":").yaw(theta).raw("}");
    return *this;
  }

 private:
  // One per thread: a Json lives for one primitive, the memo for the export.
  static NumberMemo& memo() {
    thread_local NumberMemo m;
    return m;
  }
  // std::to_chars of x, appended.
  template <class T>
  Json& chars(T x) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, x);
    s.append(b, r.ptr);
    return *this;
  }
};

struct Rgba {
  double r, g, b, a;
};
Rgba with_alpha(Rgba c, double a) { return {c.r, c.g, c.b, a}; }

void color(Json& j, Rgba c) {
  j.raw("{\"r\":").num(c.r).raw(",\"g\":").num(c.g).raw(",\"b\":").num(c.b).raw(",\"a\":").num(c.a).raw("}");
}

// The replay's colours (replay/palette.hpp), as Foxglove's 0-1 components.
Rgba unit_color(replay::Rgba c) { return {c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0}; }
// A robot's colour by team position, as in the replay (observers' ghosts take their robot's).
Rgba team_color(int i) { return unit_color(replay::robot_colour(i)); }
const Rgba kBallColor = unit_color(replay::kBallColour);
const Rgba kOpponentColor = unit_color(replay::kOpponentColour);

// The primitives of one SceneEntity, each list's JSON without its brackets, in buffers kept.
struct Parts {
  std::string arrows, cubes, spheres, cylinders, lines, texts;
  void clear() {
    arrows.clear();
    cubes.clear();
    spheres.clear();
    cylinders.clear();
    lines.clear();
    texts.clear();
  }
};

void sep(std::string& list) {
  if (!list.empty()) list.push_back(',');
}
// A cube or a sphere.
void box(std::string& list, double x, double y, double z, double theta, double sx, double sy, double sz, Rgba c) {
  sep(list);
  Json j(list);
  j.raw("{\"pose\":").pose(x, y, z, theta).raw(",\"size\":").vec3(sx, sy, sz).raw(",\"color\":");
  color(j, c);
  j.raw("}");
}
void cylinder(std::string& list, double x, double y, double z, double theta, double sx, double sy, double sz, Rgba c) {
  sep(list);
  Json j(list);
  j.raw("{\"pose\":")
      .pose(x, y, z, theta)
      .raw(",\"size\":")
      .size9(sx, sy, sz)
      .raw(",\"bottom_scale\":1,\"top_scale\":1,\"color\":");
  color(j, c);
  j.raw("}");
}
void arrow(std::string& list, double x, double y, double z, double theta, double length, Rgba c) {
  sep(list);
  Json j(list);
  j.raw("{\"pose\":")
      .pose(x, y, z, theta)
      .raw(",\"shaft_length\":")
      .num(0.7 * length)
      .raw(",\"shaft_diameter\":")
      .num(0.08 * length)
      .raw(",\"head_length\":")
      .num(0.3 * length)
      .raw(",\"head_diameter\":")
      .num(0.2 * length)
      .raw(",\"color\":");
  color(j, c);
  j.raw("}");
}
// type: 0 strip, 1 loop, 2 list; points in the entity's frame at height z.
void line(std::string& list, int type, const std::vector<Vec2>& points, double z, double thickness, Rgba c) {
  sep(list);
  Json j(list);
  j.raw("{\"type\":")
      .integer(static_cast<std::uint64_t>(type))
      .raw(",\"pose\":")
      .pose(0, 0, 0, 0)
      .raw(",\"thickness\":")
      .num(thickness)
      .raw(",\"scale_invariant\":false,\"points\":[");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) j.raw(",");
    j.vec3(points[i].x, points[i].y, z);
  }
  j.raw("],\"color\":");
  color(j, c);
  j.raw(",\"colors\":[],\"indices\":[]}");
}
void text(std::string& list, double x, double y, double z, std::string_view t, Rgba c) {
  sep(list);
  Json j(list);
  j.raw("{\"pose\":").pose(x, y, z, 0).raw(",\"billboard\":true,\"font_size\":14,\"scale_invariant\":true,\"color\":");
  color(j, c);
  j.raw(",\"text\":").str(t).raw("}");
}

void entity(Json& j, std::uint64_t t_ns, std::string_view frame, std::string_view id, std::uint64_t lifetime_ns,
            bool frame_locked, const Parts& p) {
  j.raw("{\"timestamp\":")
      .time(t_ns)
      .raw(",\"frame_id\":")
      .str(frame)
      .raw(",\"id\":")
      .str(id)
      .raw(",\"lifetime\":")
      .time(lifetime_ns)
      .raw(",\"frame_locked\":")
      .raw(frame_locked ? "true" : "false")
      .raw(",\"metadata\":[]");
  j.raw(",\"arrows\":[").raw(p.arrows).raw("],\"cubes\":[").raw(p.cubes).raw("],\"spheres\":[").raw(p.spheres);
  j.raw("],\"cylinders\":[").raw(p.cylinders).raw("],\"lines\":[").raw(p.lines).raw("],\"triangles\":[],\"texts\":[");
  j.raw(p.texts).raw("],\"models\":[]}");
}

// The 2-sigma ellipse of a 2x2 covariance (base/geometry.hpp, as the replay draws it): full axes
// and the major axis' angle.
void ellipse(double xx, double xy, double yy, double* major, double* minor, double* angle) {
  const TwoSigmaEllipse e = two_sigma_ellipse(xx, xy, yy);
  *major = 2.0 * e.a;
  *minor = 2.0 * e.b;
  *angle = e.phi;
}

// Rows of a table in time order (stable: rows of one time keep the file's order).
std::vector<std::uint32_t> time_order(const std::vector<double>& t) {
  std::vector<std::uint32_t> order(t.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  if (!std::is_sorted(t.begin(), t.end()))
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return t[a] < t[b]; });
  return order;
}

std::string where(const CsvTable& t, std::size_t row) { return t.path() + ":" + std::to_string(row + 2) + ": "; }

double time_cell(const CsvTable& t, std::size_t row, std::size_t col) {
  const double x = t.number(row, col);
  if (!std::isfinite(x) || x < 0.0)
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': '" + std::string(t.text(row, col)) +
                     "' is not a time (a finite number of seconds, 0 or more)");
  return x;
}

// A cell that is a number or empty (NaN).
double optional_number(const CsvTable& t, std::size_t row, std::size_t col) {
  const double x = t.number(row, col, true);
  if (std::isinf(x)) throw InputError(where(t, row) + "column '" + t.header()[col] + "': not a finite number");
  return x;
}

class Exporter {
 public:
  Exporter(const Scenario& s, const Recording& rec, mcap::Writer& w) : s_(s), rec_(rec), w_(w), j_(buf_) {}

  void run(const std::string& run_dir) {
    // Channels first, in a fixed order; then every message by log time.
    for (int i = 0; i < rec_.objects(); ++i) names_.push_back(i == rec_.ball() ? "ball" : rec_.robots[i]);
    // Opponent tracks on /estimates/OBSERVER/opponents when there are opponents (or tracks).
    with_tracks_ = rec_.has_estimates && (!rec_.opponents.empty() || rec_.has_opponent_tracks);
    const auto json = [&](std::string_view name, std::string_view schema) {
      return w_.add_schema(name, "jsonschema", schema);
    };
    const std::uint16_t scene_schema =
        json("foxglove.SceneUpdate", mcap_export::foxglove_schema(mcap_export::FoxgloveSchema::scene_update));
    const std::uint16_t tf_schema =
        json("foxglove.FrameTransform", mcap_export::foxglove_schema(mcap_export::FoxgloveSchema::frame_transform));
    scene_ = w_.add_channel(scene_schema, "/scene", "json");
    tf_ = w_.add_channel(tf_schema, "/tf", "json");
    add_truth_sources();
    // The ghosts on a channel of their own: a viewer that seeks takes the latest message of each
    // channel, so the static scene stays the latest (and only) message on /scene.
    if (rec_.has_estimates) ghosts_ = w_.add_channel(scene_schema, "/scene/estimates", "json");
    if (rec_.has_estimates)
      add_estimate_sources(
          json("foxglove.PoseInFrame", mcap_export::foxglove_schema(mcap_export::FoxgloveSchema::pose_in_frame)),
          with_tracks_ ? json("wmsim.OpponentTracks", kOpponentTracksSchema) : std::uint16_t{0});
    if (rec_.has_particles)
      add_particle_sources(
          json("foxglove.PosesInFrame", mcap_export::foxglove_schema(mcap_export::FoxgloveSchema::poses_in_frame)));
    const fs::path dir(run_dir);
    std::error_code ec;
    if (fs::exists(dir / run_layout::kErrors, ec)) add_error_source((dir / run_layout::kErrors).string(), json);
    if (fs::exists(dir / run_layout::kSensors, ec)) add_sensor_source((dir / run_layout::kSensors).string(), json);
    if (rec_.has_messages) add_message_source(json("wmsim.RadioMessage", kMessageSchema));
    if (rec_.has_messages) add_inbox_sources(json("wmsim.Inbox", kInboxSchema));
    merge();
  }

 private:
  struct Source {
    std::size_t next, end;
    std::function<std::uint64_t(std::size_t)> time;
    std::function<void(std::size_t)> emit;
  };

  void write(std::uint16_t channel, std::uint64_t t_ns) { w_.write_message(channel, t_ns, t_ns, buf_); }

  // Each truth sample of one body on /tf, as the frame `frame`.
  void add_tf_source(const replay::PoseTrack& track, const std::string& frame) {
    const auto& samples = track.samples();
    sources_.push_back(
        {0, samples.size(), [&samples](std::size_t i) { return to_ns(samples[i].t); },
         [this, &samples, frame](std::size_t i) {
           const auto& p = samples[i];
           const std::uint64_t t = to_ns(p.t);
           buf_.clear();
           j_.raw("{\"timestamp\":").time(t).raw(",\"parent_frame_id\":\"world\",\"child_frame_id\":").str(frame);
           j_.raw(",\"translation\":").vec3(p.pose.p.x, p.pose.p.y, 0).raw(",\"rotation\":").yaw(p.pose.theta).raw("}");
           write(tf_, t);
         }});
  }

  // The static scene (once, at the first truth time) and each truth sample on /tf.
  void add_truth_sources() {
    sources_.push_back(
        {0, 1, [this](std::size_t) { return to_ns(rec_.t_begin); }, [this](std::size_t) { static_scene(); }});
    for (int k = 0; k < rec_.objects(); ++k) add_tf_source(rec_.truth[k], names_[k]);
    for (std::size_t k = 0; k < rec_.opponents.size(); ++k) add_tf_source(rec_.opponent_truth[k], rec_.opponents[k]);
  }

  void static_scene() {
    const std::uint64_t t = to_ns(rec_.t_begin);
    buf_.clear();
    j_.raw("{\"deletions\":[],\"entities\":[");
    const FieldParams& f = s_.field;
    const double hx = 0.5 * f.length, hy = 0.5 * f.width, wx = f.wall_half_x(), wy = f.wall_half_y();
    constexpr double kWall = 0.06, kWallHeight = 0.3;
    parts_.clear();
    box(parts_.cubes, 0, 0, -0.02, 0, 2 * wx, 2 * wy, 0.02, {0.16, 0.42, 0.20, 1.0});
    box(parts_.cubes, 0, 0, -0.005, 0, f.length, f.width, 0.01, {0.20, 0.55, 0.24, 1.0});
    box(parts_.cubes, 0, wy + 0.5 * kWall, 0.5 * kWallHeight, 0, 2 * wx + 2 * kWall, kWall, kWallHeight,
        {0.35, 0.35, 0.38, 1.0});
    box(parts_.cubes, 0, -wy - 0.5 * kWall, 0.5 * kWallHeight, 0, 2 * wx + 2 * kWall, kWall, kWallHeight,
        {0.35, 0.35, 0.38, 1.0});
    box(parts_.cubes, wx + 0.5 * kWall, 0, 0.5 * kWallHeight, 0, kWall, 2 * wy, kWallHeight, {0.35, 0.35, 0.38, 1.0});
    box(parts_.cubes, -wx - 0.5 * kWall, 0, 0.5 * kWallHeight, 0, kWall, 2 * wy, kWallHeight, {0.35, 0.35, 0.38, 1.0});
    line(parts_.lines, 1, {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}, 0.002, 0.05, {1, 1, 1, 1});
    line(parts_.lines, 2, {{0, -hy}, {0, hy}}, 0.002, 0.05, {1, 1, 1, 1});
    for (const Vec2& l : s_.sensors.vision.landmarks)
      cylinder(parts_.cylinders, l.x, l.y, 0.3, 0, 0.1, 0.1, 0.6, {1.0, 0.84, 0.0, 1.0});
    entity(j_, t, "world", "field", 0, false, parts_);
    // The true robots and ball, locked to their frames on /tf.
    for (int k = 0; k < rec_.objects(); ++k) {
      parts_.clear();
      if (k == rec_.ball()) {
        const double r = s_.ball.radius;
        box(parts_.spheres, 0, 0, r, 0, 2 * r, 2 * r, 2 * r, kBallColor);
      } else {
        const double r = s_.robots.radius;
        cylinder(parts_.cylinders, 0, 0, 0.2, 0, 2 * r, 2 * r, 0.4, team_color(k));
        arrow(parts_.arrows, 0, 0, 0.42, 0, 1.6 * r, {1, 1, 1, 1});
        text(parts_.texts, 0, 0, 0.7, names_[k], {1, 1, 1, 1});
      }
      j_.raw(",");
      entity(j_, t, names_[k], "truth/" + names_[k], 0, true, parts_);
    }
    // The opponents, likewise, in their colour.
    for (const std::string& name : rec_.opponents) {
      parts_.clear();
      const double r = s_.opponents.radius;
      cylinder(parts_.cylinders, 0, 0, 0.2, 0, 2 * r, 2 * r, 0.4, kOpponentColor);
      arrow(parts_.arrows, 0, 0, 0.42, 0, 1.6 * r, {1, 1, 1, 1});
      text(parts_.texts, 0, 0, 0.7, name, {1, 1, 1, 1});
      j_.raw(",");
      entity(j_, t, name, "truth/" + name, 0, true, parts_);
    }
    j_.raw("]}");
    write(scene_, t);
  }

  // Each estimate on its own channel, each observer's opponent tracks on one (tracks_schema, when
  // with_tracks_), and at each estimate time a scene of the ghosts.
  void add_estimate_sources(std::uint16_t schema, std::uint16_t tracks_schema) {
    const int n = static_cast<int>(rec_.robots.size());
    std::vector<double> times;
    for (int o = 0; o < n; ++o) {
      if (with_tracks_) add_track_source(tracks_schema, o);
      for (int k = 0; k < rec_.objects(); ++k) {
        const auto& samples = rec_.estimate(o, k).samples();
        if (samples.empty()) continue;
        for (const auto& x : samples) times.push_back(x.t);
        const std::uint16_t ch = w_.add_channel(schema, "/estimates/" + names_[o] + "/" + names_[k], "json");
        sources_.push_back({0, samples.size(), [&samples](std::size_t i) { return to_ns(samples[i].t); },
                            [this, &samples, ch](std::size_t i) {
                              const auto& p = samples[i];
                              const std::uint64_t t = to_ns(p.t);
                              buf_.clear();
                              j_.raw("{\"timestamp\":")
                                  .time(t)
                                  .raw(",\"frame_id\":\"world\",\"pose\":")
                                  .pose(p.pose.p.x, p.pose.p.y, 0, p.pose.theta)
                                  .raw("}");
                              write(ch, t);
                            }});
      }
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    scene_times_ = std::move(times);
    pose_cursor_.assign(rec_.estimates.size(), 0);
    cov_cursor_.assign(rec_.covariances.size(), 0);
    report_cursor_.assign(rec_.robots.size(), 0);
    sources_.push_back({0, scene_times_.size(), [this](std::size_t i) { return to_ns(scene_times_[i]); },
                        [this](std::size_t i) { ghost_scene(scene_times_[i]); }});
  }

  // One observer's opponent tracks at each of its reports: /estimates/OBSERVER/opponents.
  void add_track_source(std::uint16_t schema, int o) {
    const auto& reports = rec_.opponent_reports[o];
    const std::uint16_t ch = w_.add_channel(schema, "/estimates/" + names_[o] + "/opponents", "json");
    sources_.push_back(
        {0, reports.size(), [&reports](std::size_t i) { return to_ns(reports[i].t); },
         [this, &reports, o, ch](std::size_t i) {
           const replay::OpponentReport& r = reports[i];
           const std::uint64_t t = to_ns(r.t);
           buf_.clear();
           j_.raw("{\"timestamp\":").time(t).raw(",\"observer\":").str(names_[o]).raw(",\"tracks\":[");
           for (std::size_t k = r.begin; k < r.end; ++k) {
             const replay::RecordedOpponentTrack& tr = rec_.opponent_tracks[k];
             j_.raw(k > r.begin ? ",{\"id\":" : "{\"id\":").integer(static_cast<std::uint64_t>(tr.id));
             j_.raw(",\"x\":")
                 .num(tr.p.x)
                 .raw(",\"y\":")
                 .num(tr.p.y)
                 .raw(",\"vx\":")
                 .num(tr.v.x)
                 .raw(",\"vy\":")
                 .num(tr.v.y);
             j_.raw(",\"cov_xx\":").num(tr.xx).raw(",\"cov_xy\":").num(tr.xy).raw(",\"cov_yy\":").num(tr.yy).raw("}");
           }
           j_.raw("]}");
           write(ch, t);
         }});
  }

  // The observer's report at this time (the cursors move forward only), or nullptr; *previous:
  // its report before, or nullptr.
  const replay::OpponentReport* report_at(int o, double time, const replay::OpponentReport** previous) {
    const auto& reports = rec_.opponent_reports[o];
    std::size_t& c = report_cursor_[o];
    while (c < reports.size() && reports[c].t < time) ++c;
    *previous = c > 0 ? &reports[c - 1] : nullptr;
    return c < reports.size() && reports[c].t == time ? &reports[c] : nullptr;
  }

  void track_id(int o, int id) {
    char b[16];
    std::snprintf(b, sizeof b, "%d", id);
    id_.assign("estimate/").append(names_[o]).append("/").append(run_layout::kOpponentTrackPrefix).append(b);
  }

  void ghost_scene(double time) {
    const std::uint64_t t = to_ns(time);
    buf_.clear();
    j_.raw("{\"deletions\":[");
    const int n = static_cast<int>(rec_.robots.size());
    // A track the observer reported last time and not now is gone: its entity is deleted.
    bool first = true;
    if (with_tracks_) {
      for (int o = 0; o < n; ++o) {
        const replay::OpponentReport* before = nullptr;
        const replay::OpponentReport* now = report_at(o, time, &before);
        if (!now || !before) continue;
        std::size_t k = now->begin;
        for (std::size_t i = before->begin; i < before->end; ++i) {
          const int id = rec_.opponent_tracks[i].id;
          while (k < now->end && rec_.opponent_tracks[k].id < id) ++k;
          if (k < now->end && rec_.opponent_tracks[k].id == id) continue;
          track_id(o, id);
          j_.raw(first ? "{\"timestamp\":" : ",{\"timestamp\":").time(t).raw(",\"type\":0,\"id\":").str(id_).raw("}");
          first = false;
        }
      }
    }
    j_.raw("],\"entities\":[");
    first = true;
    for (int o = 0; o < n; ++o) {
      for (int k = 0; k < rec_.objects(); ++k) {
        const std::size_t idx = static_cast<std::size_t>(o) * rec_.objects() + k;
        const auto& samples = rec_.estimates[idx].samples();
        std::size_t& c = pose_cursor_[idx];
        while (c < samples.size() && samples[c].t < time) ++c;
        if (c >= samples.size() || samples[c].t != time) continue;
        const Pose2& p = samples[c].pose;
        parts_.clear();
        const Rgba ghost = with_alpha(team_color(o), 0.35);
        if (k == rec_.ball()) {
          const double r = s_.ball.radius;
          box(parts_.spheres, p.p.x, p.p.y, r, 0, 2 * r, 2 * r, 2 * r, ghost);
        } else {
          const double r = s_.robots.radius;
          cylinder(parts_.cylinders, p.p.x, p.p.y, 0.2, 0, 2 * r, 2 * r, 0.4, ghost);
          arrow(parts_.arrows, p.p.x, p.p.y, 0.42, p.theta, 1.6 * r, with_alpha(team_color(o), 0.6));
        }
        if (rec_.has_covariances) {
          const auto& cov = rec_.covariances[idx].samples();
          std::size_t& cc = cov_cursor_[idx];
          while (cc < cov.size() && cov[cc].t < time) ++cc;
          if (cc < cov.size() && cov[cc].t == time) {
            double major, minor, angle;
            ellipse(cov[cc].xx, cov[cc].xy, cov[cc].yy, &major, &minor, &angle);
            cylinder(parts_.cylinders, p.p.x, p.p.y, 0.01, angle, std::max(major, 1e-3), std::max(minor, 1e-3), 0.005,
                     with_alpha(team_color(o), 0.25));
          }
        }
        if (!first) j_.raw(",");
        first = false;
        id_.assign("estimate/").append(names_[o]).append("/").append(names_[k]);
        // Gone a second after its last update unless replaced.
        entity(j_, t, "world", id_, 1000000000u, false, parts_);
      }
      if (with_tracks_) {
        const replay::OpponentReport* before = nullptr;
        if (const replay::OpponentReport* now = report_at(o, time, &before)) {
          for (std::size_t k = now->begin; k < now->end; ++k) {
            const replay::RecordedOpponentTrack& tr = rec_.opponent_tracks[k];
            parts_.clear();
            const double r = s_.opponents.radius;
            cylinder(parts_.cylinders, tr.p.x, tr.p.y, 0.2, 0, 2 * r, 2 * r, 0.4, with_alpha(team_color(o), 0.35));
            const double speed = std::hypot(tr.v.x, tr.v.y);
            if (speed > 1e-3)
              arrow(parts_.arrows, tr.p.x, tr.p.y, 0.42, std::atan2(tr.v.y, tr.v.x), 0.5 * speed,
                    with_alpha(team_color(o), 0.8));
            if (!std::isnan(tr.xx)) {
              double major, minor, angle;
              ellipse(tr.xx, tr.xy, tr.yy, &major, &minor, &angle);
              cylinder(parts_.cylinders, tr.p.x, tr.p.y, 0.01, angle, std::max(major, 1e-3), std::max(minor, 1e-3),
                       0.005, with_alpha(team_color(o), 0.25));
            }
            char label[16];
            std::snprintf(label, sizeof label, "#%d", tr.id);
            text(parts_.texts, tr.p.x, tr.p.y, 0.55, label, team_color(o));
            if (!first) j_.raw(",");
            first = false;
            track_id(o, tr.id);
            entity(j_, t, "world", id_, 1000000000u, false, parts_);
          }
        }
      }
    }
    j_.raw("]}");
    write(ghosts_, t);
  }

  void add_particle_sources(std::uint16_t schema) {
    const int n = static_cast<int>(rec_.robots.size());
    for (int o = 0; o < n; ++o) {
      for (int k = 0; k < rec_.objects(); ++k) {
        const auto& clouds = rec_.clouds_of(o, k);
        if (clouds.empty()) continue;
        const std::uint16_t ch = w_.add_channel(schema, "/particles/" + names_[o] + "/" + names_[k], "json");
        sources_.push_back({0, clouds.size(), [&clouds](std::size_t i) { return to_ns(clouds[i].t); },
                            [this, &clouds, ch](std::size_t i) {
                              const auto& c = clouds[i];
                              const std::uint64_t t = to_ns(c.t);
                              buf_.clear();
                              j_.raw("{\"timestamp\":").time(t).raw(",\"frame_id\":\"world\",\"poses\":[");
                              for (std::size_t p = c.begin; p < c.end; ++p) {
                                if (p > c.begin) j_.raw(",");
                                j_.raw("{\"position\":{\"x\":")
                                    .num(rec_.particles[p].x)
                                    .raw(",\"y\":")
                                    .num(rec_.particles[p].y)
                                    .raw(",\"z\":0.02}")
                                    .raw(",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}");
                              }
                              j_.raw("]}");
                              write(ch, t);
                            }});
      }
    }
  }

  int robot_index(const CsvTable& t, std::size_t row, std::size_t col) const {
    const std::string_view v = t.text(row, col);
    for (int i = 0; i < static_cast<int>(rec_.robots.size()); ++i)
      if (rec_.robots[i] == v) return i;
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': '" + std::string(v) +
                     "' is not one of the scenario's robots");
  }

  template <class Schema>
  void add_error_source(const std::string& path, const Schema& json) {
    errors_ = CsvTable::read(path, run_layout::errors_columns());
    const CsvTable& e = errors_;
    const std::size_t ct = e.column("t"), co = e.column("observer"), cg = e.column("target"), cq = e.column("quantity"),
                      cv = e.column("error");
    const std::uint16_t schema = json("wmsim.ErrorSample", kErrorSchema);
    std::vector<double> times(e.rows());
    error_channel_.resize(e.rows());
    std::map<std::string, std::uint16_t, std::less<>> channels;
    std::string topic;
    for (std::size_t r = 0; r < e.rows(); ++r) {
      times[r] = time_cell(e, r, ct);
      robot_index(e, r, co);
      const std::string_view target = e.text(r, cg), quantity = e.text(r, cq);
      const bool known_target = target == "self" || std::find(names_.begin(), names_.end(), target) != names_.end() ||
                                (target == "opponents" && !rec_.opponents.empty());
      if (!known_target)
        throw InputError(where(e, r) + "column 'target': '" + std::string(target) +
                         (rec_.opponents.empty() ? "' is not self, ball or a robot of the scenario"
                                                 : "' is not self, ball, a robot of the scenario or opponents"));
      if (quantity.empty() ||
          !std::all_of(quantity.begin(), quantity.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; }))
        throw InputError(where(e, r) + "column 'quantity': '" + std::string(quantity) + "' is not a quantity's name");
      optional_number(e, r, cv);
      topic.assign("/errors/").append(e.text(r, co)).append("/").append(target).append("/").append(quantity);
      auto it = channels.find(topic);
      if (it == channels.end()) it = channels.emplace(topic, w_.add_channel(schema, topic, "json")).first;
      error_channel_[r] = it->second;
    }
    error_times_ = std::move(times);
    error_order_ = time_order(error_times_);
    sources_.push_back({0, error_order_.size(), [this](std::size_t i) { return to_ns(error_times_[error_order_[i]]); },
                        [this, cv](std::size_t i) {
                          const std::size_t r = error_order_[i];
                          const std::uint64_t t = to_ns(error_times_[r]);
                          buf_.clear();
                          j_.raw("{\"error\":").num(errors_.number(r, cv, true)).raw("}");
                          write(error_channel_[r], t);
                        }});
  }

  template <class Schema>
  void add_sensor_source(const std::string& path, const Schema& json) {
    sensors_ = CsvTable::read(path, run_layout::sensors_columns());
    const CsvTable& t = sensors_;
    const std::size_t ct = t.column("t"), cr = t.column("robot");
    const std::uint16_t schema = json("wmsim.SensorReading", kSensorSchema);
    std::vector<std::uint16_t> per_robot(rec_.robots.size(), 0);
    for (std::size_t i = 0; i < rec_.robots.size(); ++i)
      per_robot[i] = w_.add_channel(schema, "/sensors/" + rec_.robots[i], "json");
    sensor_times_.resize(t.rows());
    sensor_channel_.resize(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
      sensor_times_[r] = time_cell(t, r, ct);
      sensor_channel_[r] = per_robot[static_cast<std::size_t>(robot_index(t, r, cr))];
    }
    sensor_order_ = time_order(sensor_times_);
    sensor_cols_ = {t.column("x"),      t.column("y"),      t.column("theta"),
                    t.column("true_x"), t.column("true_y"), t.column("true_theta")};
    const std::size_t ck = t.column("kind");
    sources_.push_back({0, sensor_order_.size(),
                        [this](std::size_t i) { return to_ns(sensor_times_[sensor_order_[i]]); },
                        [this, ck](std::size_t i) {
                          static constexpr const char* kKeys[6] = {"x", "y", "theta", "true_x", "true_y", "true_theta"};
                          const std::size_t r = sensor_order_[i];
                          const std::uint64_t t = to_ns(sensor_times_[r]);
                          buf_.clear();
                          j_.raw("{\"kind\":").str(sensors_.text(r, ck));
                          for (int c = 0; c < 6; ++c) {
                            j_.raw(",\"").raw(kKeys[c]).raw("\":").num(optional_number(sensors_, r, sensor_cols_[c]));
                          }
                          j_.raw("}");
                          write(sensor_channel_[r], t);
                        }});
  }

  void add_message_source(std::uint16_t schema) {
    const std::uint16_t ch = w_.add_channel(schema, "/messages", "json");
    sources_.push_back(
        {0, rec_.messages.size(), [this](std::size_t i) { return to_ns(rec_.messages[i].sent_t); },
         [this, ch](std::size_t i) {
           const auto& m = rec_.messages[i];
           const std::uint64_t t = to_ns(m.sent_t);
           buf_.clear();
           j_.raw("{\"sender\":").str(rec_.robots[m.sender]).raw(",\"receiver\":").str(rec_.robots[m.receiver]);
           j_.raw(",\"network_state\":").str(enum_name(m.state));
           j_.raw(",\"delivered\":").raw(m.delivered ? "true" : "false");
           const double nan = std::nan("");
           j_.raw(",\"latency_s\":").num(m.delivered ? m.latency_s : nan);
           j_.raw(",\"delivered_t\":").num(m.delivered ? m.sent_t + m.latency_s : nan).raw("}");
           write(ch, t);
         }});
  }

  // Each robot's inbox (replay::inbox_at, what the replay's --focus panel shows) at each of its
  // truth times: /inbox/ROBOT.
  void add_inbox_sources(std::uint16_t schema) {
    for (int k = 0; k < rec_.ball(); ++k) {
      const std::uint16_t ch = w_.add_channel(schema, "/inbox/" + rec_.robots[k], "json");
      const auto& samples = rec_.truth[k].samples();
      sources_.push_back(
          {0, samples.size(), [&samples](std::size_t i) { return to_ns(samples[i].t); },
           [this, &samples, k, ch](std::size_t i) {
             const double now = samples[i].t;
             replay::inbox_at(rec_, k, now, replay::kInboxRows, replay::kInboxLookbackS, &waiting_, &done_);
             buf_.clear();
             j_.raw("{\"robot\":").str(rec_.robots[k]).raw(",\"waiting\":[");
             for (std::size_t w = 0; w < waiting_.size(); ++w) {
               const auto& m = rec_.messages[waiting_[w]];
               j_.raw(w ? ",{\"sender\":" : "{\"sender\":").str(rec_.robots[m.sender]);
               j_.raw(",\"sent_t\":").num(m.sent_t).raw(",\"age_s\":").num(now - m.sent_t);
               j_.raw(",\"latency_s\":").num(m.latency_s).raw("}");
             }
             j_.raw("],\"oldest_age_s\":")
                 .num(waiting_.empty() ? std::nan("") : now - rec_.messages[waiting_.front()].sent_t)
                 .raw(",\"last\":[");
             for (std::size_t d = 0; d < done_.size(); ++d) {
               const auto& m = rec_.messages[done_[d].message];
               j_.raw(d ? ",{\"sender\":" : "{\"sender\":").str(rec_.robots[m.sender]);
               j_.raw(",\"sent_t\":").num(m.sent_t).raw(",\"lost\":").raw(m.delivered ? "false" : "true");
               j_.raw(",\"latency_s\":").num(m.delivered ? m.latency_s : std::nan("")).raw("}");
             }
             j_.raw("]}");
             write(ch, to_ns(now));
           }});
    }
  }

  // Every source's messages by log time; ties go to the source added first, then to row order.
  void merge() {
    using Item = std::pair<std::uint64_t, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (std::size_t i = 0; i < sources_.size(); ++i)
      if (sources_[i].next < sources_[i].end) heap.emplace(sources_[i].time(0), i);
    while (!heap.empty()) {
      const std::size_t i = heap.top().second;
      heap.pop();
      Source& src = sources_[i];
      src.emit(src.next);
      if (++src.next < src.end) heap.emplace(src.time(src.next), i);
    }
  }

  const Scenario& s_;
  const Recording& rec_;
  mcap::Writer& w_;
  std::string buf_, id_;
  Json j_;
  Parts parts_;
  std::vector<std::string> names_;
  std::vector<std::size_t> waiting_;      ///< one inbox's messages in flight (reused)
  std::vector<replay::InboxEvent> done_;  ///< and its latest arrivals and losses
  std::uint16_t scene_ = 0, ghosts_ = 0, tf_ = 0;
  std::vector<Source> sources_;
  std::vector<double> scene_times_;
  std::vector<std::size_t> pose_cursor_, cov_cursor_, report_cursor_;
  bool with_tracks_ = false;  ///< opponent tracks exported (/estimates/OBSERVER/opponents, their ghosts)
  CsvTable errors_, sensors_;
  std::vector<double> error_times_, sensor_times_;
  std::vector<std::uint32_t> error_order_, sensor_order_;
  std::vector<std::uint16_t> error_channel_, sensor_channel_;
  std::array<std::size_t, 6> sensor_cols_{};
};

}  // namespace

McapExportStats export_run_mcap(const std::string& run_dir, const std::string& out_path, std::size_t chunk_bytes) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(run_dir + ": no such run folder");
  // The run stays whole while it is read: a new run into the folder waits for this.
  const FolderLock hold = hold_for_reading(run_dir, "run");
  if (!fs::is_regular_file(dir / run_layout::kSummary, ec))
    throw InputError(run_dir + ": not a finished run (no " + std::string(run_layout::kSummary) +
                     "); only a run that ran to its end can be exported");
  if (!fs::is_regular_file(dir / run_layout::kTruth, ec))
    throw InputError(run_dir + ": no " + std::string(run_layout::kTruth) +
                     "; the run was recorded below level errors (record it with --record errors or more to export it)");
  replay::require_whole_run(run_dir);
  // A run of a plugin's variant exports without the plugin: the variant its summary names is taken as recorded.
  for (const SummaryRow& row : read_summary_csv((dir / run_layout::kSummary).string()))
    if (!find_variant(row.variant)) register_variant({row.variant, "", "", "", true, "the recorded run's variant"});
  const Scenario scenario = load_scenario_file((dir / run_layout::kScenario).string());
  const Recording rec = replay::read_recording(run_dir, scenario);

  const fs::path out(out_path);
  if (out.has_parent_path()) {
    fs::create_directories(out.parent_path(), ec);
    if (ec) throw InputError(out.parent_path().string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  // A temporary name of this writer's own (two exports to one file never share one), removed if
  // the export is interrupted; the finished file replaces FILE.mcap whole.
  const std::string partial = out_path + ".partial-" + std::to_string(::getpid());
  const PartialFileGuard guard(partial);
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  if (!f) throw std::runtime_error(partial + ": cannot create (" + std::string(std::strerror(errno)) + ")");
  McapExportStats stats;
  try {
    mcap::FileOutput file(f, partial);
    mcap::Writer w(file, {"", "wmsim", chunk_bytes, "zstd", 3});
    Exporter(scenario, rec, w).run(run_dir);
    w.finish();
    stats.messages = w.message_count();
    stats.chunks = w.chunk_count();
    stats.channels = w.channel_count();
    stats.bytes = file.offset();
    if (std::fclose(f) != 0) {
      f = nullptr;
      throw std::runtime_error(partial + ": cannot write (" + std::string(std::strerror(errno)) + ")");
    }
    f = nullptr;
    fs::rename(partial, out_path);
  } catch (...) {
    if (f) std::fclose(f);
    fs::remove(partial, ec);
    throw;
  }
  return stats;
}

}  // namespace wmsim
