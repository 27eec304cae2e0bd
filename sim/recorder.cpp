#include "sim/recorder.hpp"

#include <filesystem>

#include "model/run_layout.hpp"

namespace wmsim {

namespace fs = std::filesystem;

Recorder::Recorder(const std::string& dir_text, RecordLevel level, const Scenario& s) {
  const fs::path dir(dir_text);
  for (const RobotSpec& r : s.robots.team) names_.push_back(r.name);
  if (level >= RecordLevel::errors) {
    truth_ = std::make_unique<CsvWriter>((dir / run_layout::kTruth).string(), run_layout::truth_columns());
  }
  if (level >= RecordLevel::full) {
    sensors_ = std::make_unique<CsvWriter>((dir / run_layout::kSensors).string(), run_layout::sensors_columns());
    messages_ = std::make_unique<CsvWriter>((dir / run_layout::kMessages).string(), run_layout::messages_columns());
  }
  if (level >= RecordLevel::particles) {
    particles_ = std::make_unique<CsvWriter>((dir / run_layout::kParticles).string(), run_layout::particles_columns());
  }
  if (level >= RecordLevel::errors) {
    estimates_ = std::make_unique<CsvWriter>((dir / run_layout::kEstimates).string(), run_layout::estimates_columns());
  }
}

void Recorder::particles(double t, RobotId observer, const std::vector<ParticleSample>& cloud) {
  if (!particles_) return;
  CsvWriter& w = *particles_;
  for (std::size_t a = 0; a < cloud.size();) {
    std::size_t b = a;
    while (b < cloud.size() && cloud[b].filter == cloud[a].filter) ++b;
    const std::size_t n = b - a, step = (n + kParticlesPerFilter - 1) / kParticlesPerFilter;
    const std::size_t kept = (n + step - 1) / step;
    const int f = cloud[a].filter;
    const std::string& filter = f == ParticleSample::kSelf ? self_ : f == ParticleSample::kBall ? ball_ : name(f);
    for (std::size_t i = a; i < b; i += step) {
      w.cell(t)
          .cell(name(observer))
          .cell(filter)
          .cell(cloud[i].x)
          .cell(cloud[i].y)
          .cell(1.0 / static_cast<double>(kept));
      w.end_row();
    }
    a = b;
  }
}

void Recorder::estimate(double t, RobotId observer, const std::string& object, const ObjectEstimate& e) {
  if (!estimates_ || !e.valid) return;
  CsvWriter& w = *estimates_;
  w.cell(t).cell(name(observer)).cell(object).cell(e.pose.p.x).cell(e.pose.p.y).cell(e.pose.theta);
  w.cell(e.velocity_in_field.x).cell(e.velocity_in_field.y).cell(e.omega);
  // The covariance, field frame; empty where not reported (and the heading blocks of the ball
  // and of opponent tracks, which have no heading).
  const bool robot = object != ball_ && !run_layout::is_opponent_track(object);
  const auto maybe = [&](bool has, double x) -> CsvWriter& { return has ? w.cell(x) : w.empty(); };
  const Covariance& c = e.covariance;
  const bool has = e.has_covariance;
  maybe(has, c.xx);
  maybe(has, c.xy);
  maybe(has, c.yy);
  maybe(has && robot, c.theta);
  maybe(has, c.vxvx);
  maybe(has, c.vxvy);
  maybe(has, c.vyvy);
  maybe(has && robot, c.omega);
  maybe(has && robot, c.xtheta);
  maybe(has && robot, c.ytheta);
  w.end_row();
}

void Recorder::truth(double t, const std::string& object, const BodyState& b) {
  if (!truth_) return;
  CsvWriter& w = *truth_;
  w.cell(t).cell(object).cell(b.pose.p.x).cell(b.pose.p.y).cell(b.pose.theta);
  w.cell(b.velocity_in_field.x).cell(b.velocity_in_field.y).cell(b.omega);
  w.end_row();
}

void Recorder::sensors(double t, const SensorFrame& f, const SensorTruth& tr) {
  if (!sensors_) return;
  CsvWriter& w = *sensors_;
  const std::string& robot = name(f.robot);
  w.cell(t).cell(robot).cell("odometry").cell(f.odometry.p.x).cell(f.odometry.p.y).cell(f.odometry.theta);
  w.cell(tr.odometry.p.x).cell(tr.odometry.p.y).cell(tr.odometry.theta);
  w.end_row();
  w.cell(t).cell(robot).cell("compass").empty().empty().cell(f.compass).empty().empty().cell(tr.compass);
  w.end_row();
  auto point = [&](const char* kind, Vec2 m, Vec2 truth) {
    w.cell(t).cell(robot).cell(kind).cell(m.x).cell(m.y).empty().cell(truth.x).cell(truth.y).empty();
    w.end_row();
  };
  for (std::size_t i = 0; i < f.landmarks.size(); ++i) point("landmark", f.landmarks[i], tr.landmarks[i]);
  for (std::size_t i = 0; i < f.teammates.size(); ++i) point("teammate", f.teammates[i], tr.teammates[i]);
  for (std::size_t i = 0; i < f.opponents.size(); ++i) point("opponent", f.opponents[i], tr.opponents[i]);
  if (f.ball_seen) point("ball", f.ball, tr.ball);
}

void Recorder::message(TimeNs sent, RobotId sender, const Delivery& d) {
  if (!messages_) return;
  CsvWriter& w = *messages_;
  w.cell(to_seconds(sent)).cell(name(sender)).cell(name(d.receiver)).cell(to_string(d.state)).cell(d.delivered ? 1 : 0);
  if (d.delivered) {
    w.cell(to_seconds(d.arrival_ns - sent));
  } else {
    w.empty();
  }
  w.end_row();
}

void Recorder::commit() {
  for (auto* w : {truth_.get(), sensors_.get(), messages_.get(), estimates_.get(), particles_.get()})
    if (w) w->commit();
}

}  // namespace wmsim
