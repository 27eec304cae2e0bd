#include "base/files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

using test_support::slurp;

TEST(Files, WritesThroughAPartialFileAndRenames) {
  const fs::path d = test_support::fresh_test_dir("files/ok");
  const std::string path = (d / "a.txt").string();
  write_file_atomically(path, std::string("one\0two", 7));
  EXPECT_EQ(slurp(path), std::string("one\0two", 7));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  write_file_atomically(path, "replaced");
  EXPECT_EQ(slurp(path), "replaced");
}

TEST(Files, AFailedWriteNamesTheFileAndLeavesNothing) {
  const fs::path d = test_support::fresh_test_dir("files/bad");
  const std::string path = (d / "missing-folder" / "a.txt").string();
  try {
    write_file_atomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a.txt.partial"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  // A folder already standing where the file should go: the rename fails, the .partial goes.
  const fs::path blocked = d / "blocked";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(write_file_atomically(blocked.string(), "x"), std::runtime_error);
  EXPECT_FALSE(fs::exists(blocked.string() + ".partial"));
  EXPECT_TRUE(fs::is_directory(blocked));
}

}  // namespace
}  // namespace wmsim
