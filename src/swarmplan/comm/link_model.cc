#include "swarmplan/comm/link_model.h"

#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::comm {
namespace {

/// splitmix64 finalizer: a bijective 64-bit mixer.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

constexpr double kNormalTruncationSigmas = 3.0;

}  // namespace

void LinkModel::validate() const {
  SP_CHECK(std::isfinite(fixed_delay_s) && fixed_delay_s >= 0.0,
           "fixed_delay_s must be finite and >= 0, got {}", fixed_delay_s);
  SP_CHECK(std::isfinite(jitter_s) && jitter_s >= 0.0, "jitter_s must be finite and >= 0, got {}",
           jitter_s);
  SP_CHECK(loss_probability >= 0.0 && loss_probability <= 1.0,
           "loss_probability must be in [0, 1], got {}", loss_probability);
  SP_CHECK(jitter_kind == JitterKind::kNone || jitter_kind == JitterKind::kUniform ||
               jitter_kind == JitterKind::kNormal,
           "unknown jitter kind {}", static_cast<int>(jitter_kind));
}

double LinkModel::maxDelayS() const {
  switch (jitter_kind) {
    case JitterKind::kNone:
      return fixed_delay_s;
    case JitterKind::kUniform:
      return fixed_delay_s + jitter_s;
    case JitterKind::kNormal:
      return fixed_delay_s + kNormalTruncationSigmas * jitter_s;
  }
  return fixed_delay_s;
}

double sampleDelayS(const LinkModel& m, Rng& rng) {
  if (m.jitter_s <= 0.0) return m.fixed_delay_s;
  switch (m.jitter_kind) {
    case JitterKind::kNone:
      return m.fixed_delay_s;
    case JitterKind::kUniform:
      return m.fixed_delay_s + m.jitter_s * rng.uniform01();
    case JitterKind::kNormal: {
      const double bound = kNormalTruncationSigmas * m.jitter_s;
      double j = std::abs(rng.normal(0.0, m.jitter_s));
      while (j > bound) j = std::abs(rng.normal(0.0, m.jitter_s));  // P(reject) = 0.27%
      return m.fixed_delay_s + j;
    }
  }
  return m.fixed_delay_s;
}

std::optional<double> sampleTransmission(const LinkModel& m, Rng& rng) {
  if (m.loss_probability > 0.0 && rng.bernoulli(m.loss_probability)) return std::nullopt;
  return sampleDelayS(m, rng);
}

std::uint64_t linkSeed(std::uint64_t seed, AgentId from, AgentId to) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)));
  h = mix64(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(to)) << 32));
  return h;
}

}  // namespace swarmplan::comm
