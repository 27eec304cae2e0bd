// libFuzzer harness: the recording reader must refuse any input with an InputError, never crash,
// and read every number as std::from_chars does.
#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/csv.hpp"
#include "base/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wmsim::CsvTable t =
        wmsim::CsvTable::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv", {"t"});
    const std::size_t col = t.column("t");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      for (std::size_t c = 0; c < t.header().size(); ++c) (void)t.text(r, c);
      // A number reads as std::from_chars reads it, to the bit, and is refused when it refuses.
      const std::string_view cell = t.text(r, col);
      double expected = 0;
      const auto parsed = std::from_chars(cell.data(), cell.data() + cell.size(), expected);
      const bool valid = parsed.ec == std::errc() && parsed.ptr == cell.data() + cell.size();
      try {
        const double got = t.number(r, col, true);
        if (!cell.empty() && (!valid || std::memcmp(&got, &expected, sizeof got) != 0)) std::abort();
      } catch (const wmsim::InputError&) {
        if (valid) std::abort();
      }
    }
  } catch (const wmsim::InputError&) {
  }
  return 0;
}
