// Beyond the thesis, end to end through the program: every run's consistency.csv, the report's
// consistency section and figure, a hypothesis judged, and the walls' table of a sweep over
// estimators.ball_walls.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/sim/cli_support.hpp"

namespace wmsim::test {
namespace {

namespace fs = std::filesystem;

TEST(Beyond, TheReportJudgesAHypothesisTheCovariancesAndTheWalls) {
  const fs::path dir = fresh_dir("beyond");
  const auto sweep = wmsim(
      "sweep --variants SB,SBO --networks good --seeds 6 --duration 3 --record samples "
      "--grid estimators.ball_walls=off,on --jobs 2 --out " +
      dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_TRUE(fs::exists(dir / "runs" / "estimators.ball_walls=on" / "SBO-good-3" / "consistency.csv"));
  const auto report = wmsim("report " + dir.string() + " --where estimators.ball_walls=on");
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string md = slurp(dir / "report-estimators.ball_walls=on.md");
  for (const char* words : {"## Consistency of the reported covariances", "| SBO | good | ball position | 2 | 6 | ",
                            "| per-run NEES: median | interval | mean | verdict |", "## Beyond the thesis",
                            "### Hypothesis b: SB vs SBO (good network)", "ball velocity: SBO lower than SB",
                            "### The walls in the ball's predictions", "| SBO | good | "}) {
    EXPECT_NE(md.find(words), std::string::npos) << words << "\n" << md;
  }
  // Six independent runs (the fewest with a 95 % sign-test interval): each row judged over them, by the median of their
  // time-averaged NEES.
  const std::size_t row = md.find("| SBO | good | ball position | 2 | 6 | ");
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_TRUE(line.find("| over |") != std::string::npos || line.find("| under |") != std::string::npos ||
              line.find("| consistent |") != std::string::npos)
      << line;
  // The test over runs at each second (nees.csv): six runs of 3 s, three robots' balls, four
  // times each (0.03, 1.02, 2.01 and 3 s): at most 12 pairs of track and time, the band chi2(12) / 6.
  const std::size_t anees = md.find("### ANEES at each second over the runs");
  ASSERT_NE(anees, std::string::npos) << md;
  const std::size_t arow = md.find("| SBO | good | ball position | 2 | 6 | [0.734, 3.89] | ", anees);
  ASSERT_NE(arow, std::string::npos) << md.substr(anees);
  const std::size_t times = md.find("] | ", arow) + 4;
  EXPECT_LE(std::stoi(md.substr(times, 3)), 12) << md.substr(arow, 200);
  EXPECT_GE(std::stoi(md.substr(times, 3)), 1) << md.substr(arow, 200);
  EXPECT_TRUE(fs::exists(dir / "runs" / "estimators.ball_walls=on" / "SBO-good-3" / "nees.csv"));
  // Variants the sweep did not run are not judged: hypotheses a, c to f and U stay out.
  EXPECT_EQ(md.find("Hypothesis a"), std::string::npos);
  EXPECT_EQ(md.find("The best variant"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "figures" / "consistency-estimators.ball_walls=on.png"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "compare-SB-SBO-good-estimators.ball_walls=on.png")) << "figures: " << [&] {
    std::string names;
    for (const auto& e : fs::directory_iterator(dir / "figures")) names += e.path().filename().string() + " ";
    return names;
  }();
}

TEST(Beyond, EveryNewVariantRunsScoresItsCovariancesAndStaysOutOfTheThesisGrid) {
  const fs::path dir = fresh_dir("beyond_variants");
  const std::string variants = "SV,SBO,SI,SX,SR,TK,TE,U";
  const auto sweep =
      wmsim("sweep --variants " + variants + " --networks bad --seeds 1 --duration 3 --jobs 2 --out " + dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  for (const char* v : {"SV", "SBO", "SI", "SX", "SR", "TK", "TE", "U"}) {
    const std::string csv = slurp(dir / "runs" / (std::string(v) + "-bad-1") / "consistency.csv");
    EXPECT_NE(csv.find(std::string(v) + ",bad,ball,position,2,"), std::string::npos) << v << ":\n" << csv;
    EXPECT_NE(csv.find(std::string(v) + ",bad,self,pose,3,"), std::string::npos) << v << ":\n" << csv;
  }
  // They are listed with their walls on, after the thesis's ten, and a default sweep runs the ten.
  const auto listed = wmsim("variants");
  ASSERT_EQ(listed.status, 0);
  EXPECT_LT(listed.out.find("\nT "), listed.out.find("\nSV "));
  const std::string u = listed.out.substr(listed.out.find("\nU "), 80);
  EXPECT_NE(u.find("pose_twist_ekf"), std::string::npos) << u;
  EXPECT_NE(u.find("oosm_kf_vision"), std::string::npos) << u;
  EXPECT_NE(u.find(" on     on "), std::string::npos) << u;
  const fs::path plain = fresh_dir("beyond_default");
  const auto def = wmsim("sweep --networks good --seeds 1 --duration 1 --jobs 2 --out " + plain.string());
  ASSERT_EQ(def.status, 0) << def.err;
  std::size_t runs = 0;
  for (const auto& e : fs::directory_iterator(plain / "runs")) runs += e.is_directory();
  EXPECT_EQ(runs, 10u);
}

}  // namespace
}  // namespace wmsim::test
