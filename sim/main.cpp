#include <string>
#include <vector>

#include "sim/cli.hpp"
#include "sim/plugins.hpp"
#if WMSIM_WITH_PYTHON
#include "sim/python_plugins.hpp"
#endif

int main(int argc, char** argv) {
  // The program embeds a Python for --plugin PATH.py.
#if WMSIM_WITH_PYTHON
  wmsim::set_python_plugin_loader(wmsim::load_python_plugin);
#endif
  std::vector<std::string> args(argv + 1, argv + argc);
  return wmsim::run_cli(args);
}
