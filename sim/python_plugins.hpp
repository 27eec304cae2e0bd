#pragma once
// Python world-model plugins: --plugin PATH.py runs the module in an embedded CPython
// (pybind11) and registers the world-model classes its WORLD_MODELS dict names, which then are
// variants like the C++ ones (docs/plugins.md, "Python"). Numbers go in and out as numpy arrays.

#include <string>

namespace wmsim {

// Loads the Python module at `path` and registers its world models. PluginError when the file
// cannot be imported (its exception and traceback quoted), or lacks a WORLD_MODELS dict of
// name -> class; a name taken is the plugin's error too.
void load_python_plugin(const std::string& path);

}  // namespace wmsim
