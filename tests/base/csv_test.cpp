#include "base/csv.hpp"

#include <unistd.h>
#include <gtest/gtest.h>

#include "base/assert.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "base/rng.hpp"

#include "base/errors.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) { return test_support::fresh_test_dir("csv/" + name); }

TEST(Csv, NumbersAreFixedSixDecimalsWithoutNegativeZero) {
  EXPECT_EQ(format_number(1.5), "1.500000");
  EXPECT_EQ(format_number(-0.0000001), "0.000000");
  EXPECT_EQ(format_number(-2.25), "-2.250000");
  EXPECT_EQ(format_number(1234567.0000004), "1234567.000000");
}

TEST(Csv, WriterCommitsUnderRealNameOnly) {
  const auto d = temp_dir("commit");
  const std::string p = (d / "t.csv").string();
  {
    CsvWriter w(p, {"a", "b"});
    w.cell(1.0).cell("x");
    w.end_row();
    EXPECT_TRUE(fs::exists(p + ".partial"));
    EXPECT_FALSE(fs::exists(p));
    w.commit();
  }
  EXPECT_TRUE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p + ".partial"));
  std::ifstream in(p);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(all, "a,b\n1.000000,x\n");
}

TEST(Csv, UncommittedWriterLeavesNothing) {
  const auto d = temp_dir("abandon");
  const std::string p = (d / "t.csv").string();
  {
    CsvWriter w(p, {"a"});
    w.cell(1);
    w.end_row();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p + ".partial"));
}

TEST(CsvDeathTest, WrongCellCountIsAnInternalError) {
#if WMSIM_ASSERTS_ON
  const auto d = temp_dir("cells");
  EXPECT_DEATH(
      {
        CsvWriter w((d / "t.csv").string(), {"a", "b"});
        w.cell(1);
        w.end_row();
      },
      "fewer cells");
  EXPECT_DEATH(
      {
        CsvWriter w((d / "u.csv").string(), {"a"});
        w.cell(1).cell(2);
      },
      "more cells");
#else
  GTEST_SKIP() << "internal invariants are checked in Debug and sanitizer builds only";
#endif
}

TEST(Csv, ReaderRoundTripsAndReportsBadCells) {
  const auto d = temp_dir("read");
  const std::string p = (d / "t.csv").string();
  {
    std::ofstream o(p);
    o << "t,name,x\n0.5,alpha,1.25\n1.0,beta,\n2.0,gamma,zz\n";
  }
  const CsvTable t = CsvTable::read(p, {"t", "x"});
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.text(1, t.column("name")), "beta");
  EXPECT_DOUBLE_EQ(t.number(0, t.column("x")), 1.25);
  EXPECT_TRUE(std::isnan(t.number(1, 2, true)));
  EXPECT_THROW(t.number(1, 2), InputError);
  try {
    t.number(2, 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":4:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zz"), std::string::npos) << e.what();
  }
}

TEST(Csv, ReaderRejectsMissingTruncatedRaggedAndMissingColumn) {
  const auto d = temp_dir("bad");
  EXPECT_THROW(CsvTable::read((d / "none.csv").string(), {}), InputError);
  const std::string trunc = (d / "trunc.csv").string();
  {
    std::ofstream o(trunc);
    o << "a,b\n1,2\n3";
  }
  EXPECT_THROW(CsvTable::read(trunc, {}), InputError);
  const std::string ragged = (d / "ragged.csv").string();
  {
    std::ofstream o(ragged);
    o << "a,b\n1,2,3\n";
  }
  EXPECT_THROW(CsvTable::read(ragged, {}), InputError);
  const std::string ok = (d / "ok.csv").string();
  {
    std::ofstream o(ok);
    o << "a,b\n1,2\n";
  }
  EXPECT_THROW(CsvTable::read(ok, {"c"}), InputError);
  const std::string empty = (d / "empty.csv").string();
  { std::ofstream o(empty); }
  EXPECT_THROW(CsvTable::read(empty, {}), InputError);
}

// Every number reads as std::from_chars reads it, to the bit: the recordings' own fixed decimals,
// and the forms around them (signs, no decimals, 15 to 17 digits, exponents, halfway cases,
// leading zeros, nan and inf); what from_chars refuses is refused.
TEST(Csv, NumbersReadExactlyAsFromChars) {
  std::vector<std::string> cells = {"0",
                                    "-0",
                                    "0.000000",
                                    "-0.000000",
                                    "1.",
                                    ".5",
                                    "-.5",
                                    "+1",
                                    "1e5",
                                    "1.5E-3",
                                    "nan",
                                    "inf",
                                    "-inf",
                                    "0.1",
                                    "0.3",
                                    "123456789012345",
                                    "1234567890123456",
                                    "0.000000000000001",
                                    "9007199254740993",
                                    "2.2250738585072014e-308",
                                    "00012.500",
                                    "1-2",
                                    "--1",
                                    "1..2",
                                    " 1",
                                    "0x10",
                                    "999999999999999",
                                    "-999999999.999999",
                                    "0.1000000000000000055511151231257827"};
  Rng rng(29, "csv/numbers");
  for (int i = 0; i < 20000; ++i) {
    // The recordings' form (fixed, 6 decimals) of values of every scale, and random digit strings.
    cells.push_back(format_number(rng.uniform(-1.0, 1.0) * std::pow(10.0, rng.uniform(-7.0, 12.0))));
    std::string d = rng.uniform(0.0, 1.0) < 0.5 ? "-" : "";
    const int whole = static_cast<int>(rng.below(12)) + 1, frac = static_cast<int>(rng.below(12));
    for (int k = 0; k < whole; ++k) d.push_back(static_cast<char>('0' + rng.below(10)));
    if (frac > 0) d.push_back('.');
    for (int k = 0; k < frac; ++k) d.push_back(static_cast<char>('0' + rng.below(10)));
    cells.push_back(d);
  }
  std::string text = "x\n";
  for (const std::string& c : cells) text += c + "\n";
  const CsvTable t = CsvTable::parse(text, "numbers.csv", {"x"});
  ASSERT_EQ(t.rows(), cells.size());
  for (std::size_t r = 0; r < cells.size(); ++r) {
    const std::string& c = cells[r];
    double expected = 0;
    const auto res = std::from_chars(c.data(), c.data() + c.size(), expected);
    if (res.ec != std::errc() || res.ptr != c.data() + c.size()) {
      EXPECT_THROW(t.number(r, 0), InputError) << c;
      continue;
    }
    double got = 0;
    ASSERT_NO_THROW(got = t.number(r, 0)) << c;
    std::uint64_t a, b;
    std::memcpy(&a, &expected, sizeof a);
    std::memcpy(&b, &got, sizeof b);
    EXPECT_EQ(a, b) << c;
  }
}

// shortest_chars writes what std::to_chars writes, byte for byte: for the recordings' numbers
// read back (every magnitude from 1e-6 to 2^31, with trailing zeros, both signs, at the choice
// between fixed and scientific) and for any other double.
TEST(Csv, ShortestCharsIsToChars) {
  Rng rng(31, "csv/shortest");
  std::vector<double> xs = {0.0,
                            -0.0,
                            1e-6,
                            -1e-6,
                            1e-5,
                            1e-4,
                            1e-3,
                            0.00012,
                            0.000012,
                            100000.0,
                            1e9,
                            2147483647.0,
                            2147483648.0,
                            123456.0,
                            1200000.0,
                            0.1,
                            0.5,
                            1.0,
                            9.999999,
                            1e-7,
                            5e-324,
                            1e300,
                            std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  for (int i = 0; i < 400000; ++i) {
    const double scale = std::pow(10.0, static_cast<double>(rng.below(16)));  // 1 to 1e15 millionths
    const double m = std::floor(rng.uniform(0.0, 1.0) * scale) * std::pow(10.0, static_cast<double>(rng.below(4)));
    const double v = (rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * m;
    xs.push_back(v / 1e6);  // a recording's number
    xs.push_back(CsvTable::parse("x\n" + format_number(v / 1e6) + "\n", "n", {}).number(0, 0));
    xs.push_back(rng.uniform(-1.0, 1.0) * std::pow(2.0, rng.uniform(-30.0, 40.0)));  // any double
  }
  for (const double x : xs) {
    char a[32], b[32];
    const char* ea = std::to_chars(a, a + sizeof a, x).ptr;
    const char* eb = shortest_chars(b, b + sizeof b, x);
    ASSERT_EQ(std::string_view(a, static_cast<std::size_t>(ea - a)),
              std::string_view(b, static_cast<std::size_t>(eb - b)))
        << x;
  }
}

// A pipe (no size, no seeking) reads whole, as a file does, however much more it holds than the
// reader first makes room for; a folder is refused as bad input.
TEST(Csv, APipeReadsWholeAndAFolderIsRefused) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  constexpr int kRows = 40000;  // about 0.5 MB: more than a pipe holds, and than the first room
  std::string text = "row,x\n";
  for (int i = 0; i < kRows; ++i) text += std::to_string(i) + "," + format_number(i * 0.5) + "\n";
  std::thread writer([&] {
    for (std::size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(fds[1], text.data() + at, text.size() - at);
      if (n <= 0) break;
      at += static_cast<std::size_t>(n);
    }
    ::close(fds[1]);
  });
  const CsvTable t = CsvTable::read("/proc/self/fd/" + std::to_string(fds[0]), {"row", "x"});
  writer.join();
  ::close(fds[0]);
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(t.number(kRows - 1, 1), (kRows - 1) * 0.5);
  EXPECT_THROW(CsvTable::read(temp_dir("folder").string(), {}), InputError);
}

// A file of megabytes reads whole, every row where it was written.
TEST(Csv, ALargeFileReadsWhole) {
  const std::string p = (temp_dir("large") / "large.csv").string();
  constexpr int kRows = 150000;  // about 2.6 MB
  {
    std::ofstream o(p);
    o << "row,x\n";
    for (int i = 0; i < kRows; ++i) o << i << "," << format_number(i * 0.001) << "\n";
  }
  const CsvTable t = CsvTable::read(p, {"row", "x"});
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(kRows));
  for (int i : {0, 1, 65535, 65536, kRows - 1}) {
    EXPECT_EQ(t.number(static_cast<std::size_t>(i), 0), i);
    EXPECT_EQ(t.text(static_cast<std::size_t>(i), 1), format_number(i * 0.001));
  }
}

}  // namespace
}  // namespace wmsim
