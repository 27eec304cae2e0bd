#pragma once
// Finding and loading libwmsim_ns3.so, the ns-3 side of network.model ns3 (comms/ns3_backend.hpp):
// only a process that makes an Ns3Network maps it, and ns-3's libraries with it. Built when ns-3
// was found (WMSIM_NS3).

#include <string>
#include <vector>

#include "comms/ns3_backend.hpp"

namespace wmsim::ns3b {

// Where the module is looked for, in order: beside the program or shared object that holds this
// code (in folder DIR), as an installed tree has it (DIR/../lib/wmsim and DIR/../LIBDIR/wmsim for
// the program, PREFIX/LIBDIR/wmsim for the Python module in PREFIX/lib/python3.X/dist-packages),
// then where the build made it.
std::vector<std::string> module_paths();

// The table of the first of `paths` that loads (dlopen) and was built with this interface version
// (kApiVersion). std::runtime_error otherwise, naming each path and why it failed (dlerror, or
// the version it has). A module loaded stays loaded for the life of the process.
const Api& load_module(const std::vector<std::string>& paths);

// load_module(module_paths()) the first time, in a thread-safe way; its table, or its error again.
const Api& module();

}  // namespace wmsim::ns3b
