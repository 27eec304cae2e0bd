#pragma once
// Little-endian byte packing and the checksum shared by the run's binary files (errors.bin,
// errors.sketch).

#include <bit>
#include <cstdint>
#include <string_view>
#include <vector>

#include "base/rng.hpp"

namespace wmsim::binary_io {

// The checksum of n bytes (core's FNV-1a).
inline std::uint64_t checksum(const unsigned char* p, std::size_t n) {
  return fnv1a64(std::string_view(reinterpret_cast<const char*>(p), n));
}

inline void put_u32(std::vector<unsigned char>& out, std::uint32_t x) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(x >> (8 * i)));
}
inline void put_u64(std::vector<unsigned char>& out, std::uint64_t x) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(x >> (8 * i)));
}
inline void put_f64(std::vector<unsigned char>& out, double x) { put_u64(out, std::bit_cast<std::uint64_t>(x)); }
inline std::uint32_t get_u32(const unsigned char* p) {
  std::uint32_t x = 0;
  for (int i = 0; i < 4; ++i) x |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return x;
}
inline std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t x = 0;
  for (int i = 0; i < 8; ++i) x |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return x;
}
inline double get_f64(const unsigned char* p) { return std::bit_cast<double>(get_u64(p)); }

}  // namespace wmsim::binary_io
