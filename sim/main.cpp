#include <string>
#include <vector>

#include "sim/cli.hpp"
#include "sim/plugins.hpp"
#include "sim/python_plugins.hpp"

int main(int argc, char** argv) {
  // The program embeds a Python for --plugin PATH.py.
  wmsim::set_python_plugin_loader(wmsim::load_python_plugin);
  std::vector<std::string> args(argv + 1, argv + argc);
  return wmsim::run_cli(args);
}
