// A module of other sources for tests/comms/ns3_module_test.cpp: its interface version is not
// this build's, so it must be refused before anything of it is called.
#include "comms/ns3_backend.hpp"

namespace {
constexpr wmsim::ns3b::Api kStale{wmsim::ns3b::kApiVersion + 1, nullptr, nullptr, nullptr, nullptr, nullptr};
}  // namespace

extern "C" const wmsim::ns3b::Api* wmsim_ns3_api() { return &kStale; }
