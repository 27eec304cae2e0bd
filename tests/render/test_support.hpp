#pragma once
// Hand-built recordings for the renderer's tests (the CSV files of DESIGN.md "Files of a run"),
// written with the project's CsvWriter, and an ffprobe reader.

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "base/csv.hpp"
#include "base/geometry.hpp"
#include "model/params.hpp"
#include "tests/support/files.hpp"

namespace wmsim::render::testing {

namespace fs = std::filesystem;

inline fs::path fresh_dir(const std::string& name) { return test_support::fresh_test_dir("render/" + name); }

// Robot i drives a circle of radius 1 m about (-2 + 2i, 0.5 (-1)^i); the ball a slow ellipse.
inline Pose2 robot_truth(int i, double t) {
  const double w = 0.6 + 0.1 * i, a = w * t + i;
  const Vec2 c{-2.0 + 2.0 * i, 0.5 * (i % 2 == 0 ? 1.0 : -1.0)};
  return {{c.x + std::cos(a), c.y + std::sin(a)}, wrap_angle(a + kPi / 2)};
}
inline Vec2 ball_truth(double t) { return {1.5 * std::cos(0.3 * t), 1.0 * std::sin(0.45 * t) - 1.0}; }
// A deterministic estimate error that varies with observer, object and time.
inline Vec2 estimate_error(int observer, int object, double t) {
  return {0.12 * std::sin(1.3 * t + observer + 2 * object), 0.08 * std::cos(0.9 * t + 3 * observer + object)};
}

struct RunContent {
  double duration = 2.0;  ///< s
  bool estimates = true;
  bool sensors = true;
  bool messages = true;
  bool particles = false;
};

// Writes a recording of the scenario's team (3 robots by default) at the scenario's period.
inline void write_run(const fs::path& dir, const Scenario& sc, const RunContent& c = {}) {
  const auto& team = sc.robots.team;
  const int n = static_cast<int>(team.size());
  const int steps = static_cast<int>(std::lround(c.duration / sc.period));
  auto pose_of = [&](int k, double t) { return k < n ? robot_truth(k, t) : Pose2{ball_truth(t), 0.0}; };
  auto name_of = [&](int k) { return k < n ? team[k].name : std::string("ball"); };
  {
    CsvWriter w((dir / "truth.csv").string(), {"t", "object", "x", "y", "theta", "vx", "vy", "omega"});
    for (int s = 0; s <= steps; ++s) {
      const double t = s * sc.period;
      for (int k = 0; k <= n; ++k) {
        const Pose2 p = pose_of(k, t);
        w.cell(t).cell(name_of(k)).cell(p.p.x).cell(p.p.y).cell(p.theta).cell(0.0).cell(0.0).cell(0.0);
        w.end_row();
      }
    }
    w.commit();
  }
  if (c.estimates) {
    CsvWriter w((dir / "estimates.csv").string(), {"t", "observer", "object", "x", "y", "theta", "vx", "vy", "omega"});
    for (int s = 0; s <= steps; ++s) {
      const double t = s * sc.period;
      for (int o = 0; o < n; ++o)
        for (int k = 0; k <= n; ++k) {
          const Pose2 p = pose_of(k, t);
          const Vec2 e = estimate_error(o, k, t);
          w.cell(t).cell(team[o].name).cell(name_of(k)).cell(p.p.x + e.x).cell(p.p.y + e.y).cell(p.theta + 0.1);
          w.cell(0.0).cell(0.0).cell(0.0);
          w.end_row();
        }
    }
    w.commit();
  }
  if (c.sensors) {
    CsvWriter w((dir / "sensors.csv").string(),
                {"t", "robot", "kind", "x", "y", "theta", "true_x", "true_y", "true_theta"});
    for (int s = 0; s <= steps; ++s) {
      const double t = s * sc.period;
      for (int r = 0; r < n; ++r) {
        const Pose2 me = robot_truth(r, t);
        w.cell(t).cell(team[r].name).cell("odometry").cell(0.01).cell(0.0).cell(0.001).cell(0.01).cell(0.0).cell(0.001);
        w.end_row();
        w.cell(t).cell(team[r].name).cell("compass").empty().empty().cell(me.theta).empty().empty().cell(me.theta);
        w.end_row();
        auto seen = [&](const char* kind, Vec2 p_field) {
          const Vec2 rel = to_frame(me, p_field);
          if (norm(rel) > sc.sensors.vision.range) return;
          w.cell(t).cell(team[r].name).cell(kind).cell(rel.x + 0.02).cell(rel.y - 0.02).empty();
          w.cell(rel.x).cell(rel.y).empty();
          w.end_row();
        };
        for (const Vec2& l : sc.sensors.vision.landmarks) seen("landmark", l);
        seen("ball", ball_truth(t));
        for (int o = 0; o < n; ++o)
          if (o != r) seen("teammate", robot_truth(o, t).p);
      }
    }
    w.commit();
  }
  if (c.messages) {
    CsvWriter w((dir / "messages.csv").string(),
                {"sent_t", "sender", "receiver", "network_state", "delivered", "latency"});
    int count = 0;
    for (int s = 0; s <= steps; ++s) {
      const double t = s * sc.period;
      // Bad state for the middle third of the run: long latencies and frequent losses.
      const bool bad = t >= c.duration / 3 && t < 2 * c.duration / 3;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          if (a == b) continue;
          const bool lost = bad ? (count % 3 == 0) : (count % 20 == 0);
          ++count;
          w.cell(t).cell(team[a].name).cell(team[b].name).cell(bad ? "bad" : "good").cell(lost ? 0 : 1);
          if (lost)
            w.empty();
          else
            w.cell(bad ? 0.25 : 0.035);
          w.end_row();
        }
    }
    w.commit();
  }
  if (c.particles) {
    CsvWriter w((dir / "particles.csv").string(), {"t", "observer", "filter", "x", "y", "weight"});
    for (int s = 0; s <= steps; s += 2) {
      const double t = s * sc.period;
      for (int o = 0; o < n; ++o)
        for (int k = 0; k <= n; ++k) {
          const Vec2 centre = pose_of(k, t).p + estimate_error(o, k, t);
          const std::string filter = k == o ? "self" : name_of(k);
          for (int i = 0; i < 60; ++i) {
            const double a = 2.399963 * i, r = 0.03 * std::sqrt(i + 0.5);  // a sunflower spiral
            w.cell(t).cell(team[o].name).cell(filter).cell(centre.x + r * std::cos(a)).cell(centre.y + r * std::sin(a));
            w.cell(1.0 / 60);
            w.end_row();
          }
        }
    }
    w.commit();
  }
}

inline void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// ffprobe's view of a video's first stream: codec_name, pix_fmt, width, height, nb_read_frames,
// color_space, color_range, and the container's duration; empty when ffprobe fails.
inline std::map<std::string, std::string> probe(const fs::path& video) {
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames,color_space,color_range:format=duration "
      "-of default=noprint_wrappers=1 '" +
      video.string() + "' 2>&1";
  std::map<std::string, std::string> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const auto eq = s.find('=');
    if (eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  if (pclose(p) != 0) out.clear();
  return out;
}

// The MP4's top-level boxes in file order (ftyp, moov, mdat, ...).
inline std::string top_level_boxes(const fs::path& video) {
  std::ifstream in(video, std::ios::binary);
  std::string order;
  unsigned char h[8];
  while (in.read(reinterpret_cast<char*>(h), 8)) {
    std::uint64_t size = (std::uint64_t{h[0]} << 24) | (h[1] << 16) | (h[2] << 8) | h[3];
    const std::string type(reinterpret_cast<char*>(h + 4), 4);
    std::uint64_t header = 8;
    if (size == 1) {
      unsigned char ext[8];
      if (!in.read(reinterpret_cast<char*>(ext), 8)) break;
      size = 0;
      for (unsigned char b : ext) size = (size << 8) | b;
      header = 16;
    }
    order += (order.empty() ? "" : ",") + type;
    if (size < header) break;
    in.seekg(static_cast<std::streamoff>(size - header), std::ios::cur);
  }
  return order;
}

}  // namespace wmsim::render::testing
