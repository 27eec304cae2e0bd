// libFuzzer harness: the recording reader must refuse any input with an InputError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/csv.hpp"
#include "base/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wmsim::CsvTable t =
        wmsim::CsvTable::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv", {"t"});
    const std::size_t col = t.column("t");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      for (std::size_t c = 0; c < t.header().size(); ++c) (void)t.text(r, c);
      try {
        (void)t.number(r, col, true);
      } catch (const wmsim::InputError&) {
      }
    }
  } catch (const wmsim::InputError&) {
  }
  return 0;
}
