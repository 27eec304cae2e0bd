// libFuzzer harness: the network trace reader must refuse any input with an InputError, never
// crash, and what it accepts must hold its promises (non-negative latencies, send times in order).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "base/errors.hpp"
#include "comms/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const wmsim::TraceUnit unit : {wmsim::TraceUnit::s, wmsim::TraceUnit::ms}) {
    try {
      const wmsim::NetworkTrace t = wmsim::parse_network_trace(text, "fuzz.csv", unit);
      if (t.rows() == 0 || t.line.size() != t.rows()) std::abort();
      for (std::size_t i = 0; i < t.rows(); ++i) {
        if (!std::isnan(t.latency_s[i]) && !(t.latency_s[i] >= 0.0 && std::isfinite(t.latency_s[i]))) std::abort();
        if (t.timed() && i > 0 && t.send_s[i] < t.send_s[i - 1]) std::abort();
        if (t.has_links() && t.link[i].find("->") == std::string::npos) std::abort();
      }
    } catch (const wmsim::InputError&) {
    }
  }
  return 0;
}
