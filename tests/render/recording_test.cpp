#include "render/recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim::render {
namespace {

using testing::fresh_dir;
using testing::write_text;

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
  testing::RunContent c;
  c.duration = 0.6;
  c.particles = true;
  testing::write_run(d, sc, c);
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
  testing::RunContent c;
  c.estimates = c.sensors = c.messages = false;
  testing::write_run(d, Scenario{}, c);
  const Recording rec = read_recording(d.string(), Scenario{});
  EXPECT_FALSE(rec.has_estimates || rec.has_sensors || rec.has_messages || rec.has_particles);
  EXPECT_EQ(rec.truth.size(), 4u);
}

TEST(Recording, ReadsCovariancesWhereEstimatesHaveThem) {
  const auto d = fresh_dir("rec_cov");
  write_text(d / "truth.csv", minimal_truth());
  write_text(d / "estimates.csv",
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
  EXPECT_TRUE(rec.covariance(0, 1).empty());                         // empty cells: none reported
  // A recording from before the covariance columns reads as having none.
  write_text(d / "estimates.csv", "t,observer,object,x,y,theta,vx,vy,omega\n0.000000,alpha,ball,1,2,0,0,0,0\n");
  EXPECT_FALSE(read_recording(d.string(), Scenario{}).has_covariances);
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
  testing::RunContent c;
  c.duration = 0.3;
  c.particles = true;
  testing::write_run(d, sc, c);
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
        BadCase{"time_far_away", "truth.csv", minimal_truth() + "1e308,alpha,0,0,0,0,0,0\n", "is not one of the run's periods"},
        BadCase{"time_between_periods", "truth.csv", minimal_truth() + "0.5,alpha,0,0,0,0,0,0\n", "is not one of the run's periods"},
        BadCase{"unknown_robot", "truth.csv", minimal_truth() + "1.5,delta,0,0,0,0,0,0\n", "'delta' is not one of"},
        BadCase{"missing_column", "truth.csv", "t,object,x,y,theta\n0,alpha,0,0,0\n", "missing column 'vx'"},
        BadCase{"empty", "truth.csv", "", "empty file"},
        BadCase{"no_rows", "truth.csv", kTruthHeader, "no rows"},
        BadCase{"robot_absent", "truth.csv", std::string(kTruthHeader) + "0,alpha,0,0,0,0,0,0\n0,ball,0,0,0,0,0,0\n",
                "no rows for robot 'beta'"},
        BadCase{"binary", "truth.csv", std::string("t,object\0\x01", 10) + "\n", "binary"},
        BadCase{"estimate_observer", "estimates.csv", "t,observer,object,x,y,theta,vx,vy,omega\n0,ball,alpha,0,0,0,0,0,0\n",
                "'ball' is not one of the scenario's robots"},
        BadCase{"estimate_ragged", "estimates.csv", "t,observer,object,x,y,theta,vx,vy,omega\n0,alpha,alpha,0\n",
                "row has 4 cells"},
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
}  // namespace wmsim::render
