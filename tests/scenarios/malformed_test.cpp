// The corpus of malformed scenarios: each must be refused with a clear one-line InputError, quickly,
// never a crash or a hang. Files under malformed/ carry their expected message fragment in a first
// line "# expect: ..."; the rest are generated here (too large or too strange to commit).
#include <unistd.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/errors.hpp"
#include "scenarios/scenario_io.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(WMSIM_SOURCE_DIR) / "tests" / "scenarios" / "malformed";

// Loads the file and returns the error message; fails the test if it loads or takes too long.
std::string refusal(const fs::path& file) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string msg;
  try {
    load_scenario_file(file.string());
    ADD_FAILURE() << file << " was accepted";
  } catch (const InputError& e) {
    msg = e.what();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 5.0) << file << " took " << s << " s";
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
  EXPECT_LT(msg.size(), 400u) << msg;
  return msg;
}

std::string expected_fragment(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.rfind(tag, 0) == 0 ? first.substr(tag.size()) : "";
}

TEST(Malformed, CorpusFilesAreRefusedWithTheirMessage) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kCorpus)) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const std::string msg = refusal(e.path());
    std::string want = expected_fragment(e.path());
    if (e.path().filename() == "empty_file.yaml") want = "empty scenario";
    ASSERT_FALSE(want.empty()) << e.path() << " has no '# expect:' line";
    EXPECT_NE(msg.find(want), std::string::npos) << e.path().filename() << "\n  got:  " << msg << "\n  want: " << want;
    EXPECT_EQ(msg.rfind(e.path().string(), 0), 0u) << "message must start with the file name: " << msg;
  }
  EXPECT_GE(n, 30);
}

class Generated : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path dir = test_support::process_temp_root() / "malformed";
    fs::create_directories(dir);
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST_F(Generated, BinaryGarbage) {
  std::string junk;
  std::uint64_t x = 88172645463325252ULL;
  for (int i = 0; i < 4096; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    junk += static_cast<char>(x & 0xff);
  }
  EXPECT_NE(refusal(write("garbage.yaml", junk)).find("binary"), std::string::npos);
}

TEST_F(Generated, TwentyMegabyteFile) {
  std::string big = "duration: 3\n";
  while (big.size() < 20u << 20) big += "# padding padding padding padding padding padding padding padding\n";
  EXPECT_NE(refusal(write("big.yaml", big)).find("file too large"), std::string::npos);
}

TEST_F(Generated, DeepNesting) {
  const std::string deep = "duration: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_NE(refusal(write("deep.yaml", deep)).find("nesting too deep"), std::string::npos);
  std::string maps = "robots:\n";
  for (int i = 0; i < 1000; ++i)
    maps += std::string(static_cast<std::size_t>(1 + i), ' ') + "k" + std::to_string(i) + ":\n";
  EXPECT_NE(refusal(write("deep_maps.yaml", maps)).find("nesting too deep"), std::string::npos);
}

TEST_F(Generated, AliasBomb) {
  // Each level repeats the previous one ten times: 10^9 leaves if expanded.
  std::ostringstream y;
  y << "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    y << "a" << i << ": &a" << i << " [";
    for (int j = 0; j < 10; ++j) y << (j ? ", " : "") << "*a" << i - 1;
    y << "]\n";
  }
  EXPECT_NE(refusal(write("bomb.yaml", y.str())).find("unknown key"), std::string::npos);
  std::ostringstream z;
  z << "sensors:\n  vision:\n    landmarks: &l0 [[1, 1], [1, 1]]\n";
  z << "estimators: &b0 [*l0, *l0, *l0]\n";
  EXPECT_FALSE(refusal(write("bomb2.yaml", z.str())).empty());
}

TEST_F(Generated, TenThousandRobots) {
  std::string t = "robots:\n  team:\n";
  for (int i = 0; i < 10000; ++i) t += "    - {name: r" + std::to_string(i) + ", start: [0, 0, 0]}\n";
  EXPECT_NE(refusal(write("crowd.yaml", t)).find("10000 robots; allowed: 1 to 64"), std::string::npos);
}

}  // namespace
}  // namespace wmsim
