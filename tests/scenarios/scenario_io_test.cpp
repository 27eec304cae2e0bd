#include "scenarios/scenario_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "base/errors.hpp"

namespace wmsim {
namespace {

// The message of the InputError that loading `yaml` raises (fails the test if none).
std::string load_error(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return "";
}

std::string override_error(const std::string& assignment) {
  Scenario s;
  try {
    apply_override(s, assignment);
    validate_scenario(s, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << assignment;
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(ScenarioIo, ShippedThesisScenarioIsTheDefaults) {
  const Scenario from_file = load_scenario_file(WMSIM_SOURCE_DIR "/scenarios/thesis.yaml");
  EXPECT_EQ(scenario_to_yaml(from_file), scenario_to_yaml(Scenario{}));
  EXPECT_EQ(scenario_to_yaml(load_default_scenario()), scenario_to_yaml(Scenario{}));
}

TEST(ScenarioIo, ThesisValues) {
  const Scenario s = load_default_scenario();
  EXPECT_EQ(s.robots.team.size(), 3u);
  EXPECT_EQ(s.robots.team[0].name, "alpha");
  EXPECT_DOUBLE_EQ(s.field.length, 9.0);
  EXPECT_DOUBLE_EQ(s.field.wall_half_x(), 5.5);
  EXPECT_DOUBLE_EQ(s.period, 0.03);
  EXPECT_EQ(s.sensors.vision.landmarks.size(), 16u);
  EXPECT_EQ(s.sensors.vision.team_misread_probability, 0.0);
  EXPECT_DOUBLE_EQ(s.network.bad.loss, 0.65);
  EXPECT_NEAR(s.network.good.gamma_shape(), 2.25, 1e-12);
  EXPECT_NEAR(s.network.bad.gamma_scale(), 0.0666667, 1e-6);
}

TEST(ScenarioIo, WrittenScenarioLoadsBackIdentically) {
  Scenario s;
  s.seed = 18446744073709551615ULL;
  s.duration = 12.345678901234567;
  s.robots.team.push_back({"delta", {{-3.0, 2.0}, 0.1}});
  s.network.condition = NetworkCondition::custom;
  s.network.good_fraction = 0.3;
  s.sensors.vision.occlusion = false;
  const std::string yaml = scenario_to_yaml(s);
  const Scenario back = load_scenario_text(yaml, "written.yaml");
  EXPECT_EQ(scenario_to_yaml(back), yaml);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.duration, s.duration);
  EXPECT_EQ(back.robots.team.size(), 4u);
}

TEST(ScenarioIo, PluginsSectionsAreReadWrittenSetAndLocated) {
  const Scenario s =
      load_scenario_text("duration: 2\nplugins:\n  EKF:\n    gain: 0.5\n    modes: [a, b]\n  Other: {}\n", "p.yaml");
  ASSERT_EQ(s.plugins.size(), 2u);
  EXPECT_EQ(s.plugins.at("EKF").at("gain"), "0.5");
  EXPECT_EQ(s.plugins.at("EKF").at("modes"), "[a, b]");
  EXPECT_TRUE(s.plugins.at("Other").empty());
  EXPECT_EQ(s.plugin_param_sources.at("plugins.EKF.gain"), "p.yaml:4:5");
  // Written as a section that loads back the same; a scenario without any has none.
  const std::string yaml = scenario_to_yaml(s);
  EXPECT_NE(yaml.find("\nplugins:"), std::string::npos) << yaml;
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(yaml, "written.yaml")), yaml);
  EXPECT_EQ(scenario_to_yaml(Scenario{}).find("plugins"), std::string::npos);
  // --set reaches one key or a whole section, and names itself as the source.
  Scenario t;
  apply_override(t, "plugins.EKF.gain=2");
  apply_override(t, "plugins.Mine={a: 1, b: [1, 2]}");
  EXPECT_EQ(t.plugins.at("EKF").at("gain"), "2");
  EXPECT_EQ(t.plugins.at("Mine").at("b"), "[1, 2]");
  EXPECT_EQ(t.plugin_param_sources.at("plugins.EKF.gain"), "--set plugins.EKF.gain=2");
  EXPECT_EQ(scenario_value_yaml(t, "plugins.EKF.gain"), "2");
  // Shapes a plugin's section cannot have, with where they are.
  EXPECT_CONTAINS(load_error("plugins: [1, 2]\n"), "test.yaml:1:10: plugins: expected a mapping of plugin names");
  EXPECT_CONTAINS(load_error("plugins:\n  EKF: 3\n"),
                  "test.yaml:2:8: plugins.EKF: expected a mapping of the plugin's keys");
  EXPECT_CONTAINS(load_error("plugins:\n  EKF:\n    g: {x: 1}\n"),
                  "test.yaml:3:8: plugins.EKF.g: expected a value or a list of values");
  EXPECT_CONTAINS(load_error("plugins:\n  bad-name:\n    g: 1\n"), "is not a plugin's name");
  EXPECT_CONTAINS(override_error("plugins.EKF.g.h=1"), "a plugin's parameter has no keys below it");
}

TEST(ScenarioIo, AValueAtAKeyPathIsItsYamlText) {
  Scenario s = load_default_scenario();
  EXPECT_EQ(scenario_value_yaml(s, "estimators.ball_pf.particles"), "100");
  EXPECT_EQ(scenario_value_yaml(s, "estimators.ball_kf.process_noise"), "0.16");
  EXPECT_EQ(scenario_value_yaml(s, "robots.team[1].name"), "beta");
  EXPECT_EQ(scenario_value_yaml(s, "robots.team.0.start"), "[-2, 0, 0]");
  apply_override(s, "estimators.ball_kf.process_noise=0.64");
  EXPECT_EQ(scenario_value_yaml(s, "estimators.ball_kf.process_noise"), "0.64");
  EXPECT_THROW(scenario_value_yaml(s, "estimators.no_such"), InputError);
  EXPECT_THROW(scenario_value_yaml(s, "robots.team.7.name"), InputError);
}

TEST(ScenarioIo, PartialFileKeepsDefaults) {
  const Scenario s = load_scenario_text("duration: 30\nrobots:\n  max_speed: 1.5\n", "p.yaml");
  EXPECT_DOUBLE_EQ(s.duration, 30.0);
  EXPECT_DOUBLE_EQ(s.robots.max_speed, 1.5);
  EXPECT_DOUBLE_EQ(s.robots.max_acceleration, 1.5);
  EXPECT_EQ(s.robots.team.size(), 3u);
}

TEST(ScenarioIo, UnknownKeyNamesPathLineColumnAndAllowedKeys) {
  const std::string m = load_error("duration: 30\nrobots:\n  max_sped: 1.5\n");
  EXPECT_CONTAINS(m, "test.yaml:3:3");
  EXPECT_CONTAINS(m, "robots.max_sped");
  EXPECT_CONTAINS(m, "unknown key");
  EXPECT_CONTAINS(m, "max_speed");
}

TEST(ScenarioIo, DuplicatedKey) {
  const std::string m = load_error("seed: 1\nduration: 3\nseed: 2\n");
  EXPECT_CONTAINS(m, "test.yaml:3:1");
  EXPECT_CONTAINS(m, "seed: duplicated key");
  EXPECT_CONTAINS(m, "line 1");
}

TEST(ScenarioIo, WrongTypes) {
  EXPECT_CONTAINS(load_error("duration: abc\n"), "duration: expected a number, got 'abc'");
  EXPECT_CONTAINS(load_error("duration: [1, 2]\n"), "expected a number, got a list");
  EXPECT_CONTAINS(load_error("robots: 3\n"), "robots: expected a mapping");
  EXPECT_CONTAINS(load_error("sensors:\n  vision:\n    occlusion: maybe\n"), "expected true or false");
  EXPECT_CONTAINS(load_error("ball:\n  start: [1]\n"), "expected [x, y], got a list of 1");
  EXPECT_CONTAINS(load_error("seed: -1\n"), "seed");
  EXPECT_CONTAINS(load_error("seed: 1.5\n"), "whole number");
  EXPECT_CONTAINS(load_error("network:\n  condition: awful\n"), "one of good, medium, bad or custom");
  EXPECT_CONTAINS(load_error("- 1\n- 2\n"), "expected a mapping");
}

TEST(ScenarioIo, OutOfRangeAndNonFinite) {
  const std::string neg = load_error("duration: -5\n");
  EXPECT_CONTAINS(neg, "test.yaml:1:11");
  EXPECT_CONTAINS(neg, "duration: -5 is out of range; allowed: (0, 1000000]");
  EXPECT_CONTAINS(load_error("duration: 0\n"), "out of range");
  EXPECT_CONTAINS(load_error("period: 0\n"), "period: 0 is out of range");
  EXPECT_CONTAINS(load_error("duration: .nan\n"), "finite");
  EXPECT_CONTAINS(load_error("duration: .inf\n"), "finite");
  EXPECT_CONTAINS(load_error("duration: 1e300\n"), "out of range");
  EXPECT_CONTAINS(load_error("duration: 1e999\n"), "not a finite number");
  EXPECT_CONTAINS(load_error("network:\n  bad:\n    loss: 1.5\n"),
                  "network.bad.loss: 1.5 is out of range; allowed: [0, 1]");
  EXPECT_CONTAINS(load_error("network:\n  good:\n    latency_sd: -0.01\n"), "network.good.latency_sd");
  EXPECT_CONTAINS(load_error("sensors:\n  vision:\n    team_misread_probability: 1.5\n"),
                  "sensors.vision.team_misread_probability: 1.5 is out of range; allowed: [0, 1]");
}

TEST(ScenarioIo, EmptyNonYamlAndBinary) {
  EXPECT_CONTAINS(load_error(""), "empty scenario");
  EXPECT_CONTAINS(load_error("# only a comment\n"), "empty scenario");
  EXPECT_CONTAINS(load_error("duration: [1, 2\n"), "YAML syntax error");
  EXPECT_CONTAINS(load_error("just some words"), "expected a mapping");
  EXPECT_CONTAINS(load_error(std::string("seed: 1\n\0\x01\x02", 11)), "binary");
  EXPECT_CONTAINS(load_error("robots:\n\tradius: 0.3\n"), "test.yaml:2");
}

TEST(ScenarioIo, MissingAndTooLargeFiles) {
  try {
    load_scenario_file("/nonexistent/none.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "/nonexistent/none.yaml: no such scenario file");
  }
  EXPECT_CONTAINS(load_error(std::string(2 << 20, '#')), "too large");
}

TEST(ScenarioIo, CrossFieldChecks) {
  EXPECT_CONTAINS(load_error("physics_step: 0.007\n"), "physics_step: 0.007 does not divide the period 0.03");
  EXPECT_CONTAINS(
      load_error("robots:\n  team:\n    - {name: a, start: [0, 0, 0]}\n    - {name: a, start: [2, 0, 0]}\n"),
      "robots.team[1].name: 'a' is the name of robots.team[0] too");
  const std::string overlap =
      load_error("robots:\n  team:\n    - {name: a, start: [1, 1, 0]}\n    - {name: b, start: [1.2, 1, 0]}\n");
  EXPECT_CONTAINS(overlap, "test.yaml:4:17");
  EXPECT_CONTAINS(overlap, "centres 0.2 m apart");
  EXPECT_CONTAINS(overlap, "robots.team[1].start: overlaps robots.team[0]");
  EXPECT_CONTAINS(load_error("robots:\n  team:\n    - {name: a, start: [5.4, 0, 0]}\n"), "through the walls");
  EXPECT_CONTAINS(load_error("robots:\n  team: []\n"), "0 robots; allowed: 1 to 64");
  EXPECT_CONTAINS(load_error("robots:\n  team:\n    - {name: 'a b', start: [0, 0, 0]}\n"), "'a b' is not allowed");
  EXPECT_CONTAINS(load_error("robots:\n  team:\n    - {start: [0, 0, 0]}\n"), "robots.team[0].name");
  EXPECT_CONTAINS(load_error("sensors:\n  vision:\n    landmarks: [[0, 0], [7, 0]]\n"),
                  "sensors.vision.landmarks[1]: [7, 0] is outside the walls");
  EXPECT_CONTAINS(load_error("network:\n  good:\n    latency_mean: 0.01\n"),
                  "network.good.latency_mean: 0.01 must exceed latency_min 0.02");
  EXPECT_CONTAINS(load_error("ball:\n  start: [-2, 0]\n"),
                  "ball.start: [-2, 0] overlaps robots.team[0] (its start [-2, 0]; ");
}

TEST(ScenarioIo, Overrides) {
  Scenario s;
  apply_override(s, "robots.max_speed=1.5");
  apply_override(s, "robots.team.1.name=bravo");
  apply_override(s, "robots.team[2].start=[2, -2, 0.5]");
  apply_override(s, "network.good={loss: 0.1}");
  apply_override(s, "estimators.variant=P");
  EXPECT_DOUBLE_EQ(s.robots.max_speed, 1.5);
  EXPECT_EQ(s.robots.team[1].name, "bravo");
  EXPECT_DOUBLE_EQ(s.robots.team[2].start.theta, 0.5);
  EXPECT_DOUBLE_EQ(s.network.good.loss, 0.1);
  EXPECT_DOUBLE_EQ(s.network.good.latency_mean, 0.035);  // the rest of the section is kept
  EXPECT_EQ(s.estimators.variant, "P");
  apply_override(s, "robots.team=[{name: solo, start: [0, 1, 0]}]");
  EXPECT_EQ(s.robots.team.size(), 1u);
}

TEST(ScenarioIo, BadOverrides) {
  EXPECT_CONTAINS(override_error("robots.max_sped=1"), "--set robots.max_sped=1: robots.max_sped: unknown key");
  EXPECT_CONTAINS(override_error("robots.max_speed=fast"), "expected a number, got 'fast'");
  EXPECT_CONTAINS(override_error("robots.max_speed"), "expected key.path=value");
  EXPECT_CONTAINS(override_error("robots.team.7.name=x"), "'7' is not an entry");
  EXPECT_CONTAINS(override_error("seed.x=1"), "no keys below it");
  EXPECT_CONTAINS(override_error("duration=[1"), "not valid YAML");
  EXPECT_CONTAINS(override_error("physics_step=0.007"), "does not divide");
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(ScenarioIo, EveryShippedScenarioLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(WMSIM_SOURCE_DIR "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW(load_scenario_file(e.path().string())) << e.path();
  }
  EXPECT_GE(n, 6);
  const Scenario match = load_scenario_file(WMSIM_SOURCE_DIR "/scenarios/match.yaml");
  ASSERT_EQ(match.opponents.team.size(), 3u);
  EXPECT_EQ(match.opponents.team[2].name, "opp3");
  EXPECT_EQ(match.robots.team[0].name, "alpha");
  EXPECT_EQ(match.opponents.dynamics, Dynamics::kinematic);
  EXPECT_DOUBLE_EQ(match.opponents.radius, match.robots.radius);
  const Scenario all = load_scenario_file(WMSIM_SOURCE_DIR "/scenarios/realism-all.yaml");
  EXPECT_EQ(all.ball.model, BallModel::physical);
  EXPECT_EQ(all.robots.dynamics, Dynamics::dynamic);
  EXPECT_EQ(all.robots.behaviour, Behaviour::play);
  EXPECT_EQ(all.sensors.odometry.source, OdometrySource::wheels);
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

// A section's text as the writer gives it, for comparing whole sections.
template <class T>
std::string yaml_of(const T& section) {
  Scenario s;
  s.robots = section;
  const std::string all = scenario_to_yaml(s);
  const auto a = all.find("\nrobots:"), b = all.find("\nball:");
  return all.substr(a, b - a);
}

TEST(Opponents, NoneInTheThesisWorldAndNoneWritten) {
  const Scenario s = load_default_scenario();
  EXPECT_TRUE(s.opponents.team.empty());
  EXPECT_TRUE(Scenario{}.opponents.team.empty());
  EXPECT_EQ(Scenario{}.robots.team.size(), 3u);
  EXPECT_EQ(scenario_to_yaml(s).find("\nopponents:"), std::string::npos);
  // Parameters of an empty team are not written either: they move nothing.
  Scenario other = s;
  other.opponents.max_speed = 0.5;
  EXPECT_EQ(scenario_to_yaml(other), scenario_to_yaml(s));
  EXPECT_THROW(scenario_value_yaml(s, "opponents.max_speed"), InputError);
}

TEST(Opponents, KeysLeftOutTakeTheRobotsValues) {
  // The opponents come first in the file: robots' values are still the ones they take.
  const Scenario s = load_scenario_text(
      "opponents:\n  radius: 0.3\n  planner:\n    escape_distance: 1\n  team:\n"
      "    - {name: opp1, start: [3, 0, 3.14]}\n    - {name: opp2, start: [3, 1.5, 3.14]}\n"
      "robots:\n  max_speed: 1.5\n  dynamics: dynamic\n  planner:\n    max_leg_time: 7\n",
      "o.yaml");
  ASSERT_EQ(s.opponents.team.size(), 2u);
  EXPECT_EQ(s.opponents.team[1].name, "opp2");
  EXPECT_EQ(s.robots.team.size(), 3u);  // the robots' team is not the opponents'
  EXPECT_DOUBLE_EQ(s.opponents.radius, 0.3);
  EXPECT_DOUBLE_EQ(s.robots.radius, 0.25);
  EXPECT_DOUBLE_EQ(s.opponents.max_speed, 1.5);
  EXPECT_EQ(s.opponents.dynamics, Dynamics::dynamic);
  EXPECT_DOUBLE_EQ(s.opponents.planner.max_leg_time, 7.0);
  EXPECT_DOUBLE_EQ(s.opponents.planner.escape_distance, 1.0);
  EXPECT_DOUBLE_EQ(s.robots.planner.escape_distance, 1.5);
  EXPECT_DOUBLE_EQ(s.opponents.max_acceleration, 1.5);  // left out in both: the default
  // Without a team the section still takes the robots' values.
  const Scenario none = load_scenario_text("robots:\n  mass: 30\nopponents:\n  max_speed: 1\n", "o.yaml");
  EXPECT_TRUE(none.opponents.team.empty());
  EXPECT_DOUBLE_EQ(none.opponents.mass, 30.0);
  EXPECT_DOUBLE_EQ(none.opponents.max_speed, 1.0);
}

TEST(Opponents, OverridesApplyToTheLoadedValues) {
  Scenario s = load_scenario_text(
      "robots:\n  max_speed: 1.5\nopponents:\n  team:\n    - {name: opp1, start: [3, 0, 0]}\n", "o.yaml");
  apply_override(s, "opponents.max_acceleration=1");
  apply_override(s, "opponents.team.0.name=rival");
  apply_override(s, "opponents.team[0].start=[2, -2, 0.5]");
  validate_scenario(s, "o.yaml");
  EXPECT_DOUBLE_EQ(s.opponents.max_speed, 1.5);
  EXPECT_DOUBLE_EQ(s.opponents.max_acceleration, 1.0);
  EXPECT_DOUBLE_EQ(s.robots.max_acceleration, 1.5);
  EXPECT_EQ(s.opponents.team[0].name, "rival");
  EXPECT_DOUBLE_EQ(s.opponents.team[0].start.p.y, -2.0);
  EXPECT_EQ(scenario_value_yaml(s, "opponents.team.0.name"), "rival");
  EXPECT_CONTAINS(override_error("opponents.max_sped=1"), "opponents.max_sped: unknown key");
  EXPECT_CONTAINS(override_error("opponents.team=[{name: alpha, start: [3, 0, 0]}]"),
                  "opponents.team[0].name: 'alpha' is the name of robots.team[0] too");
}

TEST(Opponents, WrittenScenarioLoadsBackIdentically) {
  Scenario s;
  s.robots.max_speed = 1.25;
  s.opponents.team = {{"opp1", {{3.0, 0.0}, kPi}}, {"opp2", {{3.0, 1.5}, -3.0}}};
  s.opponents.radius = 0.2;
  s.opponents.dynamics = Dynamics::dynamic;
  s.opponents.behaviour = Behaviour::play;
  s.opponents.planner.kick_speed_max = 4.5;
  const std::string yaml = scenario_to_yaml(s);
  EXPECT_NE(yaml.find("\nopponents:"), std::string::npos);
  const Scenario back = load_scenario_text(yaml, "written.yaml");
  EXPECT_EQ(scenario_to_yaml(back), yaml);
  EXPECT_EQ(yaml_of(back.opponents), yaml_of(s.opponents));
  EXPECT_DOUBLE_EQ(back.opponents.max_speed, 2.0);  // written in full: the robots' 1.25 is not taken
  EXPECT_EQ(back.opponents.behaviour, Behaviour::play);
  EXPECT_EQ(back.opponents.team[1].start, s.opponents.team[1].start);
  // And without opponents.
  const Scenario plain = load_scenario_text(scenario_to_yaml(Scenario{}), "written.yaml");
  EXPECT_TRUE(plain.opponents.team.empty());
  EXPECT_EQ(scenario_to_yaml(plain), scenario_to_yaml(Scenario{}));
}

std::string with_opponents(const std::string& team, const std::string& more = "") {
  return "opponents:\n" + more + "  team:\n" + team;
}

TEST(Opponents, ValidationCoversBothTeams) {
  const std::string dup =
      load_error(with_opponents("    - {name: opp1, start: [3, 0, 0]}\n    - {name: gamma, start: [3, 1, 0]}\n"));
  EXPECT_CONTAINS(dup, "test.yaml:4:8: opponents.team[1].name: 'gamma' is the name of robots.team[2] too");
  EXPECT_CONTAINS(
      load_error(with_opponents("    - {name: opp1, start: [3, 0, 0]}\n    - {name: opp1, start: [3, 1, 0]}\n")),
      "opponents.team[1].name: 'opp1' is the name of opponents.team[0] too");
  EXPECT_CONTAINS(load_error(with_opponents("    - {name: ball, start: [3, 0, 0]}\n")),
                  "opponents.team[0].name: 'ball' is not allowed");
  // A robot's name taken by an opponent listed in the file before the robots: the robot is first.
  EXPECT_CONTAINS(load_error(with_opponents("    - {name: delta, start: [3, 0, 0]}\n") +
                             "robots:\n  team:\n    - {name: delta, start: [0, 1, 0]}\n"),
                  "test.yaml:3:8: opponents.team[0].name: 'delta' is the name of robots.team[0] too");

  const std::string overlap = load_error(with_opponents("    - {name: opp1, start: [1.2, 1.5, 0]}\n"));
  EXPECT_CONTAINS(overlap,
                  "test.yaml:3:20: opponents.team[0].start: overlaps robots.team[1] (centres 0.2 m apart, less than "
                  "two radii 0.5 m)");
  EXPECT_CONTAINS(
      load_error(with_opponents("    - {name: opp1, start: [1.4, 1.5, 0]}\n", "  radius: 0.2\n")),
      "opponents.team[0].start: overlaps robots.team[1] (centres 0.4 m apart, less than their radii summed, 0.45 m)");
  EXPECT_CONTAINS(
      load_error(with_opponents("    - {name: opp1, start: [3, 0, 0]}\n    - {name: opp2, start: [3, 0.4, 0]}\n")),
      "opponents.team[1].start: overlaps opponents.team[0]");
  // The file moved the opponent onto the ball, and left the ball where it was: the opponent is blamed.
  EXPECT_CONTAINS(load_error(with_opponents("    - {name: opp1, start: [0.3, 0, 0]}\n")),
                  "opponents.team[0].start: [0.3, 0] overlaps the ball at ball.start [0, 0] (centres 0.3 m apart");

  EXPECT_CONTAINS(load_error(with_opponents("    - {name: opp1, start: [5.3, 0, 0]}\n", "  radius: 0.3\n")),
                  "test.yaml:4:20: opponents.team[0].start: [5.3, 0] puts the robot (radius 0.3) through the walls at "
                  "x = +-5.5, y = +-4");
  EXPECT_NO_THROW(
      load_scenario_text(with_opponents("    - {name: opp1, start: [5.3, 0, 0]}\n", "  radius: 0.2\n"), "test.yaml"));

  std::string crowd;
  for (int i = 0; i < 65; ++i)
    crowd += "    - {name: o" + std::to_string(i) + ", start: [" + std::to_string(-4.8 + 0.6 * (i % 17)) + ", " +
             std::to_string(-3.3 + 0.6 * (i / 17)) + ", 0]}\n";
  EXPECT_CONTAINS(load_error(with_opponents(crowd, "  radius: 0.1\n")),
                  "test.yaml:3:3: opponents.team: 65 opponents; allowed: 0 to 64");
  EXPECT_NO_THROW(load_scenario_text("opponents:\n  team: []\n", "test.yaml"));

  EXPECT_CONTAINS(
      load_error(with_opponents("    - {name: opp1, start: [3, 0, 0]}\n", "  planner:\n    target_margin: 4\n")),
      "opponents.planner.target_margin: leaves no room for targets inside the walls");
  // Without a team the opponents' parameters need no room: a small field stays valid.
  EXPECT_NO_THROW(
      load_scenario_text("field: {length: 1, width: 1, wall_margin: 0.2}\n"
                         "robots:\n  radius: 0.1\n  planner: {target_margin: 0.1}\n  team:\n"
                         "    - {name: a, start: [0.3, 0.3, 0]}\nsensors: {vision: {landmarks: []}}\n",
                         "test.yaml"));
  EXPECT_CONTAINS(load_error("opponents:\n  max_sped: 1\n"), "test.yaml:2:3: opponents.max_sped: unknown key");
  EXPECT_CONTAINS(load_error("opponents:\n  radius: -1\n"), "test.yaml:2:11: opponents.radius: -1 is out of range");
}

TEST(Opponents, EventsMayNameAnOpponent) {
  const std::string team = "    - {name: opp1, start: [3, 0, 0]}\n";
  EXPECT_NO_THROW(load_scenario_text(
      with_opponents(team) + "events:\n  - {t: 1, kind: teleport, object: opp1, to: [-3, 2, 0]}\n", "test.yaml"));
  EXPECT_CONTAINS(load_error(with_opponents(team) + "events:\n  - {t: 1, kind: hide, object: opp2, duration: 1}\n"),
                  "events[0].object: 'opp2' is not a robot of either team or ball");
  // The teleport's bounds are the opponent's own radius.
  const std::string to_edge = "events:\n  - {t: 1, kind: teleport, object: opp1, to: [5.2, 0, 0]}\n";
  EXPECT_NO_THROW(load_scenario_text(with_opponents(team, "  radius: 0.2\n") + to_edge, "test.yaml"));
  EXPECT_CONTAINS(load_error(with_opponents(team, "  radius: 0.4\n") + to_edge),
                  "events[0].to: [5.2, 0] is outside the walls");
}

}  // namespace
}  // namespace wmsim
