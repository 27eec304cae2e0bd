#include "base/csv.hpp"

#include <unistd.h>
#include <gtest/gtest.h>

#include "base/assert.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace wmsim
