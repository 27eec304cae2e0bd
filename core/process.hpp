#pragma once
// Running another program (gnuplot, sbatch) and taking what it prints.

#include <string>
#include <vector>

namespace wmsim {

struct ProgramResult {
  int status = 0;      ///< the wait status (WIFEXITED, WEXITSTATUS, ...)
  std::string output;  ///< what it wrote on standard output and standard error, interleaved
  bool succeeded() const;  ///< exited with status 0
  std::string describe() const;  ///< "exit status 3", "killed by signal 9"
};

// Runs argv[0] (looked up in PATH) with the other words as its arguments, no input, and waits for
// it. A program that cannot be started at all is a std::runtime_error "cannot run PROGRAM: why".
ProgramResult run_program(const std::vector<std::string>& argv);

}  // namespace wmsim
