// libFuzzer harness: errors.sketch, a file sweeps read from every run folder, must be refused with
// an InputError whatever it holds, never crash or allocate without bound; what it accepts must
// summarize and merge. The harness appends the input's checksum, so the fuzzer reaches the
// structure behind it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "eval/sketch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/wmsim-fuzz-sketch-" + std::to_string(::getpid());
  std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::uint64_t sum = wmsim::fnv1a64(bytes);
  for (int i = 0; i < 8; ++i) bytes += static_cast<char>(sum >> (8 * i));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    wmsim::ErrorSketches s = wmsim::read_error_sketches(path);
    for (const auto& series : s.series) {
      (void)series.summary();
      (void)series.box_stats();
      for (double p : {0.0, 0.01, 0.5, 0.99, 1.0}) (void)series.quantile(p);
    }
    wmsim::ErrorSketches twice = s;
    twice.merge(s);
    for (const auto& series : twice.series) (void)series.summary();
  } catch (const wmsim::InputError&) {
  }
  return 0;
}
