#pragma once
// The wmsim command line. main() is a thin wrapper so that tests can call commands in-process.

#include <string>
#include <vector>

namespace wmsim {

// Runs one command line (args without the program name). Returns the exit status: 0 success,
// 2 bad input, 1 anything else. Messages go to stderr, results to stdout.
int run_cli(const std::vector<std::string>& args);

}  // namespace wmsim
