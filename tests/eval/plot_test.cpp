#include "eval/plot.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/errors.hpp"
#include "eval/sweep.hpp"
#include "fake_run.hpp"
#include "png_check.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::fresh_dir;
using testing::inspect_png;

// B's errors are 60 % of A's except the ball velocity; medium and bad are worse.
double scale(const std::string& variant, const std::string& network, Statistic s) {
  double k = network == "good" ? 0.1 : network == "medium" ? 0.2 : 0.3;
  if (variant == "S" && s.quantity != Quantity::velocity) k *= 0.6;
  return k;
}

fs::path make_sweep(const std::string& name, const std::vector<std::string>& networks) {
  const auto dir = fresh_dir(name);
  for (const auto& j : make_sweep_jobs(dir.string(), {"R", "S"}, networks, {1, 2})) fake_run(j, 150, scale);
  return dir;
}

TEST(Plot, CompareWritesAReadablePng) {
  const auto dir = make_sweep("plot_one", {"good", "bad"});
  const std::string png = compare_variants(dir.string(), "R", "S", {"good", {}, "", {}, {}});
  EXPECT_EQ(png, (dir / "figures" / "compare-R-S-good.png").string());
  EXPECT_FALSE(fs::exists(png + ".partial"));
  const auto info = inspect_png(png);
  ASSERT_TRUE(info.signature_ok);
  EXPECT_EQ(info.width, 1500u);
  EXPECT_EQ(info.height, 950u);
  // Two fill colours, text, antialiasing: a blank or failed plot has a handful.
  EXPECT_GT(info.distinct_colours, 100u);
}

TEST(Plot, CompareOnAllNetworksAndCustomSize) {
  const auto dir = make_sweep("plot_all", {"good", "medium", "bad"});
  CompareOptions o;
  o.plot.width_px = 1200;
  o.plot.height_px = 800;
  const std::string png = compare_variants(dir.string(), "R", "S", o);
  EXPECT_EQ(fs::path(png).filename(), "compare-R-S-all.png");
  const auto info = inspect_png(png);
  ASSERT_TRUE(info.signature_ok);
  EXPECT_EQ(info.width, 1200u);
  EXPECT_EQ(info.height, 800u);
  EXPECT_GT(info.distinct_colours, 100u);
}

TEST(Plot, FigureWithMissingDataStillDraws) {
  const auto d = fresh_dir("plot_nodata");
  CompareFigure fig;
  fig.title = "A vs B";
  fig.series = {"A", "B"};
  fig.groups = {"good"};
  for (std::size_t p = 0; p < kNumStatistics; ++p) {
    const float k = static_cast<float>(p + 1);
    const std::vector<float> a = {0.1f * k, 0.2f * k, 0.3f * k, 0.4f * k, 2.0f * k};
    const std::vector<float> b = {0.1f * k, 0.15f * k, 0.2f * k, 0.25f * k};
    fig.boxes[p].resize(1);
    if (p != 3) fig.boxes[p][0] = {box_stats(a), box_stats(b)};  // teammate twist: no data
  }
  fig.boxes[1][0][1] = box_stats(std::vector<float>{});  // self twist: no data for B
  const std::string png = (d / "x.png").string();
  write_compare_figure(fig, png);
  EXPECT_TRUE(inspect_png(png).signature_ok);
}

TEST(Plot, GnuplotFailuresAreReported) {
  const auto dir = make_sweep("plot_fail", {"good"});
  CompareOptions o;
  o.plot.gnuplot = "false";  // runs and exits 1
  EXPECT_THROW(compare_variants(dir.string(), "R", "S", o), std::runtime_error);
  o.plot.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(compare_variants(dir.string(), "R", "S", o), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "figures" / "compare-R-S-all.png"));
}

TEST(Plot, UnknownVariantsOrNetworksAreInputErrors) {
  const auto dir = make_sweep("plot_input", {"good"});
  EXPECT_THROW(compare_variants(dir.string(), "R", "Q"), InputError);
  EXPECT_THROW(compare_variants(dir.string(), "R", "S", {"bad", {}, "", {}, {}}), InputError);
  EXPECT_THROW(compare_variants((dir / "missing").string(), "R", "S"), InputError);
}

}  // namespace
}  // namespace wmsim
