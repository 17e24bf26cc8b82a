#include "swarmplan/dds/qos.h"

#include <cmath>
#include <utility>

#include "swarmplan/common/check.h"

namespace swarmplan::dds {

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}
Qos::Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_, other.qos_); }
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    Qos copy(other);
    std::swap(qos_, copy.qos_);
  }
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}

Qos& Qos::reliable(double max_blocking_s) {
  SP_CHECK(std::isfinite(max_blocking_s) && max_blocking_s >= 0.0,
           "max_blocking_s must be finite and >= 0, got {}", max_blocking_s);
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE,
                       static_cast<dds_duration_t>(max_blocking_s * 1e9));
  return *this;
}
Qos& Qos::bestEffort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keepLast(int depth) {
  SP_CHECK(depth >= 1, "history depth must be >= 1, got {}", depth);
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::transientLocal() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::volatileDurability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::ignoreLocalParticipant() {
  dds_qset_ignorelocal(qos_, DDS_IGNORELOCAL_PARTICIPANT);
  return *this;
}

Qos& Qos::partition(const std::string& name) {
  if (!name.empty()) dds_qset_partition1(qos_, name.c_str());
  return *this;
}
Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(qos_, name.c_str(), value.c_str());
  return *this;
}

}  // namespace swarmplan::dds
