// Seeded, platform-independent random numbers. std:: distributions differ between standard
// libraries, so the distributions here are written out on top of std::mt19937_64, whose output
// sequence is fixed by the C++ standard: same seed, same numbers on every machine.
#pragma once

#include <cstdint>
#include <random>

namespace swarmplan {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Raw 64-bit draw.
  std::uint64_t next() { return engine_(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [lo, hi] (inclusive), unbiased by rejection.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal by the Box-Muller transform (no cached second value: stateless per call).
  double normal(double mean, double stddev);
  /// True with probability p.
  bool bernoulli(double p) { return uniform01() < p; }
  /// A child generator for an independent stream (e.g. one per agent or per link).
  Rng split(std::uint64_t stream) {
    return Rng(engine_() ^ (0x9E3779B97F4A7C15ULL * (stream + 1)));
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace swarmplan
