// Errors of the DDS layer: setup failures (bad config, domain already created, unknown type) are
// thrown as DdsError with Cyclone's reason (dds_strretcode); steady-state calls (write, take)
// never throw and report through return values and counters instead.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace swarmplan::dds {

/// A Cyclone DDS call failed during setup.
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view what, dds_return_t code);
  /// The Cyclone return code (negative).
  [[nodiscard]] dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Returns `entity` when it is a valid handle (> 0), else throws DdsError naming `what`.
dds_entity_t checkEntity(dds_entity_t entity, std::string_view what);
/// Throws DdsError naming `what` when `ret` is not DDS_RETCODE_OK.
void checkRet(dds_return_t ret, std::string_view what);
/// "Bad parameter (-3)": Cyclone's name of a return code and its value.
std::string retcodeString(dds_return_t ret);

}  // namespace swarmplan::dds
