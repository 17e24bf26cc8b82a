// A DDS data reader that hands out samples by loan (no copy of the sample into a buffer of ours).
// Setup throws DdsError; takeEach() never throws by itself (a take failure is counted).
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "swarmplan/dds/entity.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/qos.h"
#include "swarmplan/dds/topic.h"

namespace swarmplan::dds {

class Reader {
 public:
  Reader(const Participant& participant, const Topic& topic, const Qos& qos);

  /// Takes every sample in the reader's cache, calling fn(const Sample&, const
  /// dds_sample_info_t&) for each one carrying data (instance-state notifications are skipped),
  /// oldest first. Sample is the topic's generated C type. Returns the number of data samples.
  template <class Sample, class Fn>
  std::size_t takeEach(Fn&& fn);

  /// Writers currently matched (local and remote).
  [[nodiscard]] std::size_t matchedWriters() const;
  /// A read condition that triggers while the cache holds any sample (for a WaitSet).
  [[nodiscard]] dds_entity_t readCondition() const { return condition_.handle(); }
  /// dds_take calls that failed (should stay 0).
  [[nodiscard]] std::uint64_t takeErrors() const { return take_errors_; }

  [[nodiscard]] dds_entity_t handle() const { return reader_.handle(); }

 private:
  static constexpr std::size_t kBatch = 32;

  /// Returns the loan of the first `n` entries of buf when it goes out of scope.
  struct Loan {
    dds_entity_t reader;
    std::array<void*, kBatch>& buf;
    int32_t n;
    ~Loan() {
      if (n > 0) dds_return_loan(reader, buf.data(), n);
    }
  };

  Entity reader_;
  Entity condition_;
  std::uint64_t take_errors_ = 0;
};

template <class Sample, class Fn>
std::size_t Reader::takeEach(Fn&& fn) {
  std::size_t taken = 0;
  for (;;) {
    std::array<void*, kBatch> buf{};  // null first entry: Cyclone lends its own samples
    std::array<dds_sample_info_t, kBatch> info{};
    const int32_t n = dds_take(reader_.handle(), buf.data(), info.data(), kBatch, kBatch);
    if (n < 0) {
      ++take_errors_;
      return taken;
    }
    const Loan loan{reader_.handle(), buf, n};
    for (int32_t i = 0; i < n; ++i) {
      if (!info[static_cast<std::size_t>(i)].valid_data) continue;
      fn(*static_cast<const Sample*>(buf[static_cast<std::size_t>(i)]),
         info[static_cast<std::size_t>(i)]);
      ++taken;
    }
    if (static_cast<std::size_t>(n) < kBatch) return taken;
  }
}

}  // namespace swarmplan::dds
