// Modules of other sources for tests/comms/ns3_module_test.cpp, built twice: with another
// interface version (STALE_VERSION), and with this version but another source hash. Either must
// be refused before anything of it is called.
#include "comms/ns3_backend.hpp"

namespace {
#if STALE_VERSION
constexpr wmsim::ns3b::Api kStale{wmsim::ns3b::kApiVersion + 1, "", nullptr, nullptr, nullptr, nullptr, nullptr};
#else
constexpr wmsim::ns3b::Api kStale{wmsim::ns3b::kApiVersion, "0000", nullptr, nullptr, nullptr, nullptr, nullptr};
#endif
}  // namespace

extern "C" const wmsim::ns3b::Api* wmsim_ns3_api() { return &kStale; }
