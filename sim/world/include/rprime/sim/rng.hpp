// A small, portable, seeded random number generator (xoshiro256**, seeded
// by splitmix64). Unlike <random>'s distributions, its output is the same on
// every compiler and library, so runs replay bit for bit everywhere.
#pragma once

#include <cmath>
#include <cstdint>

namespace rprime::sim {

// xoshiro256** (see above). Not thread-safe: one per stream.
class rng {
 public:
  // Seeded with `seed`.
  explicit rng(std::uint64_t seed = 0) { reseed(seed); }

  // Restarts the sequence from `seed`.
  void reseed(std::uint64_t seed) {
    for (auto& w : s_) w = splitmix(seed);
    has_spare_ = false;
  }

  // Uniform 64-bit word.
  std::uint64_t next() {
    const std::uint64_t out = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return out;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Marsaglia polar method; consumes a varying number of
  // words, so give each consumer its own stream).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = uniform(-1.0, 1.0);
      v = uniform(-1.0, 1.0);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double k = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * k;
    has_spare_ = true;
    return u * k;
  }

  // The splitmix64 step: advances `state` and returns a well-mixed word.
  // Also used to derive independent stream seeds from one seed.
  static std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rprime::sim
