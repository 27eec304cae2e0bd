#include "replay/recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim::replay {
namespace {

using render::testing::fresh_dir;
using render::testing::write_text;

const char* const kTruthHeader = "t,object,x,y,theta,vx,vy,omega\n";

// A truth.csv for the default team with every object at the origin at t = 0 and 0.99 s (periods 0 and 33).
std::string minimal_truth() {
  std::string s = kTruthHeader;
  for (const char* t : {"0.000000", "0.990000"})
    for (const char* o : {"alpha", "beta", "gamma", "ball"}) s += std::string(t) + "," + o + ",0,0,0,0,0,0\n";
  return s;
}

std::string error_of(const std::filesystem::path& dir) {
  try {
    read_recording(dir.string(), Scenario{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Recording, ReadsEveryTable) {
  const auto d = fresh_dir("rec_all");
  Scenario sc;
  render::testing::RunContent c;
  c.duration = 0.6;
  c.particles = true;
  render::testing::write_run(d, sc, c);
  const Recording rec = read_recording(d.string(), sc);
  ASSERT_EQ(rec.robots.size(), 3u);
  EXPECT_EQ(rec.ball(), 3);
  EXPECT_DOUBLE_EQ(rec.t_begin, 0.0);
  EXPECT_NEAR(rec.t_end, 0.6, 1e-9);
  EXPECT_TRUE(rec.has_estimates && rec.has_sensors && rec.has_messages && rec.has_particles);
  EXPECT_EQ(rec.truth[0].size(), 21u);
  EXPECT_EQ(rec.estimate(1, rec.ball()).size(), 21u);
  EXPECT_FALSE(rec.vision[0].empty());
  EXPECT_EQ(rec.messages.size(), 21u * 6u);
  EXPECT_NEAR(rec.max_latency_s, 0.25, 1e-12);
  EXPECT_EQ(rec.particles.size(), 11u * 3u * 4u * 60u);
  EXPECT_EQ(rec.clouds_of(2, 2).size(), 11u);  // "self" filter of gamma
  EXPECT_EQ(rec.clouds_of(2, 2)[0].end - rec.clouds_of(2, 2)[0].begin, 60u);
}

TEST(Recording, OnlyTruthIsRequired) {
  const auto d = fresh_dir("rec_truth");
  render::testing::RunContent c;
  c.estimates = c.sensors = c.messages = false;
  render::testing::write_run(d, Scenario{}, c);
  const Recording rec = read_recording(d.string(), Scenario{});
  EXPECT_FALSE(rec.has_estimates || rec.has_sensors || rec.has_messages || rec.has_particles);
  EXPECT_EQ(rec.truth.size(), 4u);
}

TEST(Recording, ReadsCovariancesWhereEstimatesHaveThem) {
  const auto d = fresh_dir("rec_cov");
  write_text(d / "truth.csv", minimal_truth());
  write_text(
      d / "estimates.csv",
      "t,observer,object,x,y,theta,vx,vy,omega,cov_xx,cov_xy,cov_yy,cov_theta,cov_vxvx,cov_vxvy,cov_vyvy,cov_omega\n"
      "0.000000,alpha,ball,1,2,0,0,0,0,0.04,0.01,0.09,,0,0,0,\n"
      "0.030000,alpha,beta,1,2,0,0,0,0,,,,,,,,\n");
  const Recording rec = read_recording(d.string(), Scenario{});
  ASSERT_TRUE(rec.has_covariances);
  const CovarianceTrack::Sample* c = rec.covariance(0, rec.ball()).at(0.01, 0.06);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->xx, 0.04);
  EXPECT_DOUBLE_EQ(c->xy, 0.01);
  EXPECT_DOUBLE_EQ(c->yy, 0.09);
  EXPECT_EQ(rec.covariance(0, rec.ball()).at(0.2, 0.06), nullptr);  // too old
  EXPECT_TRUE(rec.covariance(0, 1).empty());                        // empty cells: none reported
  // A recording from before the covariance columns reads as having none.
  write_text(d / "estimates.csv", "t,observer,object,x,y,theta,vx,vy,omega\n0.000000,alpha,ball,1,2,0,0,0,0\n");
  EXPECT_FALSE(read_recording(d.string(), Scenario{}).has_covariances);
}

// The default team and two opponents.
Scenario with_opponents() {
  Scenario sc;
  sc.opponents.team = {{"opp1", {{3.0, 0.0}, kPi}}, {"opp2", {{3.0, 1.5}, kPi}}};
  return sc;
}

// minimal_truth() and the opponents' rows.
std::string opponents_truth() {
  std::string s = minimal_truth();
  for (const char* t : {"0.000000", "0.990000"}) {
    s += std::string(t) + ",opp1,3,0,3.14,0,0,0\n";
    s += std::string(t) + ",opp2,3,1.5,3.14,0,0,0\n";
  }
  return s;
}

const char* const kEstimatesHeader =
    "t,observer,object,x,y,theta,vx,vy,omega,cov_xx,cov_xy,cov_yy,cov_theta,cov_vxvx,cov_vxvy,cov_vyvy,cov_omega\n";

TEST(Recording, ReadsTheOpponentsTruthTracksAndDetections) {
  const auto d = fresh_dir("rec_opponents");
  const Scenario sc = with_opponents();
  write_text(d / "truth.csv", opponents_truth());
  // Alpha tracks two opponents at 0 s (rows out of id order), one at 0.03 s, none at 0.06 s; beta
  // one at 0.03 s, without covariance.
  write_text(d / "estimates.csv", std::string(kEstimatesHeader) +
                                      "0.000000,alpha,alpha,-2,0,0,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n"
                                      "0.000000,alpha,opponent:7,3.1,1.4,0,0.5,-0.25,0,0.04,0.01,0.09,,1,0,1,\n"
                                      "0.000000,alpha,opponent:2,2.9,0.1,0,0,0,0,0.01,0,0.02,,1,0,1,\n"
                                      "0.030000,alpha,alpha,-2,0,0,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n"
                                      "0.030000,alpha,opponent:7,3.2,1.3,0,0.5,-0.25,0,0.04,0.01,0.09,,1,0,1,\n"
                                      "0.030000,beta,opponent:1,3.0,0.0,0,,,0,,,,,,,,\n"
                                      "0.060000,alpha,alpha,-2,0,0,0,0,0,0.01,0,0.01,0.001,0,0,0,0\n");
  write_text(d / "sensors.csv",
             "t,robot,kind,x,y,theta,true_x,true_y,true_theta\n"
             "0.000000,alpha,opponent,5.0,0.1,,5.0,0.0,\n"
             "0.000000,alpha,teammate,3.0,1.5,,3.0,1.5,\n");
  const Recording rec = read_recording(d.string(), sc);
  // The opponents' truth apart from the objects, whose numbering stays the team's and the ball.
  ASSERT_EQ(rec.opponents, (std::vector<std::string>{"opp1", "opp2"}));
  EXPECT_EQ(rec.objects(), 4);
  ASSERT_EQ(rec.truth.size(), 4u);
  ASSERT_EQ(rec.opponent_truth.size(), 2u);
  Pose2 p;
  ASSERT_TRUE(rec.opponent_truth[1].at(0.5, 0.0, &p));
  EXPECT_DOUBLE_EQ(p.p.y, 1.5);
  EXPECT_EQ(rec.opponent_truth[0].size(), 2u);
  // The tracks: a report per estimate time of the observer, tracks in id order.
  ASSERT_TRUE(rec.has_opponent_tracks);
  ASSERT_EQ(rec.opponent_reports.size(), 3u);
  ASSERT_EQ(rec.opponent_reports[0].size(), 3u);
  const OpponentReport& first = rec.opponent_reports[0][0];
  ASSERT_EQ(first.end - first.begin, 2u);
  const RecordedOpponentTrack& a = rec.opponent_tracks[first.begin];
  const RecordedOpponentTrack& b = rec.opponent_tracks[first.begin + 1];
  EXPECT_EQ(a.id, 2);
  EXPECT_EQ(b.id, 7);
  EXPECT_DOUBLE_EQ(b.p.x, 3.1);
  EXPECT_DOUBLE_EQ(b.p.y, 1.4);
  EXPECT_DOUBLE_EQ(b.v.x, 0.5);
  EXPECT_DOUBLE_EQ(b.v.y, -0.25);
  EXPECT_DOUBLE_EQ(b.xx, 0.04);
  EXPECT_DOUBLE_EQ(b.xy, 0.01);
  EXPECT_DOUBLE_EQ(b.yy, 0.09);
  // The latest report at or before t, no older than the age given; an empty one says "none".
  const OpponentReport* r = latest_opponent_report(rec, 0, 0.04, 0.06);
  ASSERT_NE(r, nullptr);
  EXPECT_NEAR(r->t, 0.03, 1e-12);
  ASSERT_EQ(r->end - r->begin, 1u);
  EXPECT_EQ(rec.opponent_tracks[r->begin].id, 7);
  r = latest_opponent_report(rec, 0, 0.07, 0.06);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->begin, r->end);
  EXPECT_EQ(latest_opponent_report(rec, 0, 0.5, 0.06), nullptr);   // too old
  EXPECT_EQ(latest_opponent_report(rec, 2, 0.03, 0.06), nullptr);  // gamma reported nothing
  // Beta's track without velocity and covariance.
  r = latest_opponent_report(rec, 1, 0.03, 0.06);
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(r->end - r->begin, 1u);
  EXPECT_EQ(rec.opponent_tracks[r->begin].id, 1);
  EXPECT_TRUE(std::isnan(rec.opponent_tracks[r->begin].v.x));
  EXPECT_TRUE(std::isnan(rec.opponent_tracks[r->begin].xx));
  // Tracks are no objects' estimates.
  EXPECT_EQ(rec.estimate(0, 0).size(), 3u);
  for (int k = 1; k < rec.objects(); ++k) EXPECT_TRUE(rec.estimate(0, k).empty()) << k;
  // Detections of opponents, like those of teammates.
  ASSERT_EQ(rec.vision[0].size(), 2u);
  EXPECT_EQ(rec.vision[0][0].kind, DetectionKind::opponent);
  EXPECT_DOUBLE_EQ(rec.vision[0][0].measured_in_robot.x, 5.0);
  EXPECT_EQ(rec.vision[0][1].kind, DetectionKind::teammate);
}

TEST(Recording, WithoutOpponentsThereAreNoneAndNoTracks) {
  const auto d = fresh_dir("rec_no_opponents");
  Scenario sc;
  render::testing::write_run(d, sc, {});
  const Recording rec = read_recording(d.string(), sc);
  EXPECT_TRUE(rec.opponents.empty() && rec.opponent_truth.empty());
  EXPECT_FALSE(rec.has_opponent_tracks);
  EXPECT_TRUE(rec.opponent_tracks.empty());
  ASSERT_EQ(rec.opponent_reports.size(), 3u);
  // A report at every estimate time, each empty.
  EXPECT_EQ(rec.opponent_reports[0].size(), rec.estimate(0, 0).size());
  const OpponentReport* r = latest_opponent_report(rec, 0, 1.0, 0.06);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->begin, r->end);
}

TEST(Recording, OpponentTruthErrorsNameTheOpponents) {
  const auto d = fresh_dir("rec_opponent_truth");
  const Scenario sc = with_opponents();
  auto error = [&](const std::string& truth) -> std::string {
    write_text(d / "truth.csv", truth);
    try {
      read_recording(d.string(), sc);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // The scenario's opponents must all be there.
  std::string msg = error(minimal_truth());
  EXPECT_NE(msg.find("truth.csv: no rows for opponent 'opp1'"), std::string::npos) << msg;
  // An unknown name lists them among the objects.
  msg = error(opponents_truth() + "0.990000,opp9,0,0,0,0,0,0\n");
  EXPECT_NE(msg.find("truth.csv:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'opp9' is not one of the scenario's objects (alpha, beta, gamma, ball, opp1, opp2)"),
            std::string::npos)
      << msg;
  // Without opponents in the scenario their rows are not this run's.
  write_text(d / "truth.csv", opponents_truth());
  msg = error_of(d);
  EXPECT_NE(msg.find("'opp1' is not one of the scenario's objects (alpha, beta, gamma, ball)"), std::string::npos)
      << msg;
}

TEST(Recording, InterpolatesPosesTheShortWayRound) {
  PoseTrack track;
  track.add(1.0, {{0.0, 0.0}, 3.0});
  track.add(0.0, {{-2.0, 4.0}, 0.0});  // out of order: sort() puts it first
  track.add(2.0, {{2.0, 2.0}, -3.0});
  track.sort();
  Pose2 p;
  ASSERT_TRUE(track.at(0.25, 0.0, &p));
  EXPECT_NEAR(p.p.x, -1.5, 1e-12);
  EXPECT_NEAR(p.p.y, 3.0, 1e-12);
  EXPECT_NEAR(p.theta, 0.75, 1e-12);
  // From 3 to -3 rad goes through pi, not through 0.
  ASSERT_TRUE(track.at(1.5, 0.0, &p));
  EXPECT_NEAR(std::fabs(p.theta), kPi, 1e-9);
  // Outside the samples only within the hold time.
  EXPECT_FALSE(track.at(2.1, 0.05, &p));
  ASSERT_TRUE(track.at(2.04, 0.05, &p));
  EXPECT_NEAR(p.p.x, 2.0, 1e-12);
  EXPECT_FALSE(track.at(-0.1, 0.05, &p));
}

TEST(Recording, FindsTheLatestDetectionsAndClouds) {
  const auto d = fresh_dir("rec_latest");
  Scenario sc;
  render::testing::RunContent c;
  c.duration = 0.3;
  c.particles = true;
  render::testing::write_run(d, sc, c);
  const Recording rec = read_recording(d.string(), sc);
  std::size_t b = 0, e = 0;
  ASSERT_TRUE(latest_detections(rec, 0, 0.1, 0.045, &b, &e));
  EXPECT_LT(b, e);
  for (std::size_t i = b; i < e; ++i) EXPECT_NEAR(rec.vision[0][i].t, 0.09, 1e-9);
  EXPECT_FALSE(latest_detections(rec, 0, 5.0, 0.045, &b, &e));  // long after the last frame
  const ParticleCloud* cloud = latest_cloud(rec, 1, rec.ball(), 0.1, 0.06);
  ASSERT_NE(cloud, nullptr);
  EXPECT_NEAR(cloud->t, 0.06, 1e-9);
  EXPECT_EQ(latest_cloud(rec, 1, rec.ball(), 5.0, 0.06), nullptr);
}

TEST(Recording, MissingTruthIsAnInputError) {
  const auto d = fresh_dir("rec_missing");
  const std::string msg = error_of(d);
  EXPECT_NE(msg.find("truth.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
  EXPECT_NE(error_of(d / "nope").find("not a folder"), std::string::npos);
}

struct BadCase {
  const char* name;
  const char* file;
  std::string content;
  const char* expect;  ///< part of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadRecording : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadRecording, IsAnInputErrorNamingFileAndProblem) {
  const BadCase& c = GetParam();
  const auto d = fresh_dir(std::string("rec_bad_") + c.name);
  write_text(d / "truth.csv", minimal_truth());
  write_text(d / c.file, c.content);
  const std::string msg = error_of(d);
  ASSERT_FALSE(msg.empty()) << "no error for " << c.name;
  EXPECT_NE(msg.find(c.file), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadRecording,
    ::testing::Values(
        BadCase{"truncated", "truth.csv", minimal_truth() + "1.5,alpha,0,0", "truncated"},
        BadCase{"ragged", "truth.csv", minimal_truth() + "1.5,alpha,0,0,0\n", "row has 5 cells"},
        BadCase{"not_a_number", "truth.csv", minimal_truth() + "1.5,alpha,zero,0,0,0,0,0\n", "'zero' is not a number"},
        BadCase{"infinite", "truth.csv", minimal_truth() + "1.5,alpha,inf,0,0,0,0,0\n", "not a finite number"},
        BadCase{"negative_time", "truth.csv", minimal_truth() + "-1.0,alpha,0,0,0,0,0,0\n", "negative"},
        BadCase{"time_far_away", "truth.csv", minimal_truth() + "1e308,alpha,0,0,0,0,0,0\n",
                "is not one of the run's periods"},
        BadCase{"time_between_periods", "truth.csv", minimal_truth() + "0.5,alpha,0,0,0,0,0,0\n",
                "is not one of the run's periods"},
        BadCase{"unknown_robot", "truth.csv", minimal_truth() + "1.5,delta,0,0,0,0,0,0\n", "'delta' is not one of"},
        BadCase{"missing_column", "truth.csv", "t,object,x,y,theta\n0,alpha,0,0,0\n", "missing column 'vx'"},
        BadCase{"empty", "truth.csv", "", "empty file"}, BadCase{"no_rows", "truth.csv", kTruthHeader, "no rows"},
        BadCase{"robot_absent", "truth.csv", std::string(kTruthHeader) + "0,alpha,0,0,0,0,0,0\n0,ball,0,0,0,0,0,0\n",
                "no rows for robot 'beta'"},
        BadCase{"binary", "truth.csv", std::string("t,object\0\x01", 10) + "\n", "binary"},
        BadCase{"estimate_observer", "estimates.csv",
                "t,observer,object,x,y,theta,vx,vy,omega\n0,ball,alpha,0,0,0,0,0,0\n",
                "'ball' is not one of the scenario's robots"},
        BadCase{"estimate_ragged", "estimates.csv", "t,observer,object,x,y,theta,vx,vy,omega\n0,alpha,alpha,0\n",
                "row has 4 cells"},
        BadCase{"track_id", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:x7,1,1,0,0,0,0,,,,,,,,\n",
                "estimates.csv:2: column 'object': 'opponent:x7' is not an opponent track"},
        BadCase{"track_no_id", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:,1,1,0,0,0,0,,,,,,,,\n",
                "estimates.csv:2: column 'object': 'opponent:' is not an opponent track"},
        BadCase{"track_negative_id", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:-3,1,1,0,0,0,0,,,,,,,,\n",
                "estimates.csv:2: column 'object': 'opponent:-3' is not an opponent track"},
        BadCase{"track_position", "estimates.csv",
                std::string(kEstimatesHeader) +
                    "0,alpha,alpha,0,0,0,0,0,0,,,,,,,,\n0,alpha,opponent:3,nan,1,0,0,0,0,,,,,,,,\n",
                "estimates.csv:3: column 'x'"},
        BadCase{"track_empty_position", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:3,1,,0,0,0,0,,,,,,,,\n",
                "estimates.csv:2: column 'y'"},
        BadCase{"track_velocity", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:3,1,1,0,inf,0,0,,,,,,,,\n",
                "estimates.csv:2: column 'vx': 'inf' is not a finite number"},
        BadCase{"track_covariance", "estimates.csv",
                std::string(kEstimatesHeader) + "0,alpha,opponent:3,1,1,0,0,0,0,zero,0,1,,,,,\n",
                "estimates.csv:2: column 'cov_xx'"},
        BadCase{"track_twice", "estimates.csv",
                std::string(kEstimatesHeader) +
                    "0,alpha,opponent:3,1,1,0,0,0,0,,,,,,,,\n0,beta,opponent:3,1,1,0,0,0,0,,,,,,,,\n"
                    "0,alpha,opponent:3,2,1,0,0,0,0,,,,,,,,\n",
                "estimates.csv:4: column 'object': 'opponent:3' twice in alpha's report at t = 0 s"},
        BadCase{"track_observer", "estimates.csv",
                std::string(kEstimatesHeader) + "0,opp1,opponent:3,1,1,0,0,0,0,,,,,,,,\n",
                "'opp1' is not one of the scenario's robots"},
        BadCase{"sensor_kind", "sensors.csv",
                "t,robot,kind,x,y,theta,true_x,true_y,true_theta\n0,alpha,sonar,1,1,,1,1,\n", "'sonar'"},
        BadCase{"sensor_empty_position", "sensors.csv",
                "t,robot,kind,x,y,theta,true_x,true_y,true_theta\n0,alpha,ball,,1,,1,1,\n", "column 'x'"},
        BadCase{"message_state", "messages.csv",
                "sent_t,sender,receiver,network_state,delivered,latency\n0,alpha,beta,ugly,1,0.03\n", "'ugly'"},
        BadCase{"message_delivered", "messages.csv",
                "sent_t,sender,receiver,network_state,delivered,latency\n0,alpha,beta,good,2,0.03\n", "not 0 or 1"},
        BadCase{"message_latency", "messages.csv",
                "sent_t,sender,receiver,network_state,delivered,latency\n0,alpha,beta,good,1,\n", "column 'latency'"},
        BadCase{"particle_weight", "particles.csv", "t,observer,filter,x,y,weight\n0,alpha,self,0,0,-1\n", "negative"},
        BadCase{"particle_filter", "particles.csv", "t,observer,filter,x,y,weight\n0,alpha,goal,0,0,1\n", "'goal'"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace wmsim::replay
