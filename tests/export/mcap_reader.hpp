#pragma once
// A minimal MCAP reader for the tests: walks the records of a file written by mcap::Writer and
// decodes the fields the tests check. Independent of the writer's code (its own decoding).

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wmsim::test {

struct Cursor {
  std::string_view s;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (at + n > s.size()) throw std::runtime_error("truncated at " + std::to_string(at));
  }
  std::uint64_t le(std::size_t n) {
    need(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
    at += n;
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string_view bytes(std::size_t n) {
    need(n);
    const std::string_view v = s.substr(at, n);
    at += n;
    return v;
  }
  std::string_view str() { return bytes(u32()); }
  bool done() const { return at == s.size(); }
};

struct Record {
  std::uint8_t op;
  std::size_t offset;     ///< of the opcode, in the buffer walked
  std::string_view body;  ///< the content
};

// The records of a run of records [begin, end) of `s`.
inline std::vector<Record> records(std::string_view s, std::size_t begin, std::size_t end) {
  std::vector<Record> out;
  Cursor c{s.substr(0, end), begin};
  while (!c.done()) {
    const std::size_t off = c.at;
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    out.push_back({op, off, c.bytes(len)});
  }
  return out;
}

struct Footer {
  std::uint64_t summary_start, summary_offset_start;
  std::uint32_t summary_crc;
};

inline Footer footer(std::string_view file) {
  Cursor c{file, file.size() - 8 - 29};
  if (c.u8() != 0x02 || c.u64() != 20) throw std::runtime_error("no footer");
  Footer f{c.u64(), c.u64(), c.u32()};
  return f;
}

}  // namespace wmsim::test
