#include "swarmplan/dds/wait_set.h"

#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/dds_error.h"

namespace swarmplan::dds {

WaitSet::WaitSet(const Participant& participant) {
  waitset_ = Entity(checkEntity(dds_create_waitset(participant.handle()), "create wait set"));
}

void WaitSet::attach(dds_entity_t condition) {
  checkRet(dds_waitset_attach(waitset_.handle(), condition, condition), "attach to wait set");
}

bool WaitSet::wait(double timeout_s) const {
  SP_CHECK(std::isfinite(timeout_s) && timeout_s >= 0.0, "timeout must be finite and >= 0, got {}",
           timeout_s);
  const auto ns = static_cast<dds_duration_t>(timeout_s * 1e9);
  return dds_waitset_wait(waitset_.handle(), nullptr, 0, ns) > 0;
}

}  // namespace swarmplan::dds
