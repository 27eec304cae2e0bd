#pragma once
// The replay picture: the field and its walls, true robots, opponents and ball, each world model's
// estimates as ghosts in the observer's colour (with particles or the error to truth as a hint of
// uncertainty) and its opponent tracks as numbered diamonds, true opponents no track follows,
// vision range and detections, messages in flight, and a side panel with the time, the network
// state, estimate errors and a legend. Built on any RenderBackend.

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "model/params.hpp"
#include "render/backend.hpp"
#include "replay/inbox.hpp"
#include "replay/recording.hpp"

namespace wmsim::render {

// The recorded run the scene draws (replay/): its tables and inboxes, by their names here.
using namespace ::wmsim::replay;  // NOLINT(google-build-using-namespace)

inline constexpr Rgba kBackground{22, 26, 31, 255};   ///< outside the walls and the panel
inline constexpr Rgba kFieldLight{58, 140, 64, 255};  ///< the field's stripes, alternately
inline constexpr Rgba kFieldDark{52, 128, 58, 255};
inline constexpr Rgba kSurround{38, 96, 44, 255};  ///< between the field lines and the walls
inline constexpr Rgba kLostColour{235, 64, 52, 255};
inline constexpr Rgba kOpponentRim{214, 218, 226, 255};  ///< their outline, so the dark body stands out

struct SceneOptions {
  int focus = -1;      ///< robot whose world model is shown in full; -1: all robots alike
  double speed = 1.0;  ///< replay speed, shown in the panel
  std::string title;   ///< shown under the panel's heading (e.g. the run folder)
};

class ScenePainter {
 public:
  // A team of more than kCrowdedTeam robots is a crowd: every world model at once would be n^2
  // ghosts and n (n - 1) message lanes, a blur of millions of vertices a frame at 64 robots. The
  // view of all robots then shows each robot's own pose estimate (and its particles) only; with a
  // focus, that robot's world model in full and its own messages, the others' own estimates
  // faded. (11 a side, 110 lanes, is still drawn in full.)
  static constexpr std::size_t kCrowdedTeam = 12;
  ScenePainter(const Scenario& scenario, const Recording& recording, RenderBackend& backend, SceneOptions options);

  // Lays down the static layer (field, walls, landmarks, panel frame, legend); once per video.
  void draw_static();
  // Draws the frame at simulated time t (s) on top of the static layer.
  void draw_frame(double t);

  // Field coordinates (m) to pixels.
  Px to_px(Vec2 in_field) const {
    return {static_cast<float>(origin_x_ + in_field.x * scale_), static_cast<float>(origin_y_ - in_field.y * scale_)};
  }
  double px_per_m() const { return scale_; }

 private:
  float u(float base_px) const { return base_px * ui_; }        // sizes scale with the frame height
  float ts(float base_px) const { return base_px * text_ui_; }  // text too, but stays legible
  // The panel's error table: a row per robot while they fit (kMaxErrorRows), else the first ones,
  // the focus robot among them, and a last row saying how many more there are.
  static constexpr int kMaxErrorRows = 8;
  int error_rows() const {
    return rec_.has_estimates ? std::min(static_cast<int>(rec_.robots.size()), kMaxErrorRows) : 0;
  }
  // Robot i of the table's row r (row < error_rows()); -1: the "more" row.
  int error_row_robot(int row) const;
  bool crowded() const { return rec_.robots.size() > kCrowdedTeam; }
  // Whether observer's estimates of others than itself are drawn (its own always are).
  bool shows_whole_model(int observer) const { return !crowded() || observer == options_.focus; }
  // Whether robot i's vision and opponent tracks are drawn: the focus robot's, else every robot's
  // but a crowd's.
  bool shows_sensing(int i) const { return options_.focus < 0 ? !crowded() : i == options_.focus; }
  bool shows_tracks() const {
    return rec_.has_estimates && !rec_.opponents.empty();
  }  // the panel's tracks column, the untracked marks
  void dashed_line(Px a, Px b, float dash_px, float gap_px, float width_px, Rgba colour);
  void dashed_circle(Px c, float radius_px, int dashes, float phase, float width_px, Rgba colour);
  // Text; left-aligned text in the panel that would run past the frame's right margin (a long run
  // name, five-digit counts) is made smaller, down to 70 % of its size, then cut with an ellipsis.
  void label(Px baseline, const char* s, float size_px, Rgba colour, TextAlign align);
  void draw_field();
  void draw_walls();
  void draw_legend(float x, float y_top, float y_bottom);
  void draw_vision(double t, int robot, double alpha);
  void draw_messages(double t);
  bool message_dot(double t, const MessageRow& message, Px* dot);
  void draw_waiting_ages(double t);
  void draw_inbox(double t, float x, float right, float y);
  float inbox_height() const;
  void draw_truth(double t);
  void draw_body(Px c, float r, double theta, Rgba fill, Rgba rim, const char* name, float name_lift);
  void draw_untracked(double t);
  bool tracked(double t, Vec2 p) const;
  void draw_tracks(double t, int observer, double alpha);
  void draw_particles(double t, int observer, double alpha);
  void draw_estimates(double t, int observer, double alpha);
  void covariance_ellipse(Vec2 centre, const CovarianceTrack::Sample& c, Rgba col, double alpha);
  void draw_panel(double t);
  bool true_pose(double t, int object, Pose2* pose) const;

  const Scenario scenario_;  // a copy: the object never depends on the caller keeping its scenario alive
  const Recording& rec_;
  RenderBackend& out_;
  SceneOptions options_;
  double scale_ = 1.0;                      ///< px per m
  double origin_x_ = 0.0, origin_y_ = 0.0;  ///< px of the field's centre
  float ui_ = 1.0f;                         ///< frame height / 720
  float text_ui_ = 1.0f;                    ///< the same, but at least 0.8: smaller text is illegible
  float panel_x_ = 0.0f;                    ///< left edge of the side panel
  float panel_y_ = 0.0f;                    ///< where the panel's dynamic part starts
  // Scratch, sized once: no allocation per frame.
  std::vector<Px> dots_;
  std::vector<int> in_flight_;    ///< per ordered (sender, receiver) pair
  std::vector<double> lost_age_;  ///< per pair: age of its latest lost message, s
  // The focus robot's inbox at the frame's time (inbox_at).
  std::vector<std::size_t> waiting_;
  std::vector<InboxEvent> done_;
  // The opponent tracks' id labels placed so far in the frame (draw_tracks keeps them apart).
  struct PlacedLabel {
    Px p;     ///< left end of the baseline
    float w;  ///< px
  };
  std::vector<PlacedLabel> track_labels_;  // this frame's, cleared per frame (its capacity kept)
  std::string cut_;                        // label's text cut to fit
};

}  // namespace wmsim::render
