#pragma once
// Runs the wmsim program as a user would, capturing exit status, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/files.hpp"

namespace wmsim::test {

struct CliResult {
  int status = -1;
  std::string out, err;
};

using test_support::slurp;

// A new empty folder of this test process (two test runs at once never share one).
inline std::filesystem::path fresh_dir(const std::string& name) { return test_support::fresh_test_dir("cli/" + name); }

// `args` is pasted into a shell command line after the program path.
inline CliResult wmsim(const std::string& args) {
  static int counter = 0;
  const auto dir = test_support::process_temp_root() / "cli_capture";
  std::filesystem::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto out = dir / ("out_" + tag), err = dir / ("err_" + tag);
  const std::string cmd = std::string(WMSIM_EXE) + " " + args + " </dev/null >" + out.string() + " 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Starts wmsim with `args` in the background (no input, output discarded); returns its pid.
inline pid_t spawn_wmsim(const std::string& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = std::string("exec ") + WMSIM_EXE + " " + args + " >/dev/null 2>&1 </dev/null";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

}  // namespace wmsim::test
