// RAII owner of a dds_qos_t with chainable setters for the policies swarmplan uses.
#pragma once

#include <dds/dds.h>

#include <string>

namespace swarmplan::dds {

class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  /// Reliable delivery; a write blocks at most max_blocking_s when the history is full of
  /// unacknowledged samples (keep-all only; keep-last overwrites instead).
  Qos& reliable(double max_blocking_s = 0.1);
  Qos& bestEffort();
  /// Keep the last `depth` samples per instance (key), depth >= 1.
  Qos& keepLast(int depth);
  /// Late-joining readers receive what the writer keeps (its history).
  Qos& transientLocal();
  Qos& volatileDurability();
  /// Do not deliver a participant's own writes to its own readers.
  Qos& ignoreLocalParticipant();
  /// The publisher's / subscriber's partition (one name or, for readers, a pattern like
  /// "drone_*"); empty: leave the default partition.
  Qos& partition(const std::string& name);
  /// A property (name, value), e.g. the participant's dds.sec.* security settings.
  Qos& property(const std::string& name, const std::string& value);

  [[nodiscard]] const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace swarmplan::dds
