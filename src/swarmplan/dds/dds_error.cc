#include "swarmplan/dds/dds_error.h"

#include <fmt/format.h>

namespace swarmplan::dds {

std::string retcodeString(dds_return_t ret) {
  return fmt::format("{} ({})", dds_strretcode(ret), static_cast<int>(ret));
}

DdsError::DdsError(std::string_view what, dds_return_t code)
    : std::runtime_error(fmt::format("dds: {} failed: {}", what, retcodeString(code))),
      code_(code) {}

dds_entity_t checkEntity(dds_entity_t entity, std::string_view what) {
  if (entity <= 0) throw DdsError(what, entity == 0 ? DDS_RETCODE_ERROR : entity);
  return entity;
}

void checkRet(dds_return_t ret, std::string_view what) {
  if (ret != DDS_RETCODE_OK) throw DdsError(what, ret);
}

}  // namespace swarmplan::dds
