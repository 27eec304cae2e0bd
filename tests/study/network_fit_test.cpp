// The folder of `wmsim network fit` (study/network_fit.hpp): its files, the figure, the printout,
// the replacement of an earlier fit and the refusal of a folder that is not one.
#include "study/network_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/rng.hpp"
#include "png_check.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::inspect_png;

// Two regimes of 30 ms messages: fast and reliable, slow and lossy, switching now and then.
fs::path write_trace(const fs::path& dir) {
  Rng rng(4, "test/fit_folder");
  std::ofstream out(dir / "two.csv");
  out << "send_time,latency\n";
  bool slow = false;
  for (int i = 0; i < 4000; ++i) {
    if (rng.uniform() < 0.03) slow = !slow;
    out << 0.03 * i << ",";
    if (rng.uniform() < (slow ? 0.4 : 0.03))
      out << "lost\n";
    else
      out << (slow ? 0.1 + rng.gamma(2.0, 0.05) : 0.01 + rng.gamma(2.0, 0.004)) << "\n";
  }
  return dir / "two.csv";
}

TEST(NetworkFitFolder, WritesEveryFileTheFigureAndTheBlock) {
  const fs::path dir = test_support::fresh_test_dir("study/network_fit");
  NetworkFitRequest q;
  q.trace_path = write_trace(dir).string();
  q.out_dir = (dir / "fit").string();
  q.trace_sha256 = "ab";
  const NetworkFitResult r = fit_network_trace(q);
  ASSERT_EQ(r.fits.size(), 3u);
  EXPECT_EQ(r.fits[r.chosen].states, 2);
  EXPECT_EQ(r.bic_best, 2);
  EXPECT_NEAR(r.interval_s, 0.03, 1e-9);
  EXPECT_EQ(r.interval_from, "the mean gap of send_time");
  for (const char* f : {"network.yaml", "fit.yaml", "cdf.csv", "qq.csv", "acf.csv", "loss_runs.csv", "fit.png"})
    EXPECT_TRUE(fs::is_regular_file(dir / "fit" / f)) << f;
  const auto png = inspect_png((dir / "fit" / "fit.png").string());
  ASSERT_TRUE(png.signature_ok);
  EXPECT_GT(png.distinct_colours, 100u);
  EXPECT_EQ(CsvTable::read((dir / "fit" / "qq.csv").string(), {"quantile", "trace_s", "model_s"}).rows(), 99u);
  EXPECT_EQ(CsvTable::read((dir / "fit" / "loss_runs.csv").string(), {"length", "trace", "model"}).rows(), 10u);
  const std::string text = network_fit_text(r);
  EXPECT_NE(text.find("4000 messages"), std::string::npos) << text;
  EXPECT_NE(text.find("condition: custom"), std::string::npos) << text;
  EXPECT_NE(text.find("<- least BIC"), std::string::npos) << text;
  const std::string yaml = test_support::slurp(dir / "fit" / "fit.yaml");
  EXPECT_NE(yaml.find("trace_sha256: ab"), std::string::npos);
  EXPECT_NE(yaml.find("bic_best_states: 2"), std::string::npos);
  // Again into the same folder: the earlier fit is replaced.
  EXPECT_NO_THROW(fit_network_trace(q));
  // Three states: no block, and the printout says why.
  q.states = 3;
  q.out_dir = (dir / "fit3").string();
  const NetworkFitResult r3 = fit_network_trace(q);
  EXPECT_TRUE(r3.scenario_block.empty());
  EXPECT_FALSE(fs::exists(dir / "fit3" / "network.yaml"));
  EXPECT_NE(network_fit_text(r3).find("no scenario block"), std::string::npos);
}

TEST(NetworkFitFolder, NeverReplacesAFolderOfOtherFiles) {
  const fs::path dir = test_support::fresh_test_dir("study/network_fit_foreign");
  NetworkFitRequest q;
  q.trace_path = write_trace(dir).string();
  q.out_dir = (dir / "mine").string();
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "thesis-notes.txt") << "keep me\n";
  EXPECT_ANY_THROW(fit_network_trace(q));
  EXPECT_EQ(test_support::slurp(dir / "mine" / "thesis-notes.txt"), "keep me\n");
  // A link the trace does not have.
  q.out_dir = (dir / "other").string();
  q.link = "a->b";
  EXPECT_THROW(fit_network_trace(q), InputError);
  EXPECT_FALSE(fs::exists(dir / "other"));
}

}  // namespace
}  // namespace wmsim
