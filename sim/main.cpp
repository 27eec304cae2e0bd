#include <string>
#include <vector>

#include "sim/cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return wmsim::run_cli(args);
}
