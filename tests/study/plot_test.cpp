#include "study/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "base/errors.hpp"
#include "study/sweep.hpp"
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
  const std::string png = compare_variants(dir.string(), "R", "S", {"good", {}, "", {}, {}, false});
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

// A sweep with one numeric axis k: errors grow as k for R and as 2k for S.
fs::path make_grid(const std::string& name) {
  const auto dir = fresh_dir(name);
  const SweepGrid g{{"R", "S"}, {"good", "bad"}, {1, 2}, {{"k", {"0.05", "0.2", "1"}}, {"w", {"a", "b"}}}, {}, {}};
  write_sweep_definition(dir.string(), g);
  for (const auto& j : make_sweep_jobs(dir.string(), g)) {
    const double k = std::stod(j.axis_values()[0]);
    fake_run(j, 60, [k](const std::string& v, const std::string&, Statistic) { return (v == "S" ? 2.0 : 1.0) * k; });
  }
  return dir;
}

TEST(Plot, SensitivityFigureDrawsEachVariantAgainstTheAxisWithItsNumbers) {
  const auto dir = make_grid("plot_sensitivity");
  SensitivityOptions o;
  o.x = "k";
  o.where = {{"w", "b"}};
  const std::string png = plot_sensitivity(dir.string(), o);
  EXPECT_EQ(png, (dir / "figures" / "sensitivity-k-ball-position-w=b.png").string());
  const auto info = inspect_png(png);
  EXPECT_TRUE(info.signature_ok);
  EXPECT_GE(info.width, 1000u);
  EXPECT_GT(info.distinct_colours, 20u);
  // The numbers beside it: one row per variant, network and value; S's medians twice R's, and
  // growing with k.
  const std::string csv = testing::slurp(dir / "figures" / "sensitivity-k-ball-position-w=b.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "variant,network,k,seeds,n,q1,median,q3,mean");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 3);
  std::map<std::string, double> median;
  std::istringstream lines(csv.substr(csv.find('\n') + 1));
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> c;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 9u) << line;
    EXPECT_EQ(c[3], "2");  // two seeds per point
    median[c[0] + "-" + c[1] + "-" + c[2]] = std::stod(c[6]);
  }
  EXPECT_NEAR(median["S-good-0.2"] / median["R-good-0.2"], 2.0, 0.02);
  EXPECT_LT(median["R-bad-0.05"], median["R-bad-0.2"]);
  EXPECT_LT(median["R-bad-0.2"], median["R-bad-1"]);
}

TEST(Plot, SensitivityFigureRefusesWhatTheSweepDoesNotHold) {
  const auto dir = make_grid("plot_sensitivity_input");
  SensitivityOptions o;
  o.x = "k";
  EXPECT_THROW(plot_sensitivity(dir.string(), o), InputError);  // w is open
  o.where = {{"w", "a"}};
  o.x = "nope";
  EXPECT_THROW(plot_sensitivity(dir.string(), o), InputError);
  o.x = "k";
  o.where = {{"k", "1"}};
  EXPECT_THROW(plot_sensitivity(dir.string(), o), InputError);  // the x axis cannot be fixed
  o.where = {{"w", "a"}};
  o.variants = {"Q"};
  EXPECT_THROW(plot_sensitivity(dir.string(), o), InputError);
  o.variants = {"S"};
  EXPECT_NO_THROW(plot_sensitivity(dir.string(), o));
}

}  // namespace
}  // namespace wmsim
