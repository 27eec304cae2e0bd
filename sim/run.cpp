#include "sim/run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "base/phase_clock.hpp"
#include "base/thread_team.hpp"
#include "comms/delivery_queue.hpp"
#include "comms/network.hpp"
#include "comms/ns3_network.hpp"
#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "model/run_layout.hpp"
#include "model/run_phases.hpp"
#include "wmsim/types.hpp"
#include "estimators/world_model.hpp"
#include "eval/evaluator.hpp"
#include "eval/samples.hpp"
#include "physics/world.hpp"
#include "scenarios/scenario_io.hpp"
#include "sensors/sensors.hpp"
#include "sim/memory.hpp"
#include "sim/plugins.hpp"
#include "sim/provenance.hpp"
#include "sim/recorder.hpp"
#include "sim/supervisor.hpp"

namespace wmsim {

RecordLevel parse_record_level(const std::string& s) {
  if (const auto level = enum_from_name<RecordLevel>(s)) return *level;
  throw InputError("--record: '" + s + "' is not a record level; allowed: summary, samples, errors, full or particles");
}

namespace fs = std::filesystem;

namespace {

// What a robot knows before the match: the map, its start pose, the geometry.
WorldModelSetup world_model_setup(const Scenario& s, RobotId i) {
  WorldModelSetup setup;
  setup.self = i;
  setup.n_robots = static_cast<int>(s.robots.team.size());
  for (const RobotSpec& r : s.robots.team) setup.team_names.push_back(r.name);
  setup.landmarks = s.sensors.vision.landmarks;
  setup.initial_pose = s.robots.team[static_cast<std::size_t>(i)].start;
  setup.robot_radius = s.robots.radius;
  setup.ball_radius = s.ball.radius;
  setup.period_s = s.period;
  setup.field_half_extent_lines = {0.5 * s.field.length, 0.5 * s.field.width};
  setup.field_half_extent_walls = {s.field.wall_half_x(), s.field.wall_half_y()};
  setup.seed = s.seed;
  return setup;
}

// Robot i's world model. A plugin's factory answers for itself: what it throws, or a null model,
// is the plugin's failure, naming the plugin, the variant and the robot.
std::unique_ptr<WorldModelInterface> make_model(const Scenario& s, const EstimatorParams& params, int i,
                                                const std::string& plugin) {
  if (plugin.empty()) return make_world_model(params, world_model_setup(s, i));
  const std::string& robot = s.robots.team[static_cast<std::size_t>(i)].name;
  const std::string where = "plugin " + plugin + ": variant " + s.estimators.variant + ", robot " + robot;
  std::unique_ptr<WorldModelInterface> model;
  {
    const WatchedCall watched(watch_site(plugin, "variant " + s.estimators.variant, robot), "its factory", 0);
    try {
      model = make_world_model(params, world_model_setup(s, i));
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw PluginError(where + ", its factory: threw " + e.what());
    } catch (...) {
      throw PluginError(where + ", its factory: threw an unknown exception");
    }
  }
  if (!model) throw PluginError(where + ", its factory: made no world model (a null pointer)");
  return model;
}

RunResult run_in_process(const Scenario& scenario, const RunConfig& config) {
  // A scenario the machine cannot hold is refused before anything is allocated.
  check_run_memory(scenario, config.max_memory_bytes > 0 ? config.max_memory_bytes : default_memory_limit());
  check_run_time(scenario, config.max_time_s > 0 ? config.max_time_s : kDefaultRunTimeLimitS);
  // Build every component first: a scenario they refuse is bad input, and nothing is written yet.
  World world(scenario);
  const int n = world.robot_count();
  const int n_opp = world.opponent_count();
  std::vector<std::string> robot_names;
  for (const RobotSpec& r : scenario.robots.team) robot_names.push_back(r.name);
  Network network(scenario.network, robot_names, scenario.seed);
  // network.model ns3: the WiFi co-simulated, each message's fate known when ns-3 gets there.
  std::unique_ptr<Ns3Network> wifi;
  if (scenario.network.model == NetworkModel::ns3)
    wifi = std::make_unique<Ns3Network>(scenario.network, scenario.field, n, scenario.seed);
  std::vector<RobotSensors> sensors;
  std::vector<std::unique_ptr<WorldModelInterface>> models;
  sensors.reserve(static_cast<std::size_t>(n));
  models.reserve(static_cast<std::size_t>(n));
  const std::string variant_plugin = plugin_of(scenario.estimators.variant);
  // The world models get the plugins' own parameters with the estimators' (a plugin checked them).
  check_plugin_params(scenario);
  EstimatorParams estimator_params = scenario.estimators;
  estimator_params.plugin_params = scenario.plugins;
  for (int i = 0; i < n; ++i) {
    sensors.emplace_back(scenario, i);
    std::unique_ptr<WorldModelInterface> model = make_model(scenario, estimator_params, i, variant_plugin);
    // A plugin's world model answers for itself: its failures are reported as its own.
    if (const std::string& plugin = variant_plugin; !plugin.empty()) {
      model = guard_plugin_model(std::move(model), {plugin,
                                                    scenario.estimators.variant,
                                                    scenario.robots.team[static_cast<std::size_t>(i)].name,
                                                    config.plugin_call_budget_s,
                                                    {scenario.field.wall_half_x(), scenario.field.wall_half_y()}});
    }
    models.push_back(std::move(model));
  }

  const TimeNs period_ns = seconds_to_ns(scenario.period);
  const TimeNs step_ns = seconds_to_ns(scenario.physics_step);
  const long long steps_per_period = period_ns / step_ns;
  const long long periods = static_cast<long long>(seconds_to_ns(scenario.duration) / period_ns);
  const double period_s = to_seconds(period_ns);

  // The run is built in out_dir.partial and appears under out_dir only when complete.
  StagedFolder folder(config.out_dir, "run", run_layout::is_run_file);
  if (folder.waited_s() > 0 && folder.replaced()) {
    std::fprintf(stderr,
                 "wmsim: %s: waited %.1f s for another run writing it to finish; its result is replaced by this run\n",
                 folder.final_path().c_str(), folder.waited_s());
  }
  const fs::path dir(folder.path());
  const std::string scenario_yaml = scenario_to_yaml(scenario);
  write_file_atomically((dir / run_layout::kScenario).string(), scenario_yaml);
  // The code that made the run, beside what it was made from.
  write_file_atomically((dir / run_layout::kProvenance).string(),
                        provenance_yaml(run_identity(scenario, scenario_yaml)));
  Recorder rec(dir.string(), config.record, scenario);
  EvaluatorOptions eval_options;
  eval_options.robot_names = robot_names;
  eval_options.robot_radius = scenario.robots.radius;
  eval_options.params = scenario.evaluation;
  if (config.record >= RecordLevel::errors) eval_options.errors_csv_path = (dir / run_layout::kErrors).string();
  eval_options.expected_ticks = static_cast<std::size_t>(periods);
  eval_options.nees_series_period = nees_series_period(scenario.duration);
  // At record level summary the folder stays small whatever the duration: the sketches, and the
  // NEES series of at most 257 rows.
  eval_options.keep_samples = config.record >= RecordLevel::samples;
  eval_options.opponents = n_opp > 0;
  Evaluator evaluator(eval_options);

  std::vector<BodyState> robots(static_cast<std::size_t>(n));
  std::vector<BodyState> opponents(static_cast<std::size_t>(n_opp));
  std::vector<Vec2> true_opponents(static_cast<std::size_t>(n_opp)), tracks;
  std::string track_name;
  // Each robot's data of the current period: what it read, what it broadcasts, what it reports.
  // The robots' world models and sensors are independent within a period (each has its own
  // random streams), so their work is shared out over a team of threads; everything that orders
  // the run's outputs or draws from a shared stream (the network, the recorder, the evaluator)
  // stays on this thread, in robot order. Outputs are therefore the same for every team size.
  struct RobotPeriod {
    Pose2 wheel_odometry;
    SensorFrame frame;
    SensorTruth truth;
    TeammateMessage broadcast;
    Report report;
    std::vector<ParticleSample> cloud;
    std::vector<int> inbox;  // indices into `arrived`, in arrival order
  };
  std::vector<RobotPeriod> per_robot(static_cast<std::size_t>(n));
  // A plugin's model runs alone: nothing says its code may run beside itself.
  ThreadTeam team(run_uses_plugin(scenario) ? 1 : std::min(std::max(config.threads, 1), n));
  ThreadTeam::Gauge update_gauge{.always = config.always_share}, report_gauge{.always = config.always_share};
  std::vector<Delivery> deliveries;
  deliveries.reserve(static_cast<std::size_t>(n));
  DeliveryQueue<TeammateMessage> in_flight;
  // The messages due this period (their payloads stay in the queue until the period's updates
  // have read them).
  std::vector<DeliveryQueue<TeammateMessage>::Arrival> arrived;
  // Under ns-3: the arrivals of a period, the positions it moves the stations to.
  std::vector<Ns3Arrival> wifi_arrivals;
  std::vector<Vec2> positions(static_cast<std::size_t>(n));
  SettledMessage settled;
  // Records every message settled by now_ns (all of them at the end), in the order sent.
  auto record_settled = [&](TimeNs now_ns) {
    while (wifi->pop_settled(now_ns, settled)) {
      const ScopedPhase rp(run_phase::recording);
      for (const Delivery& d : settled.deliveries) rec.message(settled.sent_ns, settled.sender, d);
    }
  };
  const bool record_particles = config.record >= RecordLevel::particles;
  const std::string ball_name = "ball";
  Hidden hidden;
  hidden.robots.assign(static_cast<std::size_t>(n), false);
  hidden.opponents.assign(static_cast<std::size_t>(n_opp), false);
  // An event's object: robot i (i), opponent k (-2 - k) or the ball (-1).
  auto object_index = [&](const std::string& name) {
    for (int i = 0; i < n; ++i)
      if (scenario.robots.team[static_cast<std::size_t>(i)].name == name) return i;
    for (int k = 0; k < n_opp; ++k)
      if (scenario.opponents.team[static_cast<std::size_t>(k)].name == name) return -2 - k;
    return -1;
  };

  RunResult result;
  for (long long k = 0;; ++k) {
    // Period tick at t = k * period: the world has been stepped up to t.
    const TimeNs t_ns = k * period_ns;
    const double t = to_seconds(t_ns);
    if (k > 0) {
      const ScopedPhase phase(run_phase::physics);
      world.tick_period(period_s);
    }
    // Scripted faults: teleports due since the previous tick happen now; hidden objects are
    // those whose hide window covers now.
    std::fill(hidden.robots.begin(), hidden.robots.end(), false);
    std::fill(hidden.opponents.begin(), hidden.opponents.end(), false);
    hidden.ball = false;
    for (const EventSpec& e : scenario.events) {
      const TimeNs at = seconds_to_ns(e.t);
      const int who = object_index(e.object);
      if (e.kind == EventKind::teleport && at > t_ns - period_ns && at <= t_ns) {
        // A body is never put into another: it lands at the free place nearest to `to`.
        if (who >= 0) {
          world.teleport_robot(who, {world.free_position(e.to.p, who), e.to.theta});
          sensors[static_cast<std::size_t>(who)].carried_to(world.robot(who).pose);
        } else if (who <= -2) {
          world.teleport_opponent(-2 - who, {world.free_position(e.to.p, world.opponent_body(-2 - who)), e.to.theta});
        } else {
          world.set_ball(world.free_position(e.to.p, -1), {0.0, 0.0});
        }
      } else if (e.kind == EventKind::hide && at <= t_ns && t_ns < at + seconds_to_ns(e.duration)) {
        if (who >= 0)
          hidden.robots[static_cast<std::size_t>(who)] = true;
        else if (who <= -2)
          hidden.opponents[static_cast<std::size_t>(-2 - who)] = true;
        else
          hidden.ball = true;
      }
    }
    for (int i = 0; i < n; ++i) robots[static_cast<std::size_t>(i)] = world.robot(i);
    for (int k = 0; k < n_opp; ++k) {
      opponents[static_cast<std::size_t>(k)] = world.opponent(k);
      true_opponents[static_cast<std::size_t>(k)] = opponents[static_cast<std::size_t>(k)].pose.p;
    }
    const BodyState ball = world.ball();
    {
      const ScopedPhase phase(run_phase::recording);
      for (int i = 0; i < n; ++i)
        rec.truth(t, scenario.robots.team[static_cast<std::size_t>(i)].name, robots[static_cast<std::size_t>(i)]);
      rec.truth(t, ball_name, ball);
      for (int k = 0; k < n_opp; ++k)
        rec.truth(t, scenario.opponents.team[static_cast<std::size_t>(k)].name, opponents[static_cast<std::size_t>(k)]);
    }

    // Messages that arrived since the previous tick, each robot's in arrival order.
    {
      const ScopedPhase phase(run_phase::messages);
      for (RobotPeriod& r : per_robot) r.inbox.clear();
      arrived.clear();
      if (wifi) {
        for (int i = 0; i < n; ++i) positions[static_cast<std::size_t>(i)] = robots[static_cast<std::size_t>(i)].pose.p;
        wifi_arrivals.clear();
        wifi->advance(t_ns, positions, wifi_arrivals);
        // The payloads are copied out before record_settled lets their messages go.
        for (const Ns3Arrival& a : wifi_arrivals) in_flight.push(a.arrival_ns, a.receiver, *a.payload);
        record_settled(t_ns);
      }
      DeliveryQueue<TeammateMessage>::Arrival a;
      while (in_flight.pop_due_shared(t_ns, a)) {
        per_robot[static_cast<std::size_t>(a.receiver)].inbox.push_back(static_cast<int>(arrived.size()));
        arrived.push_back(a);
      }
    }
    for (int i = 0; i < n; ++i) per_robot[static_cast<std::size_t>(i)].wheel_odometry = world.take_wheel_odometry(i);

    // Each robot takes its messages, senses and updates its world model.
    auto update = [&](int i) {
      const auto ui = static_cast<std::size_t>(i);
      RobotPeriod& r = per_robot[ui];
      {
        const ScopedPhase phase(run_phase::messages);
        for (const int m : r.inbox) models[ui]->on_message(in_flight.payload(arrived[static_cast<std::size_t>(m)]));
      }
      {
        const ScopedPhase phase(run_phase::sensors);
        sensors[ui].read(t_ns, robots, opponents, ball, r.wheel_odometry, hidden, r.frame, r.truth);
      }
      models[ui]->on_sensor_frame(r.frame, r.broadcast);
    };
    team.for_each(n, update, update_gauge);
    for (const auto& a : arrived) in_flight.release(a);

    // Each robot broadcasts, stamped with the sensor time, in robot order (the network's draws).
    for (int i = 0; i < n; ++i) {
      RobotPeriod& r = per_robot[static_cast<std::size_t>(i)];
      {
        const ScopedPhase phase(run_phase::recording);
        rec.sensors(t, r.frame, r.truth);
      }
      r.broadcast.sender = i;
      r.broadcast.stamp = r.frame.t;
      const ScopedPhase phase(run_phase::messages);
      if (wifi) {
        wifi->send(r.broadcast, t_ns, wire_bytes(r.broadcast));
        continue;
      }
      network.send(i, t_ns, deliveries);
      {
        const ScopedPhase rp(run_phase::recording);
        for (const Delivery& d : deliveries) rec.message(t_ns, i, d);
      }
      in_flight.push(deliveries, r.broadcast);
    }

    // Every robot's report (consistency.csv and estimates.csv score the covariances).
    auto report_of = [&](int i) {
      const auto ui = static_cast<std::size_t>(i);
      models[ui]->report(t_ns, true, per_robot[ui].report);
      if (record_particles) {
        const ScopedPhase rp(run_phase::recording);
        models[ui]->particles(per_robot[ui].cloud);
      }
    };
    team.for_each(n, report_of, report_gauge);

    // Reports, scored against the truth of now. An object without any data yet is not scored.
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const Report& report = per_robot[ui].report;
      const ScopedPhase phase(run_phase::evaluation);
      for (int j = 0; j < n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        const ObjectEstimate& e = j == i ? report.self : report.teammates[uj];
        {
          const ScopedPhase rp(run_phase::recording);
          rec.estimate(t, i, scenario.robots.team[uj].name, e);
        }
        if (k > 0 && e.valid) {
          evaluator.score_robot(t_ns, i, j, e.pose, e.velocity_in_field, e.omega, robots[uj].pose,
                                robots[uj].velocity_in_field, robots[uj].omega);
          if (e.has_covariance) {
            const Covariance& c = e.covariance;
            evaluator.score_robot_consistency(t_ns, i, j, e.pose, robots[uj].pose,
                                              {{c.xx, c.xy, c.yy}, c.theta, c.xtheta, c.ytheta});
          }
        }
      }
      {
        const ScopedPhase rp(run_phase::recording);
        rec.estimate(t, i, ball_name, report.ball);
      }
      // The opponents as a set: every track as object opponent:<id>, scored against the true
      // opponents when the scenario has any.
      tracks.clear();
      for (const OpponentTrack& o : report.opponents) {
        track_name.assign(run_layout::kOpponentTrackPrefix);
        track_name += std::to_string(o.id);
        const ScopedPhase rp(run_phase::recording);
        rec.estimate(t, i, track_name, o.estimate);
        if (o.estimate.valid) tracks.push_back(o.estimate.pose.p);
      }
      if (k > 0 && n_opp > 0) evaluator.score_opponents(t_ns, i, tracks, true_opponents);
      if (record_particles) {
        const ScopedPhase rp(run_phase::recording);
        rec.particles(t, i, per_robot[ui].cloud);
      }
      if (k > 0 && report.ball.valid) {
        evaluator.score_ball(t_ns, i, report.ball.pose.p, report.ball.velocity_in_field, ball.pose.p,
                             ball.velocity_in_field);
        if (report.ball.has_covariance) {
          const Covariance& c = report.ball.covariance;
          evaluator.score_ball_consistency(t_ns, i, report.ball.pose.p, report.ball.velocity_in_field, ball.pose.p,
                                           ball.velocity_in_field, {c.xx, c.xy, c.yy}, {c.vxvx, c.vxvy, c.vyvy});
        }
      }
    }

    result.periods = k;
    if (k == periods) break;
    if (config.should_stop && config.should_stop()) {
      // The recorders' and the folder's destructors remove the unfinished run.
      throw RunInterrupted("interrupted at t = " + format_number(t) + " s; the unfinished run was removed, " +
                           folder.final_path() + " was not written");
    }
    {
      const ScopedPhase phase(run_phase::physics);
      for (long long s = 0; s < steps_per_period; ++s) world.step();
    }
    result.physics_steps += steps_per_period;
  }
  // Under ns-3 the messages still in the air are settled (the world stands still meanwhile).
  if (wifi) {
    wifi->finish();
    record_settled(kNeverNs);
  }
  rec.commit();
  // summary.csv comes last: its presence marks the run as finished.
  result.summary = evaluator.finish(dir.string(), scenario.estimators.variant, enum_name(scenario.network.condition));
  folder.commit();
  return result;
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, const RunConfig& config) {
  // Plugin code runs in a child process the caller watches (sim/supervisor.hpp).
  if (config.supervise_plugins && run_uses_plugin(scenario)) return run_supervised(scenario, config, run_in_process);
  return run_in_process(scenario, config);
}

}  // namespace wmsim
