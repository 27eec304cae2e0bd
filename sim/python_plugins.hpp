#pragma once
// Python world-model plugins: --plugin PATH.py runs the module in an embedded CPython
// (pybind11) and registers the world-model classes its WORLD_MODELS dict names, which then are
// variants like the C++ ones (docs/plugins.md, "Python"). Numbers go in and out as numpy arrays.

#include <string>

namespace wmsim {

// The version of the Python plugin protocol (the calls, the dicts and arrays they pass): a module
// declares the one it follows as INTERFACE_VERSION and is refused under any other. Raised
// whenever the protocol changes; its history is in docs/plugins.md.
inline constexpr int kPythonPluginInterfaceVersion = 1;

// Loads the Python module at `path` and registers its world models. PluginError when the file
// cannot be imported (its exception and traceback quoted), declares no INTERFACE_VERSION or
// another than this wmsim's, or lacks a WORLD_MODELS dict of name -> class; a name taken is the
// plugin's error too.
void load_python_plugin(const std::string& path);

}  // namespace wmsim
