#pragma once
// Seeded random streams. Every noise source and every filter draws from its own stream, derived
// from the scenario's master seed and a stable component name ("vision/alpha", "ball_pf/beta"),
// so adding a component never changes another one's draws. The distributions are implemented
// here rather than taken from <random>, whose algorithms differ between standard libraries.

#include <cstdint>
#include <string_view>

namespace wmsim {

// 64-bit FNV-1a: a stable hash of a stream name. `h`: the hash so far, to continue one over more
// bytes (fnv1a64(b, fnv1a64(a)) is the hash of a followed by b).
constexpr std::uint64_t fnv1a64(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// xoshiro256** generator with the distributions the simulator needs.
class Rng {
 public:
  // The stream named `name` of master seed `seed`.
  Rng(std::uint64_t seed, std::string_view name);
  explicit Rng(std::uint64_t seed) : Rng(seed, std::string_view{}) {}

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform on [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t below(std::uint64_t n);
  bool bernoulli(double p) { return uniform() < p; }
  // Standard normal (Marsaglia's polar method; the second value is kept for the next call).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // Gamma(shape k > 0, scale theta > 0) by Marsaglia and Tsang (2000).
  double gamma(double shape, double scale);

  // A child stream, independent of this one's future draws.
  Rng split(std::string_view name) const;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  std::uint64_t key_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace wmsim
