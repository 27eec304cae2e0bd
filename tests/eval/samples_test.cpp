#include "eval/samples.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
std::filesystem::path fresh_dir(const std::string& name) { return test_support::fresh_test_dir("eval/" + name); }
using test_support::slurp;

ErrorSamples some_samples() {
  ErrorSamples s;
  Rng rng(4, "samples");
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    for (std::size_t j = 0; j < 10 * i + 3; ++j) s.series[i].push_back(static_cast<float>(rng.uniform(0, 5)));
  }
  s.of(TargetKind::teammate, Quantity::twist).clear();  // an empty series too
  return s;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

void expect_input_error_naming(const std::string& path, const std::function<void()>& f) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Samples, NamesAndOrder) {
  EXPECT_EQ(target_kind_name(kStatistics[0].kind), "self");
  EXPECT_EQ(quantity_name(kStatistics[0].quantity), "pose");
  EXPECT_EQ(target_kind_name(kStatistics[3].kind), "teammate");
  EXPECT_EQ(quantity_name(kStatistics[3].quantity), "twist");
  EXPECT_EQ(quantity_name(kStatistics[5].quantity), "velocity");
  EXPECT_EQ(statistic_index(TargetKind::ball, Quantity::position), 4u);
  EXPECT_THROW(statistic_index(TargetKind::ball, Quantity::pose), std::invalid_argument);
  // Every statistic finds its own place, and no other pair of codes finds one.
  for (std::size_t i = 0; i < kNumAllStatistics; ++i)
    EXPECT_EQ(statistic_index(kAllStatistics[i].kind, kAllStatistics[i].quantity), i);
  int pairs = 0;
  for (unsigned k = 0; k < 4; ++k)
    for (unsigned q = 0; q < 11; ++q) {
      try {
        statistic_index(static_cast<TargetKind>(k), static_cast<Quantity>(q));
        ++pairs;
      } catch (const std::invalid_argument&) {
      }
    }
  EXPECT_EQ(pairs, static_cast<int>(kNumAllStatistics));
  EXPECT_THROW(statistic_index(static_cast<TargetKind>(9), Quantity::pose), std::invalid_argument);
}

TEST(Samples, ErrorsBinRoundTripsExactly) {
  const auto d = fresh_dir("bin_roundtrip");
  const ErrorSamples s = some_samples();
  const std::string p = (d / "errors.bin").string();
  write_error_samples(p, s);
  EXPECT_FALSE(fs::exists(p + ".partial"));
  const ErrorSamples r = read_error_samples(p);
  for (std::size_t i = 0; i < kNumStatistics; ++i) EXPECT_EQ(r.series[i], s.series[i]) << i;
  // Header + 6 series entries + 4 bytes a sample + checksum.
  std::size_t total = 0;
  for (const auto& x : s.series) total += x.size();
  EXPECT_EQ(fs::file_size(p), 16 + 6 * 16 + 4 * total + 8);
  const std::string bytes = slurp(p);
  EXPECT_EQ(bytes.substr(0, 8), std::string("WMSERRS\0", 8));
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 1);  // version, little-endian
  EXPECT_EQ(static_cast<unsigned char>(bytes[12]), 6);
  EXPECT_EQ(static_cast<unsigned char>(bytes[16 + 4 * 16]), 2);      // fifth series: ball
  EXPECT_EQ(static_cast<unsigned char>(bytes[16 + 4 * 16 + 1]), 2);  // position
  EXPECT_EQ(static_cast<unsigned char>(bytes[16 + 4 * 16 + 8]), s.series[4].size());
}

TEST(Samples, AnOpponentsRunsErrorsBinHoldsThirteenSeriesAndRoundTrips) {
  const auto d = fresh_dir("bin_opponents");
  ErrorSamples s = some_samples();
  EXPECT_FALSE(s.has_opponents());
  s.of(TargetKind::opponents, Quantity::gospa) = {0.5f, 1.0f};
  s.of(TargetKind::opponents, Quantity::cardinality_error) = {0.0f, 2.0f, 1.0f};
  EXPECT_TRUE(s.has_opponents());
  const std::string p = (d / "errors.bin").string();
  write_error_samples(p, s);
  EXPECT_EQ(static_cast<unsigned char>(slurp(p)[12]), 13);
  const ErrorSamples r = read_error_samples(p);
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) EXPECT_EQ(r.series[i], s.series[i]) << i;
  // A file from before assigned_error lists twelve series: it reads, the thirteenth empty.
  std::string bytes = slurp(p);
  bytes[12] = 12;
  bytes.erase(16 + 12 * 16, 16);  // assigned_error's entry, the last; it has no samples
  const std::uint64_t h = fnv1a64(std::string_view(bytes.data(), bytes.size() - 8));
  for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>(h >> (8 * i));
  const std::string old = (d / "old.bin").string();
  write_bytes(old, bytes);
  const ErrorSamples o = read_error_samples(old);
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) EXPECT_EQ(o.series[i], s.series[i]) << i;
  const auto rows = summary_rows("T", "good", s);
  ASSERT_EQ(rows.size(), kNumAllStatistics);
  EXPECT_EQ(target_kind_name(rows[10].kind), "opponents");
  EXPECT_EQ(quantity_name(rows[10].quantity), "cardinality_error");
  EXPECT_EQ(quantity_unit(rows[10].quantity), "targets");
  write_summary_csv((d / "summary.csv").string(), rows);
  EXPECT_EQ(read_summary_csv((d / "summary.csv").string()).size(), kNumAllStatistics);
}

TEST(Samples, TruncatedOrCorruptErrorsBinIsAnInputErrorNamingTheFile) {
  const auto d = fresh_dir("bin_corrupt");
  const std::string good = (d / "good.bin").string();
  write_error_samples(good, some_samples());
  const std::string bytes = slurp(good);
  const std::string p = (d / "errors.bin").string();
  for (std::size_t len :
       {std::size_t{0}, std::size_t{7}, std::size_t{15}, std::size_t{60}, bytes.size() - 9, bytes.size() - 1}) {
    write_bytes(p, bytes.substr(0, len));
    expect_input_error_naming(p, [&] { read_error_samples(p); });
  }
  std::string flipped = bytes;
  flipped[200] ^= 0x10;
  write_bytes(p, flipped);
  expect_input_error_naming(p, [&] { read_error_samples(p); });
  write_bytes(p, bytes + "x");
  expect_input_error_naming(p, [&] { read_error_samples(p); });
  expect_input_error_naming((d / "missing.bin").string(), [&] { read_error_samples((d / "missing.bin").string()); });
}

TEST(Samples, NonFiniteSamplesAreRefusedAndRejected) {
  const auto d = fresh_dir("bin_nan");
  ErrorSamples s;
  s.series[0] = {1.0f, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_THROW(write_error_samples((d / "x.bin").string(), s), std::logic_error);
  // A file that holds a NaN with a valid checksum: the reader still rejects it.
  s.series[0] = {1.0f, 2.0f};
  const std::string p = (d / "errors.bin").string();
  write_error_samples(p, s);
  std::string bytes = slurp(p);
  const std::size_t at = 16 + 6 * 16 + 4;  // the second sample
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&bytes[at], &nan, 4);
  const std::uint64_t h = fnv1a64(std::string_view(bytes.data(), bytes.size() - 8));
  for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>(h >> (8 * i));
  write_bytes(p, bytes);
  try {
    read_error_samples(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(Samples, SummaryCsvRoundTrips) {
  const auto d = fresh_dir("summary_roundtrip");
  const std::string p = (d / "summary.csv").string();
  const auto rows = summary_rows("R", "good", some_samples());
  write_summary_csv(p, rows);
  const std::string text = slurp(p);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "variant,network,target_kind,quantity,n,min,q1,median,q3,max,mean,report_times,coverage");
  // Unknown report times (none given): both columns empty.
  EXPECT_NE(text.find("\nR,good,teammate,twist,0,,,,,,,,\n"), std::string::npos) << text;
  const auto back = read_summary_csv(p);
  ASSERT_EQ(back.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(back[i].kind, kStatistics[i].kind);
    EXPECT_EQ(back[i].quantity, kStatistics[i].quantity);
    EXPECT_EQ(back[i].summary.n, rows[i].summary.n);
    if (rows[i].summary.n) {
      EXPECT_NEAR(back[i].summary.median, rows[i].summary.median, 5e-7);
    }
  }
}

TEST(Samples, BadSummaryCsvIsAnInputErrorNamingTheFile) {
  const auto d = fresh_dir("summary_bad");
  const std::string p = (d / "summary.csv").string();
  const std::string header = "variant,network,target_kind,quantity,n,min,q1,median,q3,max,mean\n";
  for (const std::string& body : std::vector<std::string>{
           std::string(""),                                            // empty
           header + "R,good,self,pose,3,0.1,0.2,0.3,0.4,0.5,0.3",      // truncated last line
           header + "R,good,self,pose,3,0.1,0.2,0.3,0.4,0.5\n",        // a cell short
           header + "R,good,robot,pose,3,0.1,0.2,0.3,0.4,0.5,0.3\n",   // bad kind
           header + "R,good,self,angle,3,0.1,0.2,0.3,0.4,0.5,0.3\n",   // bad quantity
           header + "R,good,self,pose,2.5,0.1,0.2,0.3,0.4,0.5,0.3\n",  // n not a count
           header + "R,good,self,pose,3,0.1,0.2,0.3,0.4,x,0.3\n",      // not a number
           header + "R,good,self,pose,3,0.1,0.2,0.3,0.4,nan,0.3\n",    // not finite
           header + "R,good,self,pose,3,0.1,0.4,0.3,0.2,0.5,0.3\n",    // out of order
           header + "R,good,self,pose,3,,,,,,\n",                      // empty with n > 0
           std::string("variant,network\nR,good\n"),                   // columns missing
       }) {
    write_bytes(p, body);
    expect_input_error_naming(p, [&] { read_summary_csv(p); });
  }
}

}  // namespace
}  // namespace wmsim
