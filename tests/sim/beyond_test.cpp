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
  const auto sweep = wmsim("sweep --variants SB,SBO --networks good --seeds 5 --duration 3 --record samples "
                           "--grid estimators.ball_walls=off,on --jobs 2 --out " + dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_TRUE(fs::exists(dir / "runs" / "estimators.ball_walls=on" / "SBO-good-3" / "consistency.csv"));
  const auto report = wmsim("report " + dir.string() + " --where estimators.ball_walls=on");
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string md = slurp(dir / "report-estimators.ball_walls=on.md");
  for (const char* words : {"## Consistency of the reported covariances", "| SBO | good | ball position | 2 | ",
                            "## Beyond the thesis", "### Hypothesis b: SB vs SBO (good network)",
                            "ball velocity: SBO lower than SB", "### The walls in the ball's predictions",
                            "| SBO | good | "}) {
    EXPECT_NE(md.find(words), std::string::npos) << words << "\n" << md;
  }
  // Variants the sweep did not run are not judged: hypotheses a, c to f and U stay out.
  EXPECT_EQ(md.find("Hypothesis a"), std::string::npos);
  EXPECT_EQ(md.find("The best variant"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "figures" / "consistency-estimators.ball_walls=on.png"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "compare-SB-SBO-good-estimators.ball_walls=on.png"))
      << "figures: " << [&] {
           std::string names;
           for (const auto& e : fs::directory_iterator(dir / "figures")) names += e.path().filename().string() + " ";
           return names;
         }();
}

}  // namespace
}  // namespace wmsim
