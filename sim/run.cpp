#include "sim/run.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "comms/delivery_queue.hpp"
#include "comms/network.hpp"
#include "core/csv.hpp"
#include "core/errors.hpp"
#include "core/files.hpp"
#include "core/messages.hpp"
#include "core/time.hpp"
#include "estimators/world_model.hpp"
#include "eval/evaluator.hpp"
#include "eval/samples.hpp"
#include "physics/world.hpp"
#include "scenarios/scenario_io.hpp"
#include "sensors/sensors.hpp"

namespace wmsim {

RecordLevel parse_record_level(const std::string& s) {
  if (s == "summary") return RecordLevel::summary;
  if (s == "errors") return RecordLevel::errors;
  if (s == "full") return RecordLevel::full;
  if (s == "particles") return RecordLevel::particles;
  throw InputError("--record: '" + s + "' is not a record level; allowed: summary, errors, full or particles");
}

const char* to_string(RecordLevel level) {
  switch (level) {
    case RecordLevel::summary: return "summary";
    case RecordLevel::errors: return "errors";
    case RecordLevel::full: return "full";
    case RecordLevel::particles: return "particles";
  }
  return "?";
}

namespace fs = std::filesystem;

namespace {

// The CSV recordings of a run, by record level.
class Recorder {
 public:
  Recorder(const fs::path& dir, RecordLevel level, const Scenario& s) : scenario_(s) {
    if (level >= RecordLevel::errors) {
      truth_ = std::make_unique<CsvWriter>((dir / "truth.csv").string(),
                                           std::vector<std::string>{"t", "object", "x", "y", "theta", "vx", "vy", "omega"});
    }
    if (level >= RecordLevel::full) {
      sensors_ = std::make_unique<CsvWriter>(
          (dir / "sensors.csv").string(),
          std::vector<std::string>{"t", "robot", "kind", "x", "y", "theta", "true_x", "true_y", "true_theta"});
      messages_ = std::make_unique<CsvWriter>(
          (dir / "messages.csv").string(),
          std::vector<std::string>{"sent_t", "sender", "receiver", "network_state", "delivered", "latency"});
    }
    if (level >= RecordLevel::particles) {
      particles_ = std::make_unique<CsvWriter>((dir / "particles.csv").string(),
                                               std::vector<std::string>{"t", "observer", "filter", "x", "y", "weight"});
    }
    if (level >= RecordLevel::errors) {
      estimates_ = std::make_unique<CsvWriter>(
          (dir / "estimates.csv").string(),
          std::vector<std::string>{"t", "observer", "object", "x", "y", "theta", "vx", "vy", "omega"});
    }
  }

  // Up to kParticlesPerFilter particles of each cloud: a systematic subsample (every k-th) of
  // the resampled, equally weighted particles, each with weight 1/count of what is written.
  static constexpr std::size_t kParticlesPerFilter = 40;
  void particles(double t, RobotId observer, const std::vector<ParticleSample>& cloud) {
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
        w.cell(t).cell(name(observer)).cell(filter).cell(cloud[i].x).cell(cloud[i].y).cell(1.0 / static_cast<double>(kept));
        w.end_row();
      }
      a = b;
    }
  }

  void estimate(double t, RobotId observer, const std::string& object, const ObjectEstimate& e) {
    if (!estimates_ || !e.valid) return;
    CsvWriter& w = *estimates_;
    w.cell(t).cell(name(observer)).cell(object).cell(e.pose.p.x).cell(e.pose.p.y).cell(e.pose.theta);
    w.cell(e.velocity_in_field.x).cell(e.velocity_in_field.y).cell(e.omega);
    w.end_row();
  }

  void truth(double t, const std::string& object, const BodyState& b) {
    if (!truth_) return;
    CsvWriter& w = *truth_;
    w.cell(t).cell(object).cell(b.pose.p.x).cell(b.pose.p.y).cell(b.pose.theta);
    w.cell(b.velocity_in_field.x).cell(b.velocity_in_field.y).cell(b.omega);
    w.end_row();
  }

  void sensors(double t, const SensorFrame& f, const SensorTruth& tr) {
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
    if (f.ball_seen) point("ball", f.ball, tr.ball);
  }

  void message(TimeNs sent, RobotId sender, const Delivery& d) {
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

  void commit() {
    for (auto* w : {truth_.get(), sensors_.get(), messages_.get(), estimates_.get(), particles_.get()})
      if (w) w->commit();
  }

 private:
  const std::string& name(RobotId i) const { return scenario_.robots.team[static_cast<std::size_t>(i)].name; }

  const Scenario& scenario_;
  std::unique_ptr<CsvWriter> truth_, sensors_, messages_, estimates_, particles_;
  const std::string self_ = "self", ball_ = "ball";
};

}  // namespace

namespace {

// What a robot knows before the match: the map, its start pose, the geometry.
WorldModelSetup world_model_setup(const Scenario& s, RobotId i) {
  WorldModelSetup setup;
  setup.self = i;
  setup.n_robots = static_cast<int>(s.robots.team.size());
  setup.landmarks = s.sensors.vision.landmarks;
  setup.initial_pose = s.robots.team[static_cast<std::size_t>(i)].start;
  setup.robot_radius = s.robots.radius;
  setup.ball_radius = s.ball.radius;
  setup.period_s = s.period;
  setup.field_half_extent_walls = {s.field.wall_half_x(), s.field.wall_half_y()};
  setup.seed = s.seed;
  return setup;
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, const RunConfig& config) {
  // Build every component first: a scenario they refuse is bad input, and nothing is written yet.
  World world(scenario);
  const int n = world.robot_count();
  Network network(scenario.network, n, scenario.seed);
  std::vector<RobotSensors> sensors;
  std::vector<WorldModel> models;
  sensors.reserve(static_cast<std::size_t>(n));
  models.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    sensors.emplace_back(scenario, i);
    models.emplace_back(scenario.estimators, world_model_setup(scenario, i));
  }

  const TimeNs period_ns = seconds_to_ns(scenario.period);
  const TimeNs step_ns = seconds_to_ns(scenario.physics_step);
  const long long steps_per_period = period_ns / step_ns;
  const long long periods = static_cast<long long>(seconds_to_ns(scenario.duration) / period_ns);
  const double period_s = to_seconds(period_ns);

  const fs::path dir(config.out_dir);
  fs::create_directories(dir);
  write_file_atomically((dir / "scenario.yaml").string(), scenario_to_yaml(scenario));
  Recorder rec(dir, config.record, scenario);
  EvaluatorOptions eval_options;
  for (const RobotSpec& r : scenario.robots.team) eval_options.robot_names.push_back(r.name);
  eval_options.robot_radius = scenario.robots.radius;
  eval_options.params = scenario.evaluation;
  if (config.record >= RecordLevel::errors) eval_options.errors_csv_path = (dir / "errors.csv").string();
  eval_options.expected_ticks = static_cast<std::size_t>(periods);
  Evaluator evaluator(eval_options);

  std::vector<BodyState> robots(static_cast<std::size_t>(n));
  SensorFrame frame;
  SensorTruth truth;
  TeammateMessage broadcast;
  std::vector<Delivery> deliveries;
  deliveries.reserve(static_cast<std::size_t>(n));
  DeliveryQueue<TeammateMessage> in_flight;
  DeliveryQueue<TeammateMessage>::Item arrived;
  Report report;
  std::vector<ParticleSample> cloud;
  const bool record_particles = config.record >= RecordLevel::particles;
  const std::string ball_name = "ball";
  Hidden hidden;
  hidden.robots.assign(static_cast<std::size_t>(n), false);
  auto object_index = [&](const std::string& name) {
    for (int i = 0; i < n; ++i)
      if (scenario.robots.team[static_cast<std::size_t>(i)].name == name) return i;
    return -1;  // the ball
  };

  RunResult result;
  for (long long k = 0;; ++k) {
    // Period tick at t = k * period: the world has been stepped up to t.
    const TimeNs t_ns = k * period_ns;
    const double t = to_seconds(t_ns);
    if (k > 0) world.tick_period(period_s);
    // Scripted faults: teleports due since the previous tick happen now; hidden objects are
    // those whose hide window covers now.
    std::fill(hidden.robots.begin(), hidden.robots.end(), false);
    hidden.ball = false;
    for (const EventSpec& e : scenario.events) {
      const TimeNs at = seconds_to_ns(e.t);
      const int who = object_index(e.object);
      if (e.kind == "teleport" && at > t_ns - period_ns && at <= t_ns) {
        if (who >= 0) {
          world.teleport_robot(who, e.to);
          sensors[static_cast<std::size_t>(who)].carried_to(world.robot(who).pose);
        } else {
          world.set_ball(e.to.p, {0.0, 0.0});
        }
      } else if (e.kind == "hide" && at <= t_ns && t_ns < at + seconds_to_ns(e.duration)) {
        if (who >= 0) hidden.robots[static_cast<std::size_t>(who)] = true;
        else hidden.ball = true;
      }
    }
    for (int i = 0; i < n; ++i) robots[static_cast<std::size_t>(i)] = world.robot(i);
    const BodyState ball = world.ball();
    for (int i = 0; i < n; ++i) rec.truth(t, scenario.robots.team[static_cast<std::size_t>(i)].name, robots[static_cast<std::size_t>(i)]);
    rec.truth(t, ball_name, ball);

    // Messages that arrived since the previous tick, in arrival order.
    while (in_flight.pop_due(t_ns, arrived)) models[static_cast<std::size_t>(arrived.receiver)].on_message(arrived.payload);

    // Each robot senses, updates its world model and broadcasts, stamped with the sensor time.
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      sensors[ui].read(t_ns, robots, ball, world.take_wheel_odometry(i), hidden, frame, truth);
      rec.sensors(t, frame, truth);
      models[ui].on_sensor_frame(frame, broadcast);
      network.send(i, t_ns, deliveries);
      for (const Delivery& d : deliveries) rec.message(t_ns, i, d);
      in_flight.push(deliveries, broadcast);
    }

    // Reports, scored against the truth of now. An object without any data yet is not scored.
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      models[ui].report(t_ns, report);
      for (int j = 0; j < n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        const ObjectEstimate& e = j == i ? report.self : report.teammates[uj];
        rec.estimate(t, i, scenario.robots.team[uj].name, e);
        if (k > 0 && e.valid) {
          evaluator.score_robot(t_ns, i, j, e.pose, e.velocity_in_field, e.omega, robots[uj].pose,
                                robots[uj].velocity_in_field, robots[uj].omega);
        }
      }
      rec.estimate(t, i, ball_name, report.ball);
      if (record_particles) {
        models[ui].particles(cloud);
        rec.particles(t, i, cloud);
      }
      if (k > 0 && report.ball.valid) {
        evaluator.score_ball(t_ns, i, report.ball.pose.p, report.ball.velocity_in_field, ball.pose.p, ball.velocity_in_field);
      }
    }

    result.periods = k;
    if (k == periods) break;
    if (config.should_stop && config.should_stop()) {
      // The recorders' destructors remove their .partial files; no summary.csv is written.
      throw RunInterrupted("interrupted at t = " + format_number(t) + " s; the run is unfinished (no summary.csv)");
    }
    for (long long s = 0; s < steps_per_period; ++s) world.step();
    result.physics_steps += steps_per_period;
  }
  rec.commit();
  // summary.csv comes last: its presence marks the run as finished.
  result.summary = evaluator.finish(dir.string(), scenario.estimators.variant, scenario.network.condition);
  return result;
}

}  // namespace wmsim
