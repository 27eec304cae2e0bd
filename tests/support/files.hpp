#pragma once
// What the tests of every folder share. Temporary folders of a test process: all under one root, TMPDIR/wmsim_test_PID,
// removed when the process exits normally, so a test run leaves nothing behind (WMSIM_KEEP_TEST_DIRS=1 keeps them for a
// look). Two test processes never share a folder; a forked child's exit leaves its parent's root alone.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

namespace wmsim::test_support {

inline const std::filesystem::path& process_temp_root() {
  struct Root {
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("wmsim_test_" + std::to_string(::getpid()));
    pid_t owner = ::getpid();
    ~Root() {
      if (::getpid() != owner || std::getenv("WMSIM_KEEP_TEST_DIRS") != nullptr) return;
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

// A new, empty folder `name` (which may hold '/') under the process's root.
inline std::filesystem::path fresh_test_dir(const std::string& name) {
  const std::filesystem::path d = process_temp_root() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The whole file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace wmsim::test_support
